// The README's screenshot, from a real run of the page as it is built now: serves the built
// page (building what is missing, as the e2e tests do), opens it in Debian's headless
// Chromium, presses Start training on the default run, waits until the page says the policy
// flies and the flight readiness table is filled, lets the drones fly a moment and writes
// docs/screenshot.png.
//
//   node scripts/screenshot.mjs [--out docs/screenshot.png] [--width 1400] [--height 900]
//                               [--timeout 300] [--settle 3] [--scroll-to none|SELECTOR] [--full-page]
//
// ROTORLAB_REBUILD=0 uses web/dist as it is (no build check). Every wait has a limit and a
// message that says what the page did not do; the page's own error box and console are
// printed with it.
import fs from 'node:fs';
import path from 'node:path';

import { launch } from '../tests/web/browser.mjs';
import { ROOT } from '../web/tools/paths.mjs';

const USAGE =
  'usage: node scripts/screenshot.mjs [--out FILE] [--width PX] [--height PX] [--timeout S] [--settle S] [--scroll-to SELECTOR|none] [--full-page]';

function options(argv) {
  const o = { out: 'docs/screenshot.png', width: 1400, height: 900, timeout: 300, settle: 3, fullPage: false, scrollTo: 'none' };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === '--help' || a === '-h') {
      console.log(USAGE);
      process.exit(0);
    } else if (a === '--full-page') o.fullPage = true;
    else if (['--out', '--width', '--height', '--timeout', '--settle', '--scroll-to'].includes(a)) {
      const v = argv[++i];
      if (v === undefined) throw new Error(`${a} needs a value\n${USAGE}`);
      const key = a.slice(2);
      if (key === 'out') o.out = v;
      else if (key === 'scroll-to') o.scrollTo = v;
      else {
        const n = Number(v);
        if (!Number.isFinite(n) || n < 0 || (key !== 'settle' && n <= 0)) throw new Error(`${a}: not a usable number: ${v}`);
        o[key] = n;
      }
    } else throw new Error(`unknown argument ${a}\n${USAGE}`);
  }
  return o;
}

let o;
try {
  o = options(process.argv.slice(2));
} catch (e) {
  console.error(e.message);
  process.exit(2);
}
const out = path.resolve(ROOT, o.out);
const t0 = Date.now();
const seconds = () => ((Date.now() - t0) / 1000).toFixed(1);
const say = (m) => console.log(`[${seconds()} s] ${m}`);

let b;
try {
  // Builds the page first where web/dist is missing or out of date (tests/web/browser.mjs).
  b = await launch({ viewport: { width: o.width, height: o.height }, downloads: false });
} catch (e) {
  console.error(`screenshot failed: could not build or open the page: ${e.message}`);
  process.exit(1);
}
const { page } = b;

// What the page shows in words: its status line and its error box.
const pageWords = () =>
  page.evaluate(() => ({
    status: document.getElementById('status')?.textContent.trim() ?? '(no #status)',
    readiness: document.getElementById('readiness-verdict')?.textContent.trim() ?? '(no #readiness-verdict)',
    error: (() => {
      const e = document.getElementById('error');
      return e && !e.hidden ? e.textContent.trim() : '';
    })(),
  }));

async function step(what, seconds, fn) {
  try {
    return await fn(seconds * 1000);
  } catch (e) {
    let words = { status: '(page not readable)', readiness: '', error: '' };
    try {
      words = await pageWords();
    } catch {}
    const tail = b.logs.slice(-15).join('\n  ');
    throw new Error(
      `${what}: ${/Timeout/.test(e.message) ? `not within ${seconds} s` : e.message}\n` +
        `  page status: ${words.status}\n` +
        (words.readiness ? `  readiness: ${words.readiness}\n` : '') +
        (words.error ? `  page error: ${words.error}\n` : '') +
        (tail ? `  last console lines:\n  ${tail}` : ''),
    );
  }
}

let failed = false;
try {
  say(`opening ${b.url}`);
  await step('the page did not load its trainer', 90, async (timeout) => {
    await page.goto(b.url, { timeout });
    await page.waitForFunction(
      () => {
        const start = [...document.querySelectorAll('button')].find((x) => x.textContent.trim() === 'Start training');
        return start && !start.disabled && (!window.__rotorlab || window.__rotorlab.page?.ready !== false);
      },
      null,
      { timeout },
    );
  });
  say('trainer loaded; pressing Start training (the default run)');
  await page.getByRole('button', { name: 'Start training' }).click();

  await step('the default run did not say it flies', o.timeout, (timeout) =>
    page.waitForFunction(
      () => {
        const status = document.getElementById('status')?.textContent ?? '';
        const error = document.getElementById('error');
        if (error && !error.hidden && error.textContent.trim()) throw new Error(`the page reported: ${error.textContent.trim()}`);
        if (/did NOT fly/.test(status)) throw new Error(`the run ended without flying: ${status}`);
        return /^Flies:/.test(status.trim());
      },
      null,
      { timeout, polling: 500 },
    ),
  );
  say(`flies: ${(await pageWords()).status}`);

  await step('the flight readiness table was not filled', 120, (timeout) =>
    page.waitForFunction(
      () => {
        // The verdict is written once every condition has been flown (web/src/readiness-table.js).
        const verdict = document.getElementById('readiness-verdict')?.textContent ?? '';
        const rows = document.querySelectorAll('#readiness-table tbody tr').length;
        return /^(Ready|NOT ready):/.test(verdict.trim()) && rows > 0;
      },
      null,
      { timeout, polling: 500 },
    ),
  );
  say(`readiness: ${await page.textContent('#readiness-verdict')}`);

  // By default the page as a user sees it when the run has ended: the side panel at its top
  // (the recipe, the airframe, Start). --scroll-to '#readiness' scrolls the panel until the
  // readiness table is in view (with as much of the panel above it as fits).
  if (o.scrollTo !== 'none') {
    const found = await page.evaluate((sel) => {
      const el = document.querySelector(sel);
      if (!el) return false;
      el.scrollIntoView({ block: 'end' });
      return true;
    }, o.scrollTo);
    if (!found) say(`note: nothing matches --scroll-to ${o.scrollTo}; the panel stays where it is`);
  }
  // The drones keep flying the final policy; a moment later they are mid-flight.
  await page.waitForTimeout(o.settle * 1000);
  fs.mkdirSync(path.dirname(out), { recursive: true });
  await page.screenshot({ path: out, fullPage: o.fullPage });
  say(`wrote ${path.relative(ROOT, out)} (${o.width}x${o.height}${o.fullPage ? ', full page' : ''})`);
} catch (e) {
  failed = true;
  console.error(`screenshot failed after ${seconds()} s: ${e.message}`);
} finally {
  await b.close();
}
process.exit(failed ? 1 : 0);
