// Load benchmark of the size budget's case: 50 bodies × 10 001 frames in one page. Prints the
// page's size and, over five openings in headless Chromium, the time from navigation to the
// first drawn frame (the viewer's `ready`), min / median / max.
//   cargo build --release -p kinspline-cli && (cd viewer/tests && KINSPLINE_BIN=../../target/release/kinspline npm run bench-load)
import { statSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { kinspline, launch, workDir } from './harness.mjs';

const BODIES = 50, KEYS = 101, PER_SEGMENT = 100, RUNS = 5;
const dir = workDir();
const rows = ['body,time,qw,qx,qy,qz,x,y,z'];
for (let b = 0; b < BODIES; b++) {
  for (let k = 0; k < KEYS; k++) {
    const t = k * 0.1, half = 0.5 * (0.3 * t + 0.1 * b);
    rows.push(`b${b},${t},${Math.cos(half)},0,0,${Math.sin(half)},${t},${b},${0.5 * t * t}`);
  }
}
const keys = join(dir, 'big.csv');
writeFileSync(keys, rows.join('\n') + '\n');
const page = join(dir, 'big.html');
let t = performance.now();
kinspline(['view', keys, '--per-segment', String(PER_SEGMENT), '-o', page]);
const build = performance.now() - t;
const size = statSync(page).size;

const browser = await launch();
const times = [];
try {
  for (let r = 0; r < RUNS; r++) {
    const context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
    const p = await context.newPage();
    const errors = [];
    p.on('pageerror', (e) => errors.push(String(e)));
    t = performance.now();
    await p.goto(pathToFileURL(page).href, { timeout: 180000 });
    await p.waitForFunction(() => window.kinsplineView && window.kinsplineView.ready, null, { timeout: 60000, polling: 10 });
    times.push(performance.now() - t);
    const tm = await p.evaluate(() => window.kinsplineView.timings);
    console.log(`run ${r + 1}: ${((performance.now() - t) / 1000).toFixed(2)} s in all; in the page: decode ${((tm.decoded - tm.start) / 1000).toFixed(2)} s, geometry ${((tm.built - tm.decoded) / 1000).toFixed(2)} s, first frame ${((tm.drawn - tm.built) / 1000).toFixed(2)} s`);
    if (errors.length) throw new Error(errors.join('; '));
    await context.close();
  }
} finally {
  await browser.close();
}
times.sort((a, b) => a - b);
const frames = BODIES * (PER_SEGMENT * (KEYS - 1) + 1);
console.log(`${BODIES} bodies × ${frames / BODIES} frames: page ${(size / 1e6).toFixed(1)} MB (${(size / 2 ** 20).toFixed(1)} MiB), written in ${(build / 1000).toFixed(2)} s`);
console.log(`open to first frame over ${RUNS} runs: min ${(times[0] / 1000).toFixed(2)} s, median ${(times[RUNS >> 1] / 1000).toFixed(2)} s, max ${(times[RUNS - 1] / 1000).toFixed(2)} s`);
