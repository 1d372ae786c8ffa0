// The replay file itself (no browser): at most 5 MB, and every http:// or https:// string in it
// is an XML namespace name passed to createElementNS (three.js makes its canvas with one),
// never a URL the page loads from: no src=, href=, url(), import or fetch of one.
//
//   node replay_file_test.mjs REPLAY.html

import { readFileSync, statSync } from 'node:fs';

const file = process.argv[2];
const failures = [];
const bytes = statSync(file).size;
console.log(`${file}: ${(bytes / 1e6).toFixed(2)} MB`);
if (bytes > 5e6) failures.push(`${bytes} bytes, more than 5 MB`);

const page = readFileSync(file, 'utf8');
const urls = [...page.matchAll(/https?:\/\/[^\s"'`)<>]*/g)];
for (const match of urls) {
  const before = page.slice(Math.max(0, match.index - 20), match.index);
  const namespace = /createElementNS\(\s*["'`]$/.test(before) && /^http:\/\/www\.w3\.org\//.test(match[0]);
  console.log(`  ${match[0]} after '${before}': ${namespace ? 'a namespace name' : 'NOT a namespace name'}`);
  if (!namespace) failures.push(`URL ${match[0]} at offset ${match.index}`);
}
for (const pattern of [/\bsrc\s*=\s*["']?\s*(https?:)?\/\//i, /\bhref\s*=\s*["']?\s*(https?:)?\/\//i,
  /url\(\s*["']?\s*(https?:)?\/\//i, /\bimport\s*\(?\s*["']https?:/i]) {
  if (pattern.test(page)) failures.push(`a reference to a remote resource: ${pattern}`);
}
// The page must embed its data and its script (the template's placeholders are filled).
for (const marker of ['/*NSQ_REPLAY_DATA*/', '/*NSQ_VIEWER_SCRIPT*/']) {
  if (page.includes(marker)) failures.push(`unfilled placeholder ${marker}`);
}
if (failures.length) {
  console.error(`FAIL:\n  ${failures.join('\n  ')}`);
  process.exit(1);
}
console.log('PASS');
