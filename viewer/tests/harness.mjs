// Shared by the browser tests, the screenshot script and the load benchmark: the kinspline
// binary, the pages made from the project's own data, headless Chromium, and the smoke tests'
// Firefox and WebKit with the checks they share.
import assert from 'node:assert/strict';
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

// ------------------------------------------------------------------ an X display (Firefox, WebKit)
/**
 * An Xvfb display of its own (Xvfb picks a free display number and writes it to the pipe,
 * -displayfd): `display` (":N") and `kill()`.
 */
export async function startXvfb() {
  const { spawn } = await import('node:child_process');
  const xvfb = spawn('/usr/bin/Xvfb', ['-displayfd', '3', '-screen', '0', '1400x1000x24', '-nolisten', 'tcp'], { stdio: ['ignore', 'ignore', 'pipe', 'pipe'] });
  const display = await new Promise((ok, fail) => {
    let text = '', err = '';
    xvfb.stdio[2].on('data', (d) => { err += d; });
    xvfb.stdio[3].on('data', (d) => { text += d; if (text.includes('\n')) ok(':' + text.trim()); });
    xvfb.on('exit', (code) => fail(new Error(`Xvfb exited (${code}): ${err}`)));
  });
  return { display, kill: () => xvfb.kill() };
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
  const puppeteer = (await import('puppeteer-core')).default;
  const xvfb = await startXvfb();
  try {
    const browser = await puppeteer.launch({
      browser: 'firefox', protocol: 'webDriverBiDi', executablePath: firefox, headless: false,
      env: { ...process.env, DISPLAY: xvfb.display },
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

// ------------------------------------------------------------------ WebKit
/**
 * WebKitGTK (the engine of Safari, not Safari itself: Safari does not run on Linux), driven by
 * selenium-webdriver over classic WebDriver through Debian's webkit2gtk-driver
 * (WebKitWebDriver, or $WEBKIT_WEBDRIVER), whose default browser is WebKitGTK's MiniBrowser;
 * windowed on an Xvfb display of its own, where Mesa's llvmpipe draws WebGL2. Or { skip } with
 * the reason when the driver or Xvfb is missing (an error instead when KINSPLINE_REQUIRE_WEBKIT=1).
 * `log` is the file the driver and the browser write their output to.
 */
export async function launchWebKit({ viewport = { width: 1280, height: 800 } } = {}) {
  const driverBin = process.env.WEBKIT_WEBDRIVER || '/usr/bin/WebKitWebDriver';
  const missing = [driverBin, '/usr/bin/Xvfb'].filter((f) => !existsSync(f));
  if (missing.length) {
    const why = `${missing.join(' and ')} not found (Debian: apt-get install --no-install-recommends webkit2gtk-driver xvfb)`;
    if (process.env.KINSPLINE_REQUIRE_WEBKIT === '1') throw new Error(`KINSPLINE_REQUIRE_WEBKIT=1 but ${why}`);
    return { skip: why };
  }
  const { openSync, closeSync } = await import('node:fs');
  const { Builder } = await import('selenium-webdriver');
  const { DriverService } = await import('selenium-webdriver/remote/index.js');
  const xvfb = await startXvfb();
  const log = join(workDir(), 'webkit.log');
  const fd = openSync(log, 'w');
  let service = null;
  try {
    service = new DriverService.Builder(driverBin).setLoopback(true)
      .setEnvironment({ ...process.env, DISPLAY: xvfb.display }).setStdio(['ignore', fd, fd]).build();
    const url = await service.start(20000);
    const driver = await new Builder().usingServer(url).withCapabilities({ browserName: 'MiniBrowser' }).build();
    await driver.manage().window().setRect({ x: 0, y: 0, ...viewport });
    const close = async () => {
      try { await driver.quit(); } finally { await service.kill(); xvfb.kill(); closeSync(fd); }
    };
    return { driver, log, close };
  } catch (e) {
    await service?.kill();
    xvfb.kill();
    closeSync(fd);
    throw new Error(`${e.message} (WebKitWebDriver's output: ${readFileSync(log, 'utf8').slice(-2000)})`);
  }
}

/**
 * Collects what the page reports, for a driver that cannot: WebKitWebDriver speaks classic
 * WebDriver only (no log endpoint; Debian's build refuses BiDi's webSocketUrl), and MiniBrowser
 * does not write an automated view's console to its output. Put first in the page's <head>, it
 * records console.error calls, uncaught errors (and failed loads of elements), unhandled
 * rejections, Content-Security-Policy violations, and alert/confirm/prompt calls (as dialogs,
 * not shown).
 */
const WEBKIT_LOG_SCRIPT = `<script>(() => {
  const log = window.__kinsplineTestLog = { errors: [], dialogs: [] };
  const error = console.error.bind(console);
  console.error = (...a) => { log.errors.push(a.map(String).join(' ')); error(...a); };
  addEventListener('error', (e) => log.errors.push(e.error ? String(e.error) : e.message || 'failed to load ' + (e.target.src || e.target.href || e.target.tagName)), true);
  addEventListener('unhandledrejection', (e) => log.errors.push('unhandled rejection: ' + String(e.reason)));
  addEventListener('securitypolicyviolation', (e) => log.errors.push('CSP violation: ' + e.violatedDirective + ' ' + e.blockedURI));
  for (const d of ['alert', 'confirm', 'prompt']) window[d] = (m) => { log.dialogs.push(d + ': ' + String(m)); };
})();</script>
`;

/**
 * Opens a copy of the page file (WEBKIT_LOG_SCRIPT added to its <head>) in WebKit; resolves when
 * the viewer is ready, to `page` (`evaluate(fn, ...args)` and `$$(selector)`, as puppeteer's)
 * and `readLog()` (the errors and dialogs reported so far).
 */
export async function openWebKit(webkit, file) {
  const { By } = await import('selenium-webdriver');
  const html = readFileSync(file, 'utf8');
  const head = html.indexOf('</head>');
  if (head < 0) throw new Error(`${file}: no </head>`);
  const copy = file.replace(/\.html$/, '') + '.webkit.html';
  writeFileSync(copy, html.slice(0, head) + WEBKIT_LOG_SCRIPT + html.slice(head));
  const { driver } = webkit;
  await driver.get(pathToFileURL(copy).href);
  const page = { evaluate: (fn, ...args) => driver.executeScript(fn, ...args), $$: (selector) => driver.findElements(By.css(selector)) };
  const readLog = () => page.evaluate(() => window.__kinsplineTestLog);
  try {
    await driver.wait(() => page.evaluate(() => !!(window.kinsplineView && window.kinsplineView.ready)), 20000, 'viewer not ready', 50);
  } catch (e) {
    const shown = await page.evaluate(() => document.getElementById('message').textContent).catch(() => '');
    const log = await readLog().catch(() => null);
    throw new Error(`the viewer did not become ready in WebKit: ${shown || e.message}; errors: ${log ? log.errors.join('; ') : '(none read)'}`);
  }
  return { page, readLog };
}

// ------------------------------------------------------------------ the smoke tests' checks
// Shared by firefox.test.mjs and webkit.test.mjs. `page` has puppeteer's `evaluate(fn, ...args)`
// and `$$(selector)` (puppeteer's page, or openWebKit's); `readLog()` resolves to the errors and
// dialogs the page reported ({ errors: [...], dialogs: [...] }).

/** Pixels of an image that are not pure white (the viewer's background). */
export function drawn(img) {
  let n = 0;
  for (let i = 0; i < img.data.length; i += 4) if (img.data[i] !== 255 || img.data[i + 1] !== 255 || img.data[i + 2] !== 255) n++;
  return n;
}

/** Pixels that differ between two images of one size. */
export function differing(a, b) {
  assert.equal(a.data.length, b.data.length);
  let n = 0;
  for (let i = 0; i < a.data.length; i += 4) if (a.data[i] !== b.data[i] || a.data[i + 1] !== b.data[i + 1] || a.data[i + 2] !== b.data[i + 2]) n++;
  return n;
}

/** Sets the parameter through the timeline slider's input event, with `page.evaluate`. */
export function slide(page, value) {
  return page.evaluate((v) => {
    const el = document.getElementById('time');
    el.value = String(v);
    el.dispatchEvent(new Event('input', { bubbles: true }));
  }, value);
}

/**
 * A page made by demoPage, carpalPage…, open in `engine` (its user agent matches `agent`): the
 * canvas is drawn at the parameter value at[0], the timeline marks every distinct key value,
 * seeking to at[1] changes the picture, and no error was reported.
 */
export async function smokeChecks(page, readLog, made, at, { engine, agent }) {
  assert.match(await page.evaluate(() => navigator.userAgent), agent, `the browser is ${engine}`);
  await slide(page, at[0]);
  const a = await pixels(page);
  assert.ok(drawn(a) > 0.002 * a.width * a.height, `the canvas is blank in ${engine} (${drawn(a)} drawn pixels)`);
  const marks = await page.evaluate(() => document.querySelectorAll('#marks .mark').length);
  assert.equal(marks, distinctColumn(made.keys, made.parameter), 'timeline marks vs distinct key values');
  await slide(page, at[1]);
  const b = await pixels(page);
  assert.ok(differing(a, b) > 50, `seeking from ${at[0]} to ${at[1]} changed ${differing(a, b)} pixels only`);
  assert.deepEqual((await readLog()).errors, [], `console errors in ${engine}`);
}

/** Clicking every body's legend checkbox off leaves an empty canvas, without errors. */
export async function bodiesOffChecks(page, readLog) {
  const boxes = await page.$$('#body-list input[data-body]');
  assert.ok(boxes.length > 0, 'no body checkbox');
  for (const box of boxes) await box.click();
  const img = await pixels(page);
  assert.equal(drawn(img), 0, 'bodies toggled off are still drawn');
  assert.deepEqual((await readLog()).errors, []);
}

/** xssPage's hostile body name shows as text; no script runs, no element is injected. */
export async function xssChecks(page, readLog) {
  const names = await page.evaluate(() => [...document.querySelectorAll('#body-list .name')].map((e) => e.textContent));
  assert.ok(names.includes(XSS_NAME), `legend names: ${JSON.stringify(names)}`);
  assert.equal(await page.evaluate(() => document.querySelectorAll('img').length), 0, 'an <img> was injected');
  const log = await readLog();
  assert.deepEqual(log.dialogs, [], 'a dialog opened');
  assert.deepEqual(log.errors, []);
}
