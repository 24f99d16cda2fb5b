// The README's screenshots of the player, made by the test harness from the project's own data:
//   cargo build -p kinspline-cli && (cd viewer/tests && npm ci && npm run screenshots)
// writes docs/viewer/demo.png and docs/viewer/carpals.png.
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { REPO, carpalPage, demoPage, launch, open, seek, setLayer, workDir } from './harness.mjs';

const out = join(REPO, 'docs', 'viewer');
mkdirSync(out, { recursive: true });
const dir = workDir();
const browser = await launch();
try {
  const shots = [
    { made: demoPage(dir), file: 'demo.png', at: 2.1, view: 'iso', trail: true },
    { made: carpalPage(dir), file: 'carpals.png', at: 22, view: 'iso', trail: false },
  ];
  for (const s of shots) {
    const { page, context, log } = await open(browser, s.made.page, { width: 1280, height: 760 });
    await page.click(`[data-view="${s.view}"]`);
    if (s.trail) await setLayer(page, 'trail', true);
    await seek(page, s.at);
    await page.screenshot({ path: join(out, s.file) });
    if (log.errors.length) throw new Error(`${s.file}: console errors: ${log.errors.join('; ')}`);
    await context.close();
    console.log(`wrote ${join('docs', 'viewer', s.file)}`);
  }
} finally {
  await browser.close();
}
