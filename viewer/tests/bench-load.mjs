// Load benchmark of the size budget's case: 50 bodies × 10 001 frames in one page. Prints the
// page's size and, over several openings in headless Chromium (each in a fresh context), where
// the time goes until the first frame is drawn and the page answers input:
//   * read   — navigation start to the page's last byte (Navigation Timing `responseEnd`),
//   * script start — to the viewer's script starting (Chromium tokenising the page, the data's text
//              included; `window.kinsplineView.timings.start`),
//   * the viewer's own stages (`timings`: parse, decode, geometry, first frame),
//   * first frame — navigation start to the first frame drawn and finished (`gl.finish()`),
//     by the page's own clock (`timings.drawn`, performance.now() counts from navigation start),
//   * interactive — navigation start to the first task run after the viewer's script (a
//     setTimeout(0) it posts after the first frame: input is answered from then on),
//   * driver — the test driver's wall clock from `page.goto` to seeing `ready` (adds
//     playwright's round trips and polling; for comparison with the older figures).
// Min / median / max over the runs (BENCH_RUNS, default 7).
//   cargo build --release -p kinspline-cli && (cd viewer/tests && KINSPLINE_BIN=$PWD/../../target/release/kinspline npm run bench-load)
import { statSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { kinspline, launch, workDir } from './harness.mjs';

const BODIES = 50, KEYS = 101, PER_SEGMENT = 100;
const RUNS = Number(process.env.BENCH_RUNS || 7);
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

const stages = ['read', 'script start', 'parse', 'context', 'inflate', 'compile', 'decode', 'geometry', 'first draw', 'first frame', 'interactive', 'driver'];
const samples = Object.fromEntries(stages.map((s) => [s, []]));
const browser = await launch();
try {
  for (let r = 0; r < RUNS; r++) {
    const context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
    const p = await context.newPage();
    const errors = [];
    p.on('pageerror', (e) => errors.push(String(e)));
    t = performance.now();
    await p.goto(pathToFileURL(page).href, { timeout: 180000 });
    await p.waitForFunction(() => window.kinsplineView && window.kinsplineView.ready, null, { timeout: 60000, polling: 10 });
    const driver = performance.now() - t;
    await p.waitForFunction(() => window.kinsplineView.timings.interactive !== undefined, null, { timeout: 60000, polling: 10 });
    const { tm, nav } = await p.evaluate(() => ({
      tm: window.kinsplineView.timings,
      nav: performance.getEntriesByType('navigation')[0].toJSON(),
    }));
    if (errors.length) throw new Error(errors.join('; '));
    const run = {
      read: nav.responseEnd,
      'script start': tm.start,
      parse: tm.parsed - tm.start,
      context: tm.context - tm.parsed,
      inflate: tm.inflated - tm.context,
      compile: tm.compiled - tm.inflated,
      decode: tm.decoded - tm.compiled,
      geometry: tm.built - tm.decoded,
      'first draw': tm.drawn - tm.built,
      'first frame': tm.drawn,
      interactive: tm.interactive,
      driver,
    };
    for (const s of stages) samples[s].push(run[s]);
    console.log(`run ${r + 1}: ` + stages.map((s) => `${s} ${(run[s] / 1000).toFixed(3)}`).join(', ') + ' s');
    await context.close();
  }
} finally {
  await browser.close();
}
const frames = BODIES * (PER_SEGMENT * (KEYS - 1) + 1);
console.log(`${BODIES} bodies × ${frames / BODIES} frames: page ${(size / 1e6).toFixed(1)} MB (${(size / 2 ** 20).toFixed(1)} MiB), written in ${(build / 1000).toFixed(2)} s`);
console.log(`over ${RUNS} runs, min / median / max (s):`);
for (const s of stages) {
  const v = samples[s].slice().sort((a, b) => a - b);
  console.log(`  ${s.padEnd(12)} ${(v[0] / 1000).toFixed(3)} / ${(v[v.length >> 1] / 1000).toFixed(3)} / ${(v[v.length - 1] / 1000).toFixed(3)}`);
}
