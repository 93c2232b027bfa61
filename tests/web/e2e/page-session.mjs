// What each e2e file opens once: a scratch folder, one headless Chromium with the page
// served and loaded, the page's errors printed after each test, all closed at the end.
// Its beforeAll is registered first, so a file's own beforeAll finds the session open.
import fs from 'node:fs';

import { afterAll, afterEach, beforeAll } from '@jest/globals';

import { launch, loadPage, printPageErrors } from '../browser.mjs';
import { tempDir } from '../helpers.mjs';

export function pageSession(prefix) {
  const s = { browser: null, page: null, dir: null };
  beforeAll(async () => {
    s.dir = tempDir(prefix);
    s.browser = await launch();
    s.page = s.browser.page;
    await loadPage(s.browser);
  });
  afterAll(async () => {
    if (s.browser) await s.browser.close();
    if (s.dir) fs.rmSync(s.dir, { recursive: true, force: true });
  });
  afterEach(() => printPageErrors(s.browser));
  return s;
}
