// Smoke tests of `kinspline view` pages in Firefox (Debian's firefox-esr, puppeteer-core over
// WebDriver BiDi, on an Xvfb display: see launchFirefox in harness.mjs). Skipped with the reason
// when Firefox or Xvfb is missing, unless KINSPLINE_REQUIRE_FIREFOX=1 (as .ci/run sets). The
// checks are harness.mjs's smokeChecks, bodiesOffChecks and xssChecks, shared with webkit.test.mjs.
//   npm ci && npm test          (in viewer/tests, after `cargo build -p kinspline-cli`)
import { after, describe, test } from 'node:test';
import { bodiesOffChecks, carpalPage, demoPage, launchFirefox, openFirefox, smokeChecks, workDir, xssChecks, xssPage } from './harness.mjs';

const dir = workDir();
const SUITE_TIMEOUT = 300000;
const firefox = await launchFirefox();
const skip = firefox.skip || false;
if (skip) console.log(`# Firefox tests skipped: ${skip}`);
after(async () => { await firefox.close?.(); });

const FIREFOX = { engine: 'Firefox', agent: /Firefox\// };

/** Opens the page; checks it draws without errors, marks every key and moves when seeking. */
async function smoke(made, at) {
  const { page, log } = await openFirefox(firefox.browser, made.page);
  const readLog = () => log;
  try {
    await smokeChecks(page, readLog, made, at, FIREFOX);
    return { page, readLog };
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
    const { page, readLog } = await smoke(carpalPage(dir), [-40, 30]);
    await bodiesOffChecks(page, readLog);
    await page.close();
  });

  test('a hostile body name shows as text; no script runs, no element is injected', async () => {
    const { page, log } = await openFirefox(firefox.browser, xssPage(dir).page);
    await xssChecks(page, () => log);
    await page.close();
  });
});
