// Builds the replay page template: src/main.js and three.js bundled by esbuild into one script,
// inlined into src/page.html. `nsq view` fills the template's data placeholder.
//
//   node build.mjs MODULES_DIR OUT_FILE
//
// MODULES_DIR is the folder holding node_modules (npm ci ran there, from package-lock.json).

import { createRequire } from 'node:module';
import { readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const [modules, out] = process.argv.slice(2);
if (!modules || !out) {
  console.error('usage: node build.mjs MODULES_DIR OUT_FILE');
  process.exit(2);
}
const require = createRequire(path.join(path.resolve(modules), 'package.json'));
const esbuild = require('esbuild');

const bundle = await esbuild.build({
  entryPoints: [path.join(here, 'src', 'main.js')],
  bundle: true,
  format: 'iife',
  target: 'es2020',
  minify: true,
  legalComments: 'none',
  nodePaths: [path.join(path.resolve(modules), 'node_modules')],
  write: false,
  logLevel: 'warning',
});
const script = bundle.outputFiles[0].text;
// The script is inlined in a <script> element: nothing in it may close that element.
if (/<\/script/i.test(script)) {
  console.error('build.mjs: the bundle contains "</script", which would end the inline script');
  process.exit(1);
}
const page = readFileSync(path.join(here, 'src', 'page.html'), 'utf8');
const marker = '/*NSQ_VIEWER_SCRIPT*/';
if (page.split(marker).length !== 2) {
  console.error(`build.mjs: src/page.html must hold ${marker} exactly once`);
  process.exit(1);
}
// A function replacement, so that `$` sequences in the bundle are not patterns.
writeFileSync(out, page.replace(marker, () => script));
console.log(`build.mjs: wrote ${out} (${(script.length / 1024).toFixed(0)} KiB of script)`);
