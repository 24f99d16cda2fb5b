// Smoke tests of `kinspline view` pages in Firefox (Debian's firefox-esr, puppeteer-core over
// WebDriver BiDi, on an Xvfb display: see launchFirefox in harness.mjs). Skipped with the reason
// when Firefox or Xvfb is missing, unless KINSPLINE_REQUIRE_FIREFOX=1 (as .ci/run sets).
//   npm ci && npm test          (in viewer/tests, after `cargo build -p kinspline-cli`)
import { after, before, describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { XSS_NAME, carpalPage, demoPage, distinctColumn, launchFirefox, openFirefox, pixels, workDir, xssPage } from './harness.mjs';

const dir = workDir();
const SUITE_TIMEOUT = 300000;
const firefox = await launchFirefox();
const skip = firefox.skip || false;
if (skip) console.log(`# Firefox tests skipped: ${skip}`);
after(async () => { await firefox.close?.(); });

function drawn(img) {
  let n = 0;
  for (let i = 0; i < img.data.length; i += 4) if (img.data[i] !== 255 || img.data[i + 1] !== 255 || img.data[i + 2] !== 255) n++;
  return n;
}
function differing(a, b) {
  assert.equal(a.data.length, b.data.length);
  let n = 0;
  for (let i = 0; i < a.data.length; i += 4) if (a.data[i] !== b.data[i] || a.data[i + 1] !== b.data[i + 1] || a.data[i + 2] !== b.data[i + 2]) n++;
  return n;
}
const seek = (page, v) => page.$eval('#time', (el, x) => { el.value = String(x); el.dispatchEvent(new Event('input', { bubbles: true })); }, v);

/** Opens the page; checks it draws without errors, marks every key and moves when seeking. */
async function smoke(made, at) {
  const { page, log } = await openFirefox(firefox.browser, made.page);
  try {
    const renderer = await page.evaluate(() => navigator.userAgent);
    assert.match(renderer, /Firefox\//, 'the browser is Firefox');
    await seek(page, at[0]);
    const a = await pixels(page);
    assert.ok(drawn(a) > 0.002 * a.width * a.height, `the canvas is blank in Firefox (${drawn(a)} drawn pixels)`);
    assert.equal(await page.$$eval('#marks .mark', (m) => m.length), distinctColumn(made.keys, made.parameter), 'timeline marks vs distinct key values');
    await seek(page, at[1]);
    const b = await pixels(page);
    assert.ok(differing(a, b) > 50, `seeking from ${at[0]} to ${at[1]} changed ${differing(a, b)} pixels only`);
    assert.deepEqual(log.errors, [], 'console errors in Firefox');
    return { page, log };
  } catch (e) {
    await page.close();
    throw e;
  }
}

describe('Firefox', { skip, timeout: SUITE_TIMEOUT }, () => {
  test('the demo draws, moves and logs no error', async () => {
    const { page } = await smoke(demoPage(dir), [0.4, 2.1]);
    await page.close();
  });

  test('the carpal table draws, moves, and every body toggle off leaves an empty canvas', async () => {
    const { page, log } = await smoke(carpalPage(dir), [-40, 30]);
    for (const box of await page.$$('#body-list input[data-body]')) await box.click();
    const img = await pixels(page);
    assert.equal(drawn(img), 0, 'bodies toggled off are still drawn');
    assert.deepEqual(log.errors, []);
    await page.close();
  });

  test('a hostile body name shows as text; no script runs, no element is injected', async () => {
    const { page, log } = await openFirefox(firefox.browser, xssPage(dir).page);
    const names = await page.$$eval('#body-list .name', (n) => n.map((e) => e.textContent));
    assert.ok(names.includes(XSS_NAME), `legend names: ${JSON.stringify(names)}`);
    assert.equal(await page.$$eval('img', (i) => i.length), 0, 'an <img> was injected');
    assert.deepEqual(log.dialogs, [], 'a dialog opened');
    assert.deepEqual(log.errors, []);
    await page.close();
  });
});
