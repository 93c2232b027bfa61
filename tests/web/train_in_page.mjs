// Trains in the browser page as a user does (headless Debian Chromium) and saves the header
// its Download button gives:
//   node tests/web/train_in_page.mjs --out FILE [--algorithm td3|sac] [--seed N]
// The run is the page's default one (trains until it flies) with only the algorithm and the
// seed picked. Exits non-zero, saying why, when the page ends without a flying policy or shows
// an error, so what the firmware checks fly next (firmware_page_sac_*) is the page's own file.
import fs from 'node:fs';
import path from 'node:path';

import { launch, loadPage } from './browser.mjs';

function option(name, fallback) {
  const i = process.argv.indexOf(`--${name}`);
  return i < 0 || process.argv[i + 1] === undefined ? fallback : process.argv[i + 1];
}

const out = option('out', null);
const algorithm = option('algorithm', 'td3');
const seed = option('seed', '1');
if (!out) {
  console.error('usage: node tests/web/train_in_page.mjs --out FILE [--algorithm td3|sac] [--seed N]');
  process.exit(2);
}

// A file left from an earlier run must never stand in for this one's.
fs.rmSync(out, { force: true });
const b = await launch();
try {
  const { page } = b;
  await loadPage(b);
  await page.selectOption('#setting-algorithm', algorithm);
  await page.fill('#setting-seed', seed);
  const started = Date.now();
  await page.getByRole('button', { name: 'Start training', exact: true }).click();
  await page.waitForFunction(() => window.__rotorlab.page.state === 'finished', null, { timeout: 600000, polling: 500 });
  const status = await page.textContent('#status');
  const error = (await page.isHidden('#error')) ? '' : await page.textContent('#error');
  console.log(`page (${algorithm}, seed ${seed}) after ${((Date.now() - started) / 1000).toFixed(1)} s: ${status}`);
  if (error) throw new Error(`the page shows an error: ${error}`);
  if (!status.startsWith('Flies:')) throw new Error('the page ended its run without a flying policy');
  const [download] = await Promise.all([
    page.waitForEvent('download'),
    page.getByRole('button', { name: 'Download policy header', exact: true }).click(),
  ]);
  fs.mkdirSync(path.dirname(path.resolve(out)), { recursive: true });
  await download.saveAs(out);
  console.log(`saved ${download.suggestedFilename()} as ${out}`);
} catch (e) {
  const errors = b.logs.filter((l) => l.startsWith('pageerror'));
  console.error(`${e.message}${errors.length ? `\n${errors.join('\n')}` : ''}`);
  process.exitCode = 1;
} finally {
  await b.close();
}
