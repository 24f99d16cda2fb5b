// Shared by the browser tests, the screenshot script and the load benchmark: the kinspline
// binary, the pages made from the project's own data, and headless Chromium.
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

export const HERE = dirname(fileURLToPath(import.meta.url));
export const REPO = resolve(HERE, '..', '..');

/** The kinspline binary: $KINSPLINE_BIN, else the workspace's debug build. */
export function kinsplineBin() {
  const bin = process.env.KINSPLINE_BIN || join(REPO, 'target', 'debug', 'kinspline');
  if (!existsSync(bin)) throw new Error(`${bin} does not exist: run \`cargo build -p kinspline-cli\` first (or set KINSPLINE_BIN)`);
  return bin;
}

/** Runs kinspline; returns its standard output. Throws with its standard error on failure. */
export function kinspline(args, options = {}) {
  return execFileSync(kinsplineBin(), args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'], ...options });
}

export function workDir() {
  return mkdtempSync(join(tmpdir(), 'kinspline-view-'));
}

/** Distinct values of a CSV column (the number of key marks the timeline must show). */
export function distinctColumn(csvPath, column) {
  const lines = readFileSync(csvPath, 'utf8').trim().split(/\r?\n/);
  const header = lines[0].split(',');
  const c = header.indexOf(column);
  if (c < 0) throw new Error(`${csvPath}: no column ${column}`);
  return new Set(lines.slice(1).map((l) => Number(l.split(',')[c]))).size;
}

// ------------------------------------------------------------------ the project's own data
/** The embedded demo: keys (6 Hz) and the 30 Hz gold standard. */
export function demoPage(dir, extra = []) {
  kinspline(['demo', '--output', join(dir, 'demo')]);
  const keys = join(dir, 'demo', 'keys.csv');
  const page = join(dir, extra.length ? `demo-${extra.join('').replace(/[^A-Za-z0-9]/g, '')}.html` : 'demo.html');
  kinspline(['view', keys, '--gold', join(dir, 'demo', 'gold.csv'), '--per-segment', '10', '--unit', 'mm', ...extra, '-o', page]);
  return { page, keys, parameter: 'time' };
}

const CARPALS = ['scaphoid', 'lunate', 'triquetrum', 'pisiform', 'trapezium', 'trapezoid', 'capitate', 'hamate'];
/** Wrist flexion angles (deg) of the ten scans: uneven, as CT positions are. */
const FLEXION = [-60, -45, -30, -15, 0, 10, 25, 40, 50, 60];

/**
 * A CT-like multi-body table: eight carpal bones scanned at ten wrist flexion angles, each bone
 * turning by its own fraction of the flexion about its own (tilted) axis through a common wrist
 * centre, with a little deviation coupling. Quaternions scalar first, millimetres.
 */
export function carpalTable(names = CARPALS) {
  const rows = ['body,flexion_deg,qw,qx,qy,qz,x,y,z'];
  names.forEach((name, b) => {
    const base = [12 * (b % 4) - 18, 9 * Math.floor(b / 4) - 4, 3 * Math.sin(b)];
    const share = 0.35 + 0.08 * b; // the bone's share of the wrist's flexion
    const tilt = 0.15 * (b - 3.5);
    const axis = [Math.sin(tilt), 0.2 * Math.cos(b), Math.cos(tilt)];
    const len = Math.hypot(...axis);
    const n = axis.map((v) => v / len);
    for (const f of FLEXION) {
      const phi = (share * f + 4 * Math.sin(f / 25 + b)) * Math.PI / 180;
      const q = [Math.cos(phi / 2), ...n.map((v) => v * Math.sin(phi / 2))];
      // x_g = R (p - c) + c with the wrist centre c 30 mm proximal.
      const c = [0, -30, 0];
      const p = base.map((v, i) => v - c[i]);
      const r = rotate(q, p).map((v, i) => v + c[i] + 0.02 * f * (i === 2 ? 1 : 0));
      rows.push([name, f, ...q.map((v) => v.toFixed(9)), ...r.map((v) => v.toFixed(6))].join(','));
    }
  });
  return rows.join('\n') + '\n';
}

function rotate(q, v) {
  const [w, x, y, z] = q;
  const t = [2 * (y * v[2] - z * v[1]), 2 * (z * v[0] - x * v[2]), 2 * (x * v[1] - y * v[0])];
  return [v[0] + w * t[0] + y * t[2] - z * t[1], v[1] + w * t[1] + z * t[0] - x * t[2], v[2] + w * t[2] + x * t[1] - y * t[0]];
}

export function carpalPage(dir, extra = [], name = 'carpals.html') {
  const keys = join(dir, 'carpals.csv');
  writeFileSync(keys, carpalTable());
  const page = join(dir, name);
  kinspline(['view', keys, '--by', 'flexion_deg', '--per-segment', '12', '--unit', 'mm', ...extra, '-o', page]);
  return { page, keys, parameter: 'flexion_deg' };
}

export const XSS_NAME = '</script><img src=x onerror=alert(1)>';
export function xssPage(dir) {
  const keys = join(dir, 'xss.csv');
  writeFileSync(keys, carpalTable([XSS_NAME, 'lunate']));
  const page = join(dir, 'xss.html');
  kinspline(['view', keys, '--by', 'flexion_deg', '-o', page]);
  return { page, keys, parameter: 'flexion_deg' };
}

/** ../shared/data from the repository root, or null (with the reason) when it is absent. */
export function sharedData() {
  const root = resolve(REPO, '..', 'shared', 'data');
  if (existsSync(root)) return root;
  if (process.env.KINSPLINE_REQUIRE_SHARED_DATA === '1') throw new Error(`KINSPLINE_REQUIRE_SHARED_DATA=1 but ${root} does not exist`);
  return null;
}

/** The racing trial's rigid technical clusters (complete or nearly, SD under 1.1 mm; ../shared/data/README.md). */
export const RACING_CLUSTERS = {
  ArmR: 'ArmR1,ArmR2,ArmR3', ForearmR: 'ForearmR1,ForearmR2,ForearmR3', GloveR: 'GloveR1,GloveR2,GloveR3',
  ArmL: 'ArmL1,ArmL2,ArmL3', ForearmL: 'ForearmL1,ForearmL2,ForearmL3', GloveL: 'GloveL1,GloveL2,GloveL3',
  Head: 'Head1,Head2,Head3', Wheelchair: 'WheelchairRearR,WheelchairRearL,WheelchairFront',
};

/**
 * A marker trial of the shared recordings: the Optotrak wheelchair-racing trial, clusters
 * tracked at 70 Hz by `kinspline markers` (by default the right arm and forearm), every 10th
 * pose kept as keys, the full 70 Hz track as the gold standard and the markers themselves shown;
 * interpolated at 70 Hz, or with `sampling` (e.g. ['--per-segment', '100']).
 */
export function markerPage(dir, data, { names = ['ArmR', 'ForearmR'], sampling = ['--rate', '70'], name = 'arm' } = {}) {
  const trial = join(data, 'kineticstoolkit', 'kinematics_racing_propulsion.c3d');
  const clusters = names.map((n) => RACING_CLUSTERS[n]);
  const full = join(dir, `${name}-70hz.csv`);
  kinspline(['markers', trial, ...names.flatMap((n, i) => ['--cluster', clusters[i], '--name', n]), '--rate', '70', '-o', full]);
  const lines = readFileSync(full, 'utf8').trim().split('\n');
  const perBody = new Map();
  const kept = [lines[0]];
  for (const l of lines.slice(1)) {
    const body = l.split(',')[0];
    const k = perBody.get(body) || 0;
    if (k % 10 === 0) kept.push(l);
    perBody.set(body, k + 1);
  }
  const keys = join(dir, `${name}-keys.csv`);
  writeFileSync(keys, kept.join('\n') + '\n');
  const page = join(dir, `${name}.html`);
  kinspline(['view', keys, ...sampling, '--gold', full, '--markers', trial, '--markers-rate', '70',
    ...clusters.flatMap((c) => ['--cluster', c]), '--up', 'z', '--unit', 'm', '-o', page]);
  return { page, keys, parameter: 'time' };
}

// ------------------------------------------------------------------ the browser
/** Debian's Chromium, headless, with the flags this machine's closed network needs. */
export async function launch() {
  return chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--enable-unsafe-swiftshader', '--use-angle=swiftshader'],
  });
}

/**
 * Opens a page file; collects console errors, page errors, dialogs and every request made.
 * Resolves when the viewer says it is ready. `initScript` runs in the page before its own.
 */
export async function open(browser, file, viewport = { width: 1280, height: 800 }, initScript = null) {
  const context = await browser.newContext({ viewport, deviceScaleFactor: 1, acceptDownloads: true });
  const page = await context.newPage();
  if (initScript) await page.addInitScript(initScript);
  const log = { errors: [], dialogs: [], requests: [] };
  page.on('console', (m) => { if (m.type() === 'error') log.errors.push(m.text()); });
  page.on('pageerror', (e) => log.errors.push(String(e)));
  page.on('dialog', async (d) => { log.dialogs.push(d.message()); await d.dismiss(); });
  page.on('request', (r) => log.requests.push(r.url()));
  await page.goto(pathToFileURL(file).href);
  await page.waitForFunction(() => window.kinsplineView && window.kinsplineView.ready, null, { timeout: 20000 });
  return { page, context, log };
}

/** The WebGL canvas's pixels (RGBA, row by row) as drawn, without the HTML panels over it. */
export async function pixels(page) {
  const { width, height, data } = await page.evaluate(() => {
    const c = document.getElementById('scene');
    const copy = document.createElement('canvas');
    copy.width = c.width;
    copy.height = c.height;
    const ctx = copy.getContext('2d');
    ctx.drawImage(c, 0, 0);
    const img = ctx.getImageData(0, 0, c.width, c.height);
    let bin = '';
    const u = img.data;
    for (let i = 0; i < u.length; i += 0x8000) bin += String.fromCharCode.apply(null, u.subarray(i, i + 0x8000));
    return { width: c.width, height: c.height, data: btoa(bin) };
  });
  return { width, height, data: Buffer.from(data, 'base64') };
}

/** Sets the parameter through the timeline slider, as a person dragging it would. */
export async function seek(page, value) {
  await page.locator('#time').evaluate((el, v) => { el.value = String(v); el.dispatchEvent(new Event('input', { bubbles: true })); }, value);
}

/** Sets a layer's legend checkbox. */
export async function setLayer(page, id, on) {
  await page.locator(`#layer-list input[data-layer="${id}"]`).setChecked(on);
}

// ------------------------------------------------------------------ Firefox
/**
 * Debian's Firefox ESR ($FIREFOX, else /usr/bin/firefox-esr), driven by puppeteer-core over
 * WebDriver BiDi, or null with the reason when it is absent (an error instead when
 * KINSPLINE_REQUIRE_FIREFOX=1). Headless Firefox has no WebGL without a GPU (its only GL path
 * on Linux needs a display: "tryNativeGL … FEATURE_FAILURE_WEBGL_EXHAUSTED_DRIVERS"), so it
 * runs windowed on an Xvfb display of its own, where Mesa's llvmpipe draws WebGL2 (with
 * Firefox's default preferences, as puppeteer sets them for automation).
 */
export async function launchFirefox() {
  const firefox = process.env.FIREFOX || '/usr/bin/firefox-esr';
  const missing = [firefox, '/usr/bin/Xvfb'].filter((f) => !existsSync(f));
  if (missing.length) {
    const why = `${missing.join(' and ')} not found (Debian: apt-get install firefox-esr xvfb)`;
    if (process.env.KINSPLINE_REQUIRE_FIREFOX === '1') throw new Error(`KINSPLINE_REQUIRE_FIREFOX=1 but ${why}`);
    return { skip: why };
  }
  const { spawn } = await import('node:child_process');
  const puppeteer = (await import('puppeteer-core')).default;
  // Xvfb picks a free display and writes its number to the pipe (-displayfd).
  const xvfb = spawn('/usr/bin/Xvfb', ['-displayfd', '3', '-screen', '0', '1400x1000x24', '-nolisten', 'tcp'], { stdio: ['ignore', 'ignore', 'pipe', 'pipe'] });
  const display = await new Promise((ok, fail) => {
    let text = '', err = '';
    xvfb.stdio[2].on('data', (d) => { err += d; });
    xvfb.stdio[3].on('data', (d) => { text += d; if (text.includes('\n')) ok(':' + text.trim()); });
    xvfb.on('exit', (code) => fail(new Error(`Xvfb exited (${code}): ${err}`)));
  });
  try {
    const browser = await puppeteer.launch({
      browser: 'firefox', protocol: 'webDriverBiDi', executablePath: firefox, headless: false,
      env: { ...process.env, DISPLAY: display },
    });
    return { browser, close: async () => { try { await browser.close(); } finally { xvfb.kill(); } } };
  } catch (e) {
    xvfb.kill();
    throw e;
  }
}

/** Opens a page file in Firefox (puppeteer), collecting errors and dialogs; resolves when the viewer is ready. */
export async function openFirefox(browser, file, viewport = { width: 1280, height: 800 }) {
  const page = await browser.newPage();
  await page.setViewport(viewport);
  const log = { errors: [], dialogs: [] };
  page.on('console', (m) => { if (m.type() === 'error') log.errors.push(m.text()); });
  page.on('pageerror', (e) => log.errors.push(String(e)));
  page.on('dialog', async (d) => { log.dialogs.push(d.message()); await d.dismiss(); });
  await page.goto(pathToFileURL(file).href);
  try {
    await page.waitForFunction(() => window.kinsplineView && window.kinsplineView.ready, { timeout: 20000, polling: 50 });
  } catch (e) {
    const shown = await page.evaluate(() => document.getElementById('message').textContent).catch(() => '');
    throw new Error(`the viewer did not become ready in Firefox: ${shown || e.message}; errors: ${log.errors.join('; ')}`);
  }
  return { page, log };
}
