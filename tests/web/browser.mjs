// Debian's Chromium, headless, driven by playwright-core (no downloaded browsers), against
// the page served by web/tools/server.mjs. Shared by the e2e tests and the benchmark.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

import { chromium } from 'playwright-core';

import { build } from '../../web/tools/build.mjs';
import { DIST } from '../../web/tools/paths.mjs';
import { startServer } from '../../web/tools/server.mjs';

export const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';

export const CHROMIUM_ARGS = [
  '--headless',
  '--no-sandbox',
  '--disable-gpu',
  '--disable-background-networking',
  '--disable-quic',
  '--no-first-run',
  '--disable-component-update',
  '--disable-sync',
  // WebGL on the CPU (SwiftShader): there is no GPU here.
  '--enable-unsafe-swiftshader',
  '--use-angle=swiftshader',
  // A hidden or occluded headless page must still animate and run its worker at full speed.
  '--disable-background-timer-throttling',
  '--disable-renderer-backgrounding',
  '--disable-backgrounding-occluded-windows',
];

export async function launch({ viewport = { width: 1400, height: 860 }, downloads = true } = {}) {
  if (!fs.existsSync(path.join(DIST, 'index.html')) || process.env.ROTORLAB_REBUILD !== '0') await build();
  const { server, url } = await startServer({ root: DIST, port: 0 });
  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'rotorlab-chromium-'));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: CHROMIUM,
    headless: true,
    args: CHROMIUM_ARGS,
    viewport,
    acceptDownloads: downloads,
  });
  const page = context.pages()[0] || (await context.newPage());
  const logs = [];
  page.on('console', (m) => logs.push(`${m.type()}: ${m.text()}`));
  page.on('pageerror', (e) => logs.push(`pageerror: ${e.message}`));
  const close = async () => {
    await context.close().catch(() => {});
    await new Promise((r) => server.close(r));
    fs.rmSync(userDataDir, { recursive: true, force: true });
  };
  return { context, page, url, logs, close };
}

// Opens the served page (with `query`, e.g. "threads=0") and waits until its trainer module
// is loaded: where every page test and benchmark starts.
export async function loadPage(b, query = '') {
  await b.page.goto(query ? `${b.url}?${query}` : b.url);
  await b.page.waitForFunction(() => window.__rotorlab && window.__rotorlab.page.ready, null, { timeout: 60000 });
}

// Prints what the page logged as an error since it opened: part of a failure's story.
export function printPageErrors(b) {
  const errors = b.logs.filter((l) => l.startsWith('pageerror'));
  if (errors.length) console.log(errors.join('\n'));
}
