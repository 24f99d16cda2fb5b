// Smoke tests of `kinspline view` pages in WebKit: WebKitGTK, the engine of Safari (not Safari
// itself, which does not run on Linux), through Debian's webkit2gtk-driver (WebKitWebDriver and
// its MiniBrowser) driven by selenium-webdriver, on an Xvfb display: see launchWebKit in
// harness.mjs. The same pages and checks as firefox.test.mjs (harness.mjs's smokeChecks,
// bodiesOffChecks, xssChecks). The driver cannot report console messages, so the page opened is
// a copy with a script first in its <head> that collects them (openWebKit). Skipped with the
// reason when WebKitWebDriver or Xvfb is missing, unless KINSPLINE_REQUIRE_WEBKIT=1 (as .ci/run
// sets).
//   npm ci && npm test          (in viewer/tests, after `cargo build -p kinspline-cli`)
import { after, describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { bodiesOffChecks, carpalPage, demoPage, launchWebKit, openWebKit, smokeChecks, workDir, xssChecks, xssPage } from './harness.mjs';

const dir = workDir();
const SUITE_TIMEOUT = 300000;
const webkit = await launchWebKit();
const skip = webkit.skip || false;
if (skip) console.log(`# WebKit tests skipped: ${skip}`);
after(async () => { await webkit.close?.(); });

// MiniBrowser's user agent names Safari's engine and version scheme, without "Chrome" or "Firefox".
const WEBKIT = { engine: 'WebKit', agent: /^(?!.*(Chrome|Firefox)).*AppleWebKit\/[\d.]+ .*Safari\// };

describe('WebKit', { skip, timeout: SUITE_TIMEOUT }, () => {
  test('the browser is WebKit (WebKitGTK), with WebGL2', async () => {
    const { page } = await openWebKit(webkit, demoPage(dir).page);
    const agent = await page.evaluate(() => navigator.userAgent);
    assert.match(agent, WEBKIT.agent);
    const gl = await page.evaluate(() => {
      const c = document.createElement('canvas').getContext('webgl2');
      const info = c && c.getExtension('WEBGL_debug_renderer_info');
      return c && { version: c.getParameter(c.VERSION), renderer: info ? c.getParameter(info.UNMASKED_RENDERER_WEBGL) : null };
    });
    assert.ok(gl, 'no WebGL2 context in WebKit');
    assert.match(gl.version, /^WebGL 2\.0/);
    // Pages see a masked renderer (as in Safari: "Apple GPU"); WebKitGTK's webkit://gpu page
    // names the GL its web process draws with (llvmpipe on Xvfb). For the log only.
    await webkit.driver.get('webkit://gpu');
    const about = await webkit.driver.wait(async () => {
      const text = await page.evaluate(() => (document.body ? document.body.innerText : ''));
      return /GL_RENDERER/.test(text) && text;
    }, 10000, 'webkit://gpu shows no GL_RENDERER', 50).catch((e) => e.message);
    const renderer = /GL_RENDERER\s+(.+)/.exec(about)?.[1] ?? about;
    console.log(`WebKit: ${agent}; ${gl.version}; renderer shown to pages: ${gl.renderer}; GL_RENDERER (webkit://gpu): ${renderer}`);
  });

  test('the demo draws, moves and logs no error', async () => {
    const made = demoPage(dir);
    const { page, readLog } = await openWebKit(webkit, made.page);
    await smokeChecks(page, readLog, made, [0.4, 2.1], WEBKIT);
  });

  test('the carpal table draws, moves, and every body toggle off leaves an empty canvas', async () => {
    const made = carpalPage(dir);
    const { page, readLog } = await openWebKit(webkit, made.page);
    await smokeChecks(page, readLog, made, [-40, 30], WEBKIT);
    await bodiesOffChecks(page, readLog);
  });

  test('a hostile body name shows as text; no script runs, no element is injected', async () => {
    const { page, readLog } = await openWebKit(webkit, xssPage(dir).page);
    await xssChecks(page, readLog);
  });
});
