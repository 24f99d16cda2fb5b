// Load benchmark: how long `kinspline view` pages take to open in headless Chromium. Pages:
//   * synthetic — the size budget's case, 50 bodies × 10 001 frames of smooth synthetic motion;
//   * racing-arm — the browser tests' marker page (../shared/data: the Optotrak racing trial's
//     right arm and forearm clusters, keys every 10th pose, 70 Hz, markers and gold standard);
//   * racing-8 — the same trial's eight rigid clusters, keys every 10th pose, 900 frames per key
//     interval: 8 bodies × ≈ 62 000 frames, about the budget's number of frames, from real data.
// The racing pages are skipped, with the reason printed, when ../shared/data is absent.
// Each page is opened BENCH_RUNS times (default 7), each in a fresh browser context; printed
// per stage, from the page's own clock (`window.kinsplineView.timings`, performance.now() from
// navigation start):
//   * read — navigation start to the page's last byte (Navigation Timing `responseEnd`),
//   * script start — to the viewer's script starting (Chromium tokenising the page, the data's
//     text included),
//   * the viewer's own stages: parse (JSON), context (WebGL), inflate (base64 and inflate),
//     compile (shader status), decode (byte planes to typed arrays), geometry, first draw,
//   * first frame — navigation start to the first frame drawn and run by the GPU,
//   * interactive — to the first task run after the next rendering update (input is answered),
//   * driver — the test driver's wall clock from `page.goto` to seeing `ready`;
// and, once the page is open, what one later frame costs (seeking and reading one pixel back,
// which waits for the GPU; mean of 3): with the default layers, with the keys alone, with the
// origin paths alone and with no layer (the canvas cleared). The first draw minus the later
// frame is what the first frame costs beyond drawing (compiling, first uploads).
// Min / median / max over the runs.
//   cargo build --release -p kinspline-cli && (cd viewer/tests && KINSPLINE_BIN=$PWD/../../target/release/kinspline npm run bench-load)
// BENCH_CASES=synthetic,racing-8 picks pages. BENCH_BINS=A:B (two or more kinspline binaries)
// builds every page with each and interleaves their runs (A, B, A, B, …): a before / after
// comparison in one session on a noisy machine.
import { statSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { RACING_CLUSTERS, kinspline, launch, markerPage, sharedData, workDir } from './harness.mjs';

const RUNS = Number(process.env.BENCH_RUNS || 7);
const CASES = (process.env.BENCH_CASES || 'synthetic,racing-arm,racing-8').split(',');
const BINS = process.env.BENCH_BINS ? process.env.BENCH_BINS.split(':') : [process.env.KINSPLINE_BIN || null];

function syntheticPage(dir) {
  const BODIES = 50, KEYS = 101, PER_SEGMENT = 100;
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
  kinspline(['view', keys, '--per-segment', String(PER_SEGMENT), '-o', page]);
  return { page };
}

const data = sharedData();
const builders = {
  synthetic: (dir) => syntheticPage(dir),
  'racing-arm': (dir) => markerPage(dir, data),
  'racing-8': (dir) => markerPage(dir, data, { names: Object.keys(RACING_CLUSTERS), sampling: ['--per-segment', '900'], name: 'racing8' }),
};
const pages = [];
for (const name of CASES) {
  if (!builders[name]) throw new Error(`BENCH_CASES: no page ${name} (${Object.keys(builders).join(', ')})`);
  if (name.startsWith('racing') && !data) { console.log(`${name}: skipped, ../shared/data is absent`); continue; }
  for (const bin of BINS) {
    if (bin) process.env.KINSPLINE_BIN = bin;
    const dir = workDir();
    const t = performance.now();
    const { page } = builders[name](dir);
    const build = performance.now() - t;
    const info = JSON.parse(/<script type="application\/json" id="kinspline-data">(.*?)<\/script>/s.exec(
      (await import('node:fs')).readFileSync(page, 'utf8'))[1]);
    const frames = info.bodies.reduce((s, b) => s + b.frameCount, 0);
    pages.push({ name, bin, page, build, size: statSync(page).size, frames, bodies: info.bodies.length, packed: info.packed, samples: {} });
  }
}

const stages = ['read', 'script start', 'parse', 'context', 'inflate', 'compile', 'decode', 'geometry', 'first draw', 'first frame', 'interactive', 'driver',
  'frame', 'frame keys', 'frame paths', 'frame empty'];
/** In the page: the mean time of 3 frames (seek, then one pixel read back) with only the given layers on (null: as opened). */
function laterFrames() {
  const view = window.kinsplineView, gl = document.getElementById('scene').getContext('webgl2'), px = new Uint8Array(4);
  const boxes = [...document.querySelectorAll('#layer-list input[data-layer]')];
  const initial = boxes.map((b) => b.checked);
  const set = (on) => boxes.forEach((b, i) => { const v = on ? on.includes(b.dataset.layer) : initial[i]; if (b.checked !== v) { b.checked = v; b.dispatchEvent(new Event('change')); } });
  const time = (on) => {
    set(on);
    const [t0, t1] = view.range;
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
    const start = performance.now();
    for (let i = 1; i <= 3; i++) { view.seek(t0 + (t1 - t0) * i / 4); gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px); }
    return (performance.now() - start) / 3;
  };
  return { frame: time(null), 'frame keys': time(['keys']), 'frame paths': time(['path']), 'frame empty': time([]) };
}
const browser = await launch();
try {
  for (let r = 0; r < RUNS; r++) {
    for (const pg of pages) {
      const context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
      const p = await context.newPage();
      const errors = [];
      p.on('pageerror', (e) => errors.push(String(e)));
      const t = performance.now();
      await p.goto(pathToFileURL(pg.page).href, { timeout: 180000 });
      await p.waitForFunction(() => window.kinsplineView && window.kinsplineView.ready, null, { timeout: 60000, polling: 10 });
      const driver = performance.now() - t;
      await p.waitForFunction(() => window.kinsplineView.timings.interactive !== undefined, null, { timeout: 60000, polling: 10 });
      const { tm, nav } = await p.evaluate(() => ({
        tm: window.kinsplineView.timings,
        nav: performance.getEntriesByType('navigation')[0].toJSON(),
      }));
      if (errors.length) throw new Error(errors.join('; '));
      const frames = await p.evaluate(laterFrames);
      const run = {
        ...frames,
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
      for (const s of stages) (pg.samples[s] ||= []).push(run[s]);
      const label = pg.name + (BINS.length > 1 ? ` [${pg.bin}]` : '');
      console.log(`run ${r + 1} ${label}: ` + stages.map((s) => `${s} ${(run[s] / 1000).toFixed(3)}`).join(', ') + ' s');
      await context.close();
    }
  }
} finally {
  await browser.close();
}
for (const pg of pages) {
  console.log(`\n${pg.name}${BINS.length > 1 ? ` [${pg.bin}]` : ''}: ${pg.bodies} bodies, ${pg.frames} frames; page ${(pg.size / 1e6).toFixed(1)} MB (${(pg.size / 2 ** 20).toFixed(1)} MiB),` +
    ` data ${(pg.packed.bytes / 1e6).toFixed(1)} MB deflated to ${(100 * pg.packed.deflated / pg.packed.bytes).toFixed(0)} %; written in ${(pg.build / 1000).toFixed(2)} s`);
  console.log(`over ${RUNS} runs, min / median / max (s):`);
  for (const s of stages) {
    const v = pg.samples[s].slice().sort((a, b) => a - b);
    console.log(`  ${s.padEnd(12)} ${(v[0] / 1000).toFixed(3)} / ${(v[v.length >> 1] / 1000).toFixed(3)} / ${(v[v.length - 1] / 1000).toFixed(3)}`);
  }
}
