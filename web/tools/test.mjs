// npm test: builds what is missing, then the Jest unit tests (protocol, chart buffers,
// header download, the WebAssembly API, WASM against native) and the browser tests in
// Debian's Chromium. One Jest process, tests in band: the machine has two cores.
import { spawnSync } from 'node:child_process';
import path from 'node:path';

import { build } from './build.mjs';
import { ROOT } from './paths.mjs';

try {
  await build();
} catch (e) {
  console.error(`build failed: ${e.message}`);
  process.exit(1);
}
const jest = path.join(ROOT, 'node_modules/jest/bin/jest.js');
const r = spawnSync(process.execPath, ['--experimental-vm-modules', '--no-warnings', jest, '--runInBand', ...process.argv.slice(2)], {
  cwd: ROOT,
  stdio: 'inherit',
  env: { ...process.env, ROTORLAB_REBUILD: '0' },
});
process.exit(r.status ?? 1);
