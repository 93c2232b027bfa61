// The README's screenshot: trains in the page in headless Chromium, then photographs it
// while the trained policy flies.
//   node web/tools/screenshot.mjs [--steps 300000] [--out web/screenshot.png] [--figure-eight]
import path from 'node:path';

import { launch } from '../../tests/web/browser.mjs';
import { ROOT } from './paths.mjs';

const arg = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i < 0 ? fallback : process.argv[i + 1];
};
const steps = Number(arg('steps', 300000));
const out = path.resolve(ROOT, arg('out', 'web/screenshot.png'));

const b = await launch({ viewport: { width: 1400, height: 820 } });
try {
  const { page } = b;
  await page.goto(b.url);
  await page.waitForFunction(() => window.__rotorlab && window.__rotorlab.page.ready, null, { timeout: 60000 });
  await page.fill('#setting-total-steps', String(steps));
  await page.getByRole('button', { name: 'Start training' }).click();
  await page.waitForFunction(() => window.__rotorlab.page.finishedAt, null, { timeout: 15 * 60 * 1000, polling: 1000 });
  if (process.argv.includes('--figure-eight')) {
    await page.getByRole('button', { name: 'Fly figure-eight' }).click();
    await page.waitForFunction(() => /RMSE/.test(document.getElementById('tracking-result').textContent), null, { timeout: 30000 });
    await page.waitForTimeout(4000);
  } else {
    // Fresh flights of the final policy, caught two seconds in.
    await page.evaluate(() => {
      window.__rotorlab.scene.flight = null;
      window.__rotorlab.requestFlights();
    });
    await page.waitForFunction(() => window.__rotorlab.scene.flight && window.__rotorlab.scene.clock.time > 2, null, { timeout: 30000 });
  }
  await page.screenshot({ path: out });
  console.log(`wrote ${path.relative(ROOT, out)}`);
} finally {
  await b.close();
}
