// Browser tests of `kinspline view`: generated pages opened from file:// in headless Chromium.
//   npm ci && npm test          (in viewer/tests, after `cargo build -p kinspline-cli`)
import { after, before, describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import {
  XSS_NAME, carpalPage, demoPage, distinctColumn, kinspline, launch, markerPage, open, pixels, seek, setLayer, sharedData,
  workDir, xssPage,
} from './harness.mjs';

const dir = workDir();
/** A suite that hangs fails after this long (ms): a shared two-core machine runs one in 10–60 s. */
const SUITE_TIMEOUT = 300000;
let browser;
before(async () => { browser = await launch(); });
after(async () => { await browser?.close(); });

/** Layers that change with the parameter; the others (keys, path) must not. */
const MOVING_LAYERS = ['interpolation', 'axes', 'gold', 'markers', 'trail'];

const BACKGROUND = [255, 255, 255];
function nonBackground(img) {
  let n = 0;
  for (let i = 0; i < img.data.length; i += 4) {
    if (img.data[i] !== BACKGROUND[0] || img.data[i + 1] !== BACKGROUND[1] || img.data[i + 2] !== BACKGROUND[2]) n++;
  }
  return n;
}
function colours(img) {
  const s = new Set();
  for (let i = 0; i < img.data.length; i += 4) s.add((img.data[i] << 16) | (img.data[i + 1] << 8) | img.data[i + 2]);
  return s.size;
}
/** Per-pixel mask where two images differ. */
function differ(a, b) {
  assert.equal(a.data.length, b.data.length);
  const m = new Uint8Array(a.width * a.height);
  for (let p = 0; p < m.length; p++) {
    const i = 4 * p;
    if (a.data[i] !== b.data[i] || a.data[i + 1] !== b.data[i + 1] || a.data[i + 2] !== b.data[i + 2]) m[p] = 1;
  }
  return m;
}
const count = (m) => m.reduce((s, v) => s + v, 0);
/** The mask grown by `r` pixels (antialiased edges of a line reach one pixel beyond it). */
function dilate(m, w, h, r) {
  const out = new Uint8Array(m.length);
  for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) {
    if (!m[y * w + x]) continue;
    for (let dy = -r; dy <= r; dy++) for (let dx = -r; dx <= r; dx++) {
      const yy = y + dy, xx = x + dx;
      if (yy >= 0 && yy < h && xx >= 0 && xx < w) out[yy * w + xx] = 1;
    }
  }
  return out;
}
/** Centroid of a mask's pixels. */
function centroid(m, w) {
  let sx = 0, sy = 0, n = 0;
  for (let p = 0; p < m.length; p++) if (m[p]) { sx += p % w; sy += Math.floor(p / w); n++; }
  return { x: sx / n, y: sy / n, n };
}

async function setLayers(page, ids, on) { for (const id of ids) if (await page.locator(`#layer-list input[data-layer="${id}"]`).count()) await setLayer(page, id, on); }

/** The checks every page must pass. */
async function commonChecks(made, expected) {
  const { page, log, context } = await open(browser, made.page);
  try {
    const img = await pixels(page);
    assert.ok(nonBackground(img) > 0.002 * img.width * img.height, `the canvas is blank (${nonBackground(img)} drawn pixels)`);
    assert.ok(colours(img) >= 4, 'the canvas has fewer than four colours');
    // The timeline marks every key parameter value of the table.
    const marks = await page.locator('#marks .mark').count();
    assert.equal(marks, distinctColumn(made.keys, made.parameter), 'timeline marks vs distinct key values');
    assert.equal(await page.locator('#body-list input[data-body]').count(), expected.bodies, 'one legend toggle per body');
    assert.match(await page.locator('#parameter').textContent(), new RegExp(`^${made.parameter} = `));
    // Nothing but the page itself is fetched (no network, no server).
    const foreign = log.requests.filter((u) => u !== pathToFileURL(made.page).href && !u.startsWith('blob:') && !u.startsWith('data:'));
    assert.deepEqual(foreign, [], 'requests other than the page');
    assert.deepEqual(log.errors, [], 'console errors');
  } finally {
    await context.close();
  }
}

/**
 * Seeks to two parameter values: the canvas must change, only inside the footprint of the
 * layers that move (their pixels at either value, found by switching them off), and the
 * layers that do not move (keys, paths) must be identical at both values.
 */
async function motionIsLocal(made, p1, p2) {
  const { page, log, context } = await open(browser, made.page);
  try {
    const shot = async (p, moving) => { await setLayers(page, MOVING_LAYERS, moving); await seek(page, p); return pixels(page); };
    await setLayer(page, 'trail', false);
    const a1 = await shot(p1, true), s1 = await shot(p1, false);
    const a2 = await shot(p2, true), s2 = await shot(p2, false);
    await setLayers(page, ['interpolation', 'axes', 'gold', 'markers'], true);
    const still = differ(s1, s2);
    assert.equal(count(still), 0, `the layers that do not move changed in ${count(still)} pixels`);
    const changed = differ(a1, a2);
    const w = a1.width, h = a1.height;
    assert.ok(count(changed) > 200, `seeking from ${p1} to ${p2} changed only ${count(changed)} pixels`);
    const m1 = differ(a1, s1), m2 = differ(a2, s2);
    const footprint = dilate(m1.map((v, i) => v | m2[i]), w, h, 1);
    let outside = 0;
    for (let i = 0; i < changed.length; i++) if (changed[i] && !footprint[i]) outside++;
    assert.equal(outside, 0, `${outside} changed pixels lie outside the moving layers' footprint`);
    // The footprint is a small part of the picture: the change is local, not a redraw of everything.
    assert.ok(count(footprint) < 0.25 * w * h, 'the moving layers cover a quarter of the canvas');
    // What moves (grey triads, axes, gold, markers) is somewhere else on the screen.
    const c1 = centroid(m1, w), c2 = centroid(m2, w);
    assert.ok(c1.n > 50 && c2.n > 50, 'the moving layers draw (almost) nothing');
    assert.ok(Math.hypot(c1.x - c2.x, c1.y - c2.y) > 2, 'the moving layers did not move on the screen');
    assert.deepEqual(log.errors, []);
  } finally {
    await context.close();
  }
}

describe('the demo page', { timeout: SUITE_TIMEOUT }, () => {
  const made = demoPage(dir);
  test('draws, marks the 37 keys, and fetches nothing', async () => { await commonChecks(made, { bodies: 1 }); });
  test('seeking changes the picture where the body moved and nowhere else', async () => { await motionIsLocal(made, 0.9, 2.3); });

  test('keyboard: space plays and pauses, arrows step one frame', async () => {
    const { page, log, context } = await open(browser, made.page);
    try {
      const frames = await page.evaluate(() => window.kinsplineView.bodies[0].frames);
      await seek(page, frames[5]);
      await page.keyboard.press('ArrowRight');
      assert.equal(await page.evaluate(() => window.kinsplineView.parameter), frames[6]);
      await page.keyboard.press('ArrowLeft');
      await page.keyboard.press('ArrowLeft');
      assert.equal(await page.evaluate(() => window.kinsplineView.parameter), frames[4]);
      const start = await page.evaluate(() => window.kinsplineView.parameter);
      await page.keyboard.press(' ');
      await page.waitForFunction((s) => window.kinsplineView.parameter > s + 0.05, start, { timeout: 5000 });
      await page.keyboard.press(' ');
      const paused = await page.evaluate(() => window.kinsplineView.parameter);
      await page.waitForTimeout(300);
      assert.equal(await page.evaluate(() => window.kinsplineView.parameter), paused, 'still moving after pause');
      assert.deepEqual(log.errors, []);
    } finally {
      await context.close();
    }
  });

  test('the readout at a key agrees with `kinspline ham` (φ and t_ham)', async () => {
    const ham = kinspline(['ham', made.keys]).trim().split('\n');
    const header = ham[0].split(',');
    const row = ham[12].split(',');
    const value = (name) => Number(row[header.indexOf(name)]);
    const { page, context } = await open(browser, made.page);
    try {
      await seek(page, value('time'));
      const text = await page.locator('#pose').textContent();
      const phi = Number(/phi = (-?[\d.]+) deg/.exec(text)[1]);
      const tHam = Number(/t_ham = (-?[\d.]+)/.exec(text)[1]);
      const phiName = header.find((h) => h.startsWith('phi'));
      const phiDeg = phiName.includes('deg') ? value(phiName) : value(phiName) * 180 / Math.PI;
      // Float32 data and three decimals in the readout.
      assert.ok(Math.abs(phi - phiDeg) < 2e-3, `φ ${phi} vs ham ${phiDeg}`);
      assert.ok(Math.abs(tHam - value('t_ham')) < 2e-3, `t_ham ${tHam} vs ham ${value('t_ham')}`);
    } finally {
      await context.close();
    }
  });

  test('without a native base64 decoder (as in browsers without Uint8Array.prototype.setFromBase64) the page draws the same', async () => {
    const native = await open(browser, made.page);
    const fallback = await open(browser, made.page, undefined, () => { delete Uint8Array.prototype.setFromBase64; });
    try {
      assert.equal(await native.page.evaluate(() => typeof Uint8Array.prototype.setFromBase64), 'function', 'this Chromium has no native decoder to compare with');
      assert.equal(await fallback.page.evaluate(() => typeof Uint8Array.prototype.setFromBase64), 'undefined');
      for (const p of [0.9, 2.3]) {
        await seek(native.page, p);
        await seek(fallback.page, p);
        assert.equal(count(differ(await pixels(native.page), await pixels(fallback.page))), 0, `the pictures differ at ${p}`);
        assert.equal(await native.page.locator('#pose').textContent(), await fallback.page.locator('#pose').textContent());
      }
      assert.deepEqual([...native.log.errors, ...fallback.log.errors], []);
    } finally {
      await native.context.close();
      await fallback.context.close();
    }
  });

  test('multisampling off under SwiftShader; on a GPU (its name faked) a fresh canvas with it, drawing the same scene', async () => {
    const software = await open(browser, made.page);
    // The renderer's name as a GPU's: the page must replace its context by a multisampled one.
    const gpu = await open(browser, made.page, undefined, () => {
      const get = WebGL2RenderingContext.prototype.getParameter;
      WebGL2RenderingContext.prototype.getParameter = function (name) {
        const info = this.getExtension('WEBGL_debug_renderer_info');
        return info && name === info.UNMASKED_RENDERER_WEBGL ? 'ANGLE (Test GPU)' : get.call(this, name);
      };
    });
    try {
      const state = (page) => page.evaluate(() => ({
        canvases: document.querySelectorAll('canvas').length,
        antialias: document.getElementById('scene').getContext('webgl2').getContextAttributes().antialias,
      }));
      assert.deepEqual(await state(software.page), { canvases: 1, antialias: false }, 'SwiftShader: one canvas, no multisampling');
      assert.deepEqual(await state(gpu.page), { canvases: 1, antialias: true }, 'a GPU: the canvas replaced by one with multisampling');
      for (const p of [0.9, 2.3]) {
        await seek(software.page, p);
        await seek(gpu.page, p);
        const a = await pixels(software.page), b = await pixels(gpu.page);
        assert.ok(nonBackground(b) > 0.002 * b.width * b.height, `the multisampled canvas is blank at ${p}`);
        // Multisampling changes the lines' edges, not where they are: each picture's drawn
        // pixels lie within 2 pixels of the other's.
        const drawnMask = (img) => { const m = new Uint8Array(img.width * img.height); for (let q = 0; q < m.length; q++) if (img.data[4 * q] !== 255 || img.data[4 * q + 1] !== 255 || img.data[4 * q + 2] !== 255) m[q] = 1; return m; };
        const ma = drawnMask(a), mb = drawnMask(b);
        const outside = (m, near) => m.reduce((n, v, q) => n + (v && !near[q] ? 1 : 0), 0);
        const stray = [outside(mb, dilate(ma, a.width, a.height, 2)), outside(ma, dilate(mb, b.width, b.height, 2))];
        assert.ok(stray[0] <= 0.01 * count(mb) && stray[1] <= 0.01 * count(ma), `at ${p}, ${stray[0]} of ${count(mb)} multisampled and ${stray[1]} of ${count(ma)} aliased pixels are not near the other picture's`);
        assert.equal(await software.page.locator('#pose').textContent(), await gpu.page.locator('#pose').textContent());
      }
      // The orbit handler is on the canvas in the page.
      const before = await pixels(gpu.page);
      const box = await gpu.page.locator('#scene').boundingBox();
      await gpu.page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
      await gpu.page.mouse.down();
      await gpu.page.mouse.move(box.x + box.width / 2 + 80, box.y + box.height / 2 + 10, { steps: 4 });
      await gpu.page.mouse.up();
      assert.ok(count(differ(before, await pixels(gpu.page))) > 100, 'dragging on the replaced canvas does not orbit');
      assert.deepEqual([...software.log.errors, ...gpu.log.errors], []);
    } finally {
      await software.context.close();
      await gpu.context.close();
    }
  });

  test('PNG export downloads a PNG of the canvas', async () => {
    const { page, log, context } = await open(browser, made.page);
    try {
      const [download] = await Promise.all([page.waitForEvent('download'), page.click('#png')]);
      const file = join(dir, 'export.png');
      await download.saveAs(file);
      const png = readFileSync(file);
      assert.deepEqual([...png.subarray(0, 8)], [137, 80, 78, 71, 13, 10, 26, 10], 'PNG signature');
      const size = await page.evaluate(() => [document.getElementById('scene').width, document.getElementById('scene').height]);
      assert.deepEqual([png.readUInt32BE(16), png.readUInt32BE(20)], size, 'PNG size = canvas size');
      assert.ok(png.length > 5000, 'the PNG is too small to hold the picture');
      assert.match(download.suggestedFilename(), /^kinspline-view-time-.*\.png$/);
      assert.deepEqual(log.errors, []);
    } finally {
      await context.close();
    }
  });
});

describe('the ghost trail every n-th frame', { timeout: SUITE_TIMEOUT }, () => {
  const made = demoPage(dir, ['--ghost-every', '3']);
  test('--ghost-every sets the spacing, the legend field changes it', async () => {
    const { page, log, context } = await open(browser, made.page);
    try {
      const frames = (await page.evaluate(() => window.kinsplineView.bodies[0].frames)).length;
      assert.equal(await page.inputValue('#ghost-every'), '3');
      assert.equal(await page.evaluate(() => window.kinsplineView.ghostEvery), 3);
      // Only the trail drawn: its triads at every 3rd frame, then at every 30th.
      await setLayers(page, ['keys', 'interpolation', 'path', 'axes', 'gold'], false);
      await setLayer(page, 'trail', true);
      const dense = await pixels(page);
      assert.deepEqual(await page.evaluate(() => window.kinsplineView.ghostTriads), [Math.ceil(frames / 3)]);
      await page.fill('#ghost-every', '30');
      await page.dispatchEvent('#ghost-every', 'change');
      const sparse = await pixels(page);
      assert.deepEqual(await page.evaluate(() => window.kinsplineView.ghostTriads), [Math.ceil(frames / 30)]);
      assert.ok(nonBackground(sparse) > 100, 'the sparse trail draws nothing');
      assert.ok(nonBackground(sparse) < nonBackground(dense), 'every 30th frame draws as much as every 3rd');
      // What is not a positive whole number is refused: the field keeps the spacing.
      await page.fill('#ghost-every', '0');
      await page.dispatchEvent('#ghost-every', 'change');
      assert.equal(await page.inputValue('#ghost-every'), '30');
      assert.deepEqual(log.errors, []);
    } finally {
      await context.close();
    }
  });
});

describe('a multi-body CT-like table (eight carpal bones, by flexion angle)', { timeout: SUITE_TIMEOUT }, () => {
  const made = carpalPage(dir);
  test('draws, marks the ten scans, one toggle per bone', async () => { await commonChecks(made, { bodies: 8 }); });
  test('seeking changes the picture where the bones moved and nowhere else', async () => { await motionIsLocal(made, -40, 35); });

  test('toggling a body hides it', async () => {
    const { page, log, context } = await open(browser, made.page);
    try {
      await seek(page, 12);
      const all = await pixels(page);
      const toggles = page.locator('#body-list input[data-body]');
      await toggles.nth(2).setChecked(false);
      const without = await pixels(page);
      assert.ok(count(differ(all, without)) > 100, 'hiding a bone changed nothing');
      await toggles.nth(2).setChecked(true);
      assert.equal(count(differ(all, await pixels(page))), 0, 'showing it again does not restore the picture');
      for (let i = 0; i < 8; i++) await toggles.nth(i).setChecked(false);
      assert.equal(nonBackground(await pixels(page)), 0, 'with every bone hidden the canvas is not empty');
      await toggles.nth(2).setChecked(true);
      const one = await pixels(page);
      assert.ok(nonBackground(one) > 100, 'one bone shown draws nothing');
      assert.ok(nonBackground(one) < nonBackground(all), 'one bone draws as much as eight');
      assert.deepEqual(log.errors, []);
    } finally {
      await context.close();
    }
  });

  test('views, up axis and projection change the picture', async () => {
    const { page, log, context } = await open(browser, made.page);
    try {
      const before = await pixels(page);
      const shots = [];
      for (const v of ['front', 'side', 'top']) { await page.click(`[data-view="${v}"]`); shots.push(await pixels(page)); }
      await page.selectOption('#up', 'z');
      shots.push(await pixels(page));
      await page.click('#projection');
      shots.push(await pixels(page));
      for (const s of shots) assert.ok(nonBackground(s) > 100);
      let prev = before;
      for (const s of shots) { assert.ok(count(differ(prev, s)) > 100, 'a view control changed nothing'); prev = s; }
      assert.deepEqual(log.errors, []);
    } finally {
      await context.close();
    }
  });
});

describe('the anterior axis', { timeout: SUITE_TIMEOUT }, () => {
  const made = carpalPage(dir);
  const fromX = carpalPage(dir, ['--anterior', 'x'], 'carpals-anterior-x.html');
  test('front, side and the anterior axis: front from +x is side from +z, from -z it is another picture', async () => {
    const { page, log, context } = await open(browser, made.page);
    const other = await open(browser, fromX.page);
    try {
      assert.equal(await page.inputValue('#anterior'), 'z', 'Y up: anterior +z by default');
      assert.equal(await other.page.inputValue('#anterior'), 'x', '--anterior x');
      // Along the up axis is no anterior choice.
      assert.ok(await page.locator('#anterior option[value="y"]').evaluate((o) => o.disabled), 'the up axis is an anterior choice');
      await page.click('[data-view="side"]');
      const side = await pixels(page);
      await other.page.click('[data-view="front"]');
      assert.equal(count(differ(side, await pixels(other.page))), 0, 'the front view from +x is not the side view from +z');
      await page.selectOption('#anterior', 'x');
      await page.click('[data-view="front"]');
      assert.equal(count(differ(side, await pixels(page))), 0, 'choosing +x in the page is not --anterior x');
      await page.selectOption('#anterior', 'z');
      const front = await pixels(page);
      await page.selectOption('#anterior', '-z');
      const back = await pixels(page);
      assert.ok(nonBackground(back) > 100);
      assert.ok(count(differ(front, back)) > 100, 'the front view from -z is the one from +z');
      // Z up: +z is no longer an anterior choice; the default (-y) replaces it.
      await page.selectOption('#up', 'z');
      assert.equal(await page.inputValue('#anterior'), '-y');
      assert.ok(await page.locator('#anterior option[value="z"]').evaluate((o) => o.disabled), 'the up axis is an anterior choice');
      assert.deepEqual([...log.errors, ...other.log.errors], []);
    } finally {
      await context.close();
      await other.context.close();
    }
  });
});

describe('a hostile body name', { timeout: SUITE_TIMEOUT }, () => {
  const made = xssPage(dir);
  test('shows as text and runs nothing', async () => {
    const html = readFileSync(made.page, 'utf8');
    assert.ok(!html.includes('<img'), 'the page source holds an <img> tag');
    const { page, log, context } = await open(browser, made.page);
    try {
      await page.waitForTimeout(300);
      assert.deepEqual(log.dialogs, [], 'a dialog was opened');
      assert.equal(await page.locator('img').count(), 0, 'an element was injected');
      assert.equal(await page.locator('#body-list .name').first().textContent(), XSS_NAME);
      assert.equal(await page.locator('#body-select option').first().textContent(), XSS_NAME);
      assert.deepEqual(log.errors, []);
    } finally {
      await context.close();
    }
  });
});

describe('damaged data', { timeout: SUITE_TIMEOUT }, () => {
  test('a page whose deflate stream is invalid says so, with one error, and is not ready', async () => {
    const made = carpalPage(dir, [], 'damaged.html');
    const html = readFileSync(made.page, 'utf8');
    // The stream's first block made of the reserved type (BTYPE 11): its first byte becomes
    // 0b00000111, i.e. the first base64 character 'B' (000001) and the top two bits of the
    // second set (its low four bits belong to the next byte).
    const B64 = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/';
    const at = html.indexOf('class="kinspline-blob">') + 'class="kinspline-blob">'.length;
    const second = B64[0b110000 | (B64.indexOf(html[at + 1]) & 0b1111)];
    writeFileSync(made.page, html.slice(0, at) + 'B' + second + html.slice(at + 2));
    const context = await browser.newContext({ viewport: { width: 800, height: 600 } });
    try {
      const page = await context.newPage();
      const errors = [];
      page.on('pageerror', (e) => errors.push(String(e)));
      page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
      await page.goto(pathToFileURL(made.page).href);
      await page.waitForFunction(() => !document.getElementById('message').hidden, null, { timeout: 20000 });
      await page.waitForTimeout(300); // a second error would come now
      const message = await page.locator('#message').textContent();
      assert.ok(message.length > 0, 'no message on the page');
      assert.equal(errors.length, 1, `errors: ${JSON.stringify(errors)}`);
      assert.ok(errors[0].includes(message), `the error (${errors[0]}) is not the message shown (${message})`);
      assert.equal(await page.evaluate(() => typeof window.kinsplineView), 'undefined', 'the viewer says it is ready');
    } finally {
      await context.close();
    }
  });
});

describe('a marker trial of the shared recordings', { timeout: SUITE_TIMEOUT }, () => {
  const data = sharedData();
  if (!data) {
    test('skipped: ../shared/data is absent (set KINSPLINE_REQUIRE_SHARED_DATA=1 to fail instead)', { skip: true }, () => {});
    return;
  }
  const made = markerPage(dir, data);
  test('draws the arm clusters, their markers and the gold standard', async () => {
    await commonChecks(made, { bodies: 2 });
    const { page, context } = await open(browser, made.page);
    try {
      assert.equal(await page.locator('#body-list input[data-cluster]').count(), 2, 'one toggle per cluster');
      await seek(page, 4.3);
      const on = await pixels(page);
      await setLayer(page, 'markers', false);
      assert.ok(count(differ(on, await pixels(page))) > 20, 'the markers layer draws nothing');
    } finally {
      await context.close();
    }
  });
  test('seeking changes the picture where the arm moved and nowhere else', async () => { await motionIsLocal(made, 2.0, 5.5); });
});
