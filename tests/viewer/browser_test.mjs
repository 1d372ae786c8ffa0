// The replay page in a real browser: Debian's chromium, headless (WebGL through SwiftShader),
// driven by puppeteer-core, with the network off and every request that is not file: or data:
// refused and counted.
//
//   node browser_test.mjs MODULES_DIR CHROMIUM REPLAY.html SCREENSHOT_DIR
//
// Checks: the page loads from file:// with no console error and no network request; the WebGL
// canvas is not blank; #t=SECONDS opens paused at that time; screenshots at #t=0.5 and #t=3
// differ in the arm's region; the ellipsoid and both force arrows exist in every run's scene
// and are shown at t = 3 s; the timeline (its slider) moves the arm; the layout button overlays
// the runs. Writes the screenshots.

import { createRequire } from 'node:module';
import { mkdirSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [modules, chromium, replay, shots] = process.argv.slice(2);
const require = createRequire(path.join(path.resolve(modules), 'package.json'));
const puppeteer = require('puppeteer-core');
const { PNG } = require('pngjs');

const failures = [];
const check = (ok, what) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures.push(what);
};

const url = pathToFileURL(path.resolve(replay)).href;
const consoleErrors = [];
const remoteRequests = [];

async function open(browser, hash) {
  const page = await browser.newPage();
  await page.setViewport({ width: 1200, height: 700, deviceScaleFactor: 1 });
  await page.setOfflineMode(true);
  await page.setRequestInterception(true);
  page.on('request', (request) => {
    const u = request.url();
    if (u.startsWith('file:') || u.startsWith('data:')) request.continue();
    else { remoteRequests.push(u); request.abort(); }
  });
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(`${hash}: ${m.text()}`); });
  page.on('pageerror', (e) => consoleErrors.push(`${hash}: ${e.message}`));
  const begin = performance.now();
  await page.goto(`${url}${hash}`, { waitUntil: 'load' });
  await page.waitForFunction(() => window.__nsq && window.__nsq.ready, { timeout: 30000 });
  const loaded = performance.now() - begin;
  return { page, loaded };
}

// Pixels of a PNG screenshot (RGBA).
const decode = (buffer) => PNG.sync.read(buffer);

// Pixels inside `box` (canvas pixels) whose colour differs by more than 24 in a channel.
function differingPixels(a, b, box) {
  let count = 0;
  const x0 = Math.max(0, Math.floor(box.x));
  const y0 = Math.max(0, Math.floor(box.y));
  const x1 = Math.min(a.width, Math.ceil(box.x + box.width));
  const y1 = Math.min(a.height, Math.ceil(box.y + box.height));
  for (let y = y0; y < y1; ++y) {
    for (let x = x0; x < x1; ++x) {
      const i = 4 * (y * a.width + x);
      const d = Math.max(Math.abs(a.data[i] - b.data[i]), Math.abs(a.data[i + 1] - b.data[i + 1]),
        Math.abs(a.data[i + 2] - b.data[i + 2]));
      if (d > 24) ++count;
    }
  }
  return { count, pixels: Math.max(0, x1 - x0) * Math.max(0, y1 - y0) };
}

async function canvasShot(page) {
  await page.bringToFront();
  const canvas = await page.$('#view canvas');
  return canvas.screenshot();
}

function union(a, b) {
  const x = Math.min(a.x, b.x);
  const y = Math.min(a.y, b.y);
  return { x, y, width: Math.max(a.x + a.width, b.x + b.width) - x,
    height: Math.max(a.y + a.height, b.y + b.height) - y };
}

// Opens the page at #t=SECONDS: paused there, the arm's box per mode and a screenshot.
async function visit(browser, t) {
  const { page, loaded } = await open(browser, `#t=${t}`);
  const state = await page.evaluate(() => [window.__nsq.time, window.__nsq.playing]);
  check(Math.abs(state[0] - t) < 1e-9 && state[1] === false, `#t=${t} opens paused at t = ${state[0]} s`);
  const modes = await page.evaluate(() => window.__nsq.modes);
  const boxes = {};
  for (const mode of modes) boxes[mode] = await page.evaluate((m) => window.__nsq.armScreenBox(m), mode);
  const shot = await canvasShot(page);
  const marks = await page.evaluate(() => ({ ...window.__nsq.marks, firstRenderMs: window.__nsq.firstRenderMs }));
  console.log(`#t=${t}: first frame drawn ${marks.firstRenderMs.toFixed(0)} ms after navigation started ` +
    `(goto to ready: ${loaded.toFixed(0)} ms; page marks in ms: ${JSON.stringify(marks, (k, v) => (typeof v === 'number' ? Math.round(v) : v))})`);
  return { page, modes, boxes, shot };
}

async function notBlank(page) {
  const image = decode(await canvasShot(page));
  const background = [0xf4, 0xf5, 0xf7];
  let drawn = 0;
  const colours = new Set();
  for (let i = 0; i < image.data.length; i += 4) {
    const rgb = [image.data[i], image.data[i + 1], image.data[i + 2]];
    if (rgb.some((c, k) => Math.abs(c - background[k]) > 12)) ++drawn;
    colours.add((rgb[0] << 16) | (rgb[1] << 8) | rgb[2]);
  }
  const share = drawn / (image.width * image.height);
  check(share > 0.02 && colours.size > 50,
    `the WebGL canvas is not blank: ${(100 * share).toFixed(1)} % of its pixels drawn, ${colours.size} colours`);
}

async function sceneObjects(page, modes) {
  const names = await page.evaluate(() => window.__nsq.names());
  for (const name of ['nsq_ellipsoid', 'F_obs', 'F_applied', 'ee_target', 'ee_trace']) {
    const count = names.filter((n) => n === name).length;
    check(count === modes.length, `${count} objects '${name}' in the scene (one per run: ${modes.length})`);
  }
  check(names.some((n) => n.startsWith('rho0_shell:')), 'a ρ_0 shell exists in the scene');
  const shell = (m) => page.evaluate((mode) => window.__nsq.objectVisible(mode, 'rho0_shell:sphere'), m);
  const shown = await shell(modes[0]);
  await page.click('#shell');
  const hidden = !(await shell(modes[0]));
  await page.click('#shell');
  check(shown && hidden && (await shell(modes[0])), 'the ρ_0 shell around the sphere is shown at t = 3 s and its checkbox hides it');
  for (const mode of modes) {
    for (const name of ['nsq_ellipsoid', 'F_obs', 'F_applied']) {
      const shown = await page.evaluate((m, n) => window.__nsq.objectVisible(m, n), mode, name);
      check(shown, `${mode}: '${name}' is shown at t = 3 s`);
    }
  }
}

// Moving the timeline's slider from t = 3 s to 6 s moves link 4 of every run.
async function timelineMovesArm(page, modes) {
  const positions = () => page.evaluate((ms) => ms.map((m) => window.__nsq.linkPosition(m, 'panda_link4')), modes);
  const before = await positions();
  await page.evaluate(() => {
    const slider = document.getElementById('scrub');
    slider.value = '6';
    slider.dispatchEvent(new Event('input', { bubbles: true }));
  });
  await page.waitForFunction(() => Math.abs(window.__nsq.time - 6) < 1e-6);
  const after = await positions();
  modes.forEach((mode, i) => {
    const moved = Math.hypot(...after[i].map((v, k) => v - before[i][k]));
    check(moved > 0.005, `${mode}: the slider (t = 3 s → 6 s) moves link 4 by ${(1e3 * moved).toFixed(1)} mm`);
  });
}

// The layout button: side by side (the runs' bases apart) and overlaid (at one place).
async function layoutToggles(page, modes) {
  if (modes.length < 2) return;
  const bases = () => page.evaluate((ms) => ms.map((m) => window.__nsq.linkPosition(m, 'panda_link0')), modes);
  const apart = (b) => Math.hypot(...b[0].map((v, k) => v - b[1][k]));
  const side = apart(await bases());
  await page.click('#layout');
  const overlaid = apart(await bases());
  await page.click('#layout');
  check(side > 0.3 && overlaid < 1e-9,
    `the layout button overlays the runs (bases ${(1e3 * side).toFixed(0)} mm apart side by side, ${(1e3 * overlaid).toFixed(0)} mm overlaid)`);
}

const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
    '--no-first-run', '--no-default-browser-check', '--disable-extensions'],
  protocolTimeout: 60000,
});
try {
  const early = await visit(browser, 0.5);
  await early.page.close();
  const late = await visit(browser, 3);
  const { modes } = late;
  await notBlank(late.page);
  const [a, b] = [decode(early.shot), decode(late.shot)];
  for (const mode of modes) {
    const box = union(early.boxes[mode], late.boxes[mode]);
    const { count, pixels } = differingPixels(a, b, box);
    check(pixels > 1000 && count > 0.01 * pixels,
      `${mode}: screenshots at #t=0.5 and #t=3 differ in ${count} of the arm region's ${pixels} pixels`);
  }
  await sceneObjects(late.page, modes);
  mkdirSync(shots, { recursive: true });
  writeFileSync(path.join(shots, 'replay_t3.png'), late.shot);
  writeFileSync(path.join(shots, 'replay_t0.5.png'), early.shot);
  await late.page.screenshot({ path: path.join(shots, 'replay_page_t3.png') });
  await timelineMovesArm(late.page, modes);
  await layoutToggles(late.page, modes);
  check(consoleErrors.length === 0, `no console error${consoleErrors.length ? `: ${consoleErrors.join('; ')}` : ''}`);
  check(remoteRequests.length === 0, `no request beyond file: and data:${remoteRequests.length ? `: ${remoteRequests.join(', ')}` : ''}`);
} finally {
  await browser.close();
}
if (failures.length) {
  console.error(`${failures.length} check(s) failed`);
  process.exit(1);
}
console.log('PASS');
