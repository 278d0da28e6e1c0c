// End-to-end test of the viewer in headless Chromium (Debian's chromium, driven by
// playwright-core): for each recording, open the page, pose it at two times, screenshot the
// canvas at both, and check that
//   1. the page reported no error (console errors, uncaught exceptions, the viewer's own list);
//   2. the pictures differ where a body moved: inside the screen rectangles of the bodies
//      whose projected bounding box moved by more than 2 px, at least 30 % of the smaller
//      rectangle's pixels changed;
//   3. they differ nowhere else: at most 20 changed pixels outside those rectangles (so a
//      recording in which nothing moves, a standing stack, gives two equal pictures).
// A pixel "changed" if a colour channel moved by more than 24 of 255.
//
//   node e2e.mjs --chromium /usr/bin/chromium --files DIR --out DIR NAME=FILE@T1,T2 ...
// FILE is relative to --files; the screenshots go to --out as NAME-<time>s.png (the canvas,
// which the checks use) and NAME-<time>s-page.png (the whole page, for the docs).
// Exits 0 if every check passed, 1 if one failed, 77 (ctest's skip code here) if Chromium or
// playwright-core is missing.
import { existsSync } from 'node:fs';
import { mkdir, writeFile } from 'node:fs/promises';
import path from 'node:path';
import { startServer } from '../serve.mjs';

const SKIP = 77;
const args = process.argv.slice(2);
const option = (name, fallback) => {
  const i = args.indexOf(name);
  if (i < 0) return fallback;
  const value = args[i + 1];
  args.splice(i, 2);
  return value;
};
const chromiumPath = option('--chromium', '/usr/bin/chromium');
const filesRoot = path.resolve(option('--files', process.cwd()));
const outDir = path.resolve(option('--out', 'e2e-screenshots'));
const cases = args.map((a) => {
  const m = /^([\w-]+)=(.+)@([\d.]+),([\d.]+)$/.exec(a);
  if (!m) throw new Error(`bad case '${a}': expected NAME=FILE@T1,T2`);
  return { name: m[1], file: m[2], times: [Number(m[3]), Number(m[4])] };
});
if (cases.length === 0) {
  console.error('usage: node e2e.mjs [--chromium PATH] [--files DIR] [--out DIR] NAME=FILE@T1,T2 ...');
  process.exit(2);
}
if (!existsSync(chromiumPath)) {
  console.log(`SKIPPED: no Chromium at ${chromiumPath} (apt-get install chromium)`);
  process.exit(SKIP);
}
let chromium, PNG;
try {
  ({ chromium } = await import('playwright-core'));
  ({ PNG } = await import('pngjs'));
} catch (e) {
  console.log(`SKIPPED: playwright-core or pngjs missing (npm ci in tools/viewer): ${e.message}`);
  process.exit(SKIP);
}

const CHANGED = 24, OUTSIDE_ALLOWED = 20, INSIDE_FRACTION = 0.3, MOVED_PX = 2, MARGIN_PX = 3;
let failures = 0;
const fail = (msg) => { ++failures; console.log(`FAIL ${msg}`); };

const server = await startServer({ port: 0, filesRoot });
const base = `http://127.0.0.1:${server.address().port}`;
// As root, and on a machine without a GPU or network: no sandbox, WebGL by SwiftShader, no
// background connections.
const browser = await chromium.launch({
  executablePath: chromiumPath,
  headless: true,
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-quic', '--no-first-run',
         '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
try {
  await mkdir(outDir, { recursive: true });
  for (const c of cases) {
    const page = await browser.newPage({ viewport: { width: 960, height: 640 }, deviceScaleFactor: 1 });
    const errors = [];
    page.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
    page.on('pageerror', (e) => errors.push(`exception: ${e.message}`));
    // net::ERR_ABORTED is left out: headless Chromium here now and then reports the .glb fetch
    // aborted although its body arrived and the viewer loaded it (seen in about one case in
    // ten). A load that really fails is reported by the viewer itself (a console error and
    // rigidViewer.errors) and leaves it not ready.
    page.on('requestfailed', (r) => {
      const why = r.failure()?.errorText;
      if (why !== 'net::ERR_ABORTED') errors.push(`request failed: ${r.url()} (${why})`);
    });
    page.on('response', (r) => { if (r.status() >= 400) errors.push(`HTTP ${r.status()}: ${r.url()}`); });
    await page.goto(`${base}/?gltf=/files/${c.file.split('/').map(encodeURIComponent).join('/')}&paused=1`);
    await page.waitForFunction(() => window.rigidViewer && (window.rigidViewer.ready || window.rigidViewer.errors.length),
                               null, { timeout: 60000 });
    if (!(await page.evaluate(() => window.rigidViewer.ready))) errors.push('the viewer did not load the file');
    const shots = [];
    for (const t of c.times) {
      const boxes = await page.evaluate((time) => { window.rigidViewer.setTime(time); return window.rigidViewer.bodyScreenBoxes(); }, t);
      const canvas = await page.locator('canvas').screenshot();
      await writeFile(path.join(outDir, `${c.name}-${t}s.png`), canvas);
      await page.screenshot({ path: path.join(outDir, `${c.name}-${t}s-page.png`) });
      shots.push({ t, boxes, png: PNG.sync.read(canvas) });
    }
    errors.push(...(await page.evaluate(() => window.rigidViewer.errors)).map((e) => `viewer: ${e}`));
    const duration = await page.evaluate(() => window.rigidViewer.duration);
    await page.close();

    const label = `${c.name} (${c.file}, t = ${c.times.join(' and ')} s)`;
    if (errors.length) fail(`${label}: the page reported errors:\n  ${errors.join('\n  ')}`);
    const [a, b] = shots;
    if (a.png.width !== b.png.width || a.png.height !== b.png.height) {
      fail(`${label}: the two screenshots differ in size`);
      continue;
    }
    const { width, height } = a.png;
    // Bodies whose screen rectangle moved, each rectangle the union of both times' plus a margin.
    const moved = [];
    for (let i = 0; i < a.boxes.length; ++i) {
      const p = a.boxes[i], q = b.boxes[i];
      const shift = Math.max(Math.abs(p.x0 - q.x0), Math.abs(p.y0 - q.y0), Math.abs(p.x1 - q.x1), Math.abs(p.y1 - q.y1));
      if (shift <= MOVED_PX) continue;
      const clampX = (x) => Math.min(width, Math.max(0, x)), clampY = (y) => Math.min(height, Math.max(0, y));
      const area = (r) => Math.max(0, clampX(r.x1) - clampX(r.x0)) * Math.max(0, clampY(r.y1) - clampY(r.y0));
      moved.push({ name: p.name, shift, smaller: Math.min(area(p), area(q)),
                   x0: clampX(Math.floor(Math.min(p.x0, q.x0) - MARGIN_PX)), y0: clampY(Math.floor(Math.min(p.y0, q.y0) - MARGIN_PX)),
                   x1: clampX(Math.ceil(Math.max(p.x1, q.x1) + MARGIN_PX)), y1: clampY(Math.ceil(Math.max(p.y1, q.y1) + MARGIN_PX)) });
    }
    let outside = 0;
    const inside = new Array(moved.length).fill(0);
    for (let y = 0; y < height; ++y)
      for (let x = 0; x < width; ++x) {
        const k = 4 * (y * width + x);
        let d = 0;
        for (let ch = 0; ch < 3; ++ch) d = Math.max(d, Math.abs(a.png.data[k + ch] - b.png.data[k + ch]));
        if (d <= CHANGED) continue;
        let within = false;
        moved.forEach((r, i) => { if (x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1) { within = true; ++inside[i]; } });
        if (!within) ++outside;
      }
    console.log(`${label}: duration ${duration.toFixed(3)} s, ${moved.length} of ${a.boxes.length} bodies moved on screen, ` +
                `${outside} changed pixels outside them`);
    if (outside > OUTSIDE_ALLOWED) fail(`${label}: ${outside} pixels changed where no body moved (at most ${OUTSIDE_ALLOWED})`);
    moved.forEach((r, i) => {
      console.log(`  ${r.name}: moved ${r.shift.toFixed(1)} px, ${inside[i]} changed pixels in its rectangle`);
      if (inside[i] < INSIDE_FRACTION * r.smaller)
        fail(`${label}: ${r.name} moved ${r.shift.toFixed(1)} px but only ${inside[i]} pixels changed ` +
             `(expected at least ${Math.ceil(INSIDE_FRACTION * r.smaller)})`);
    });
  }
} finally {
  await browser.close();
  server.close();
  server.closeAllConnections();
}
console.log(failures ? `viewer end-to-end: ${failures} checks failed` : 'viewer end-to-end: every check passed');
process.exit(failures ? 1 : 0);
