// Shared by the Node tests: the WebAssembly module loaded from wasm/dist (built if
// missing), and compiling a policy header with gcc.
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

import { buildWasm } from '../../web/tools/build.mjs';
import { ROOT, WASM_DIST } from '../../web/tools/paths.mjs';

export async function loadWasm() {
  buildWasm();
  const { default: create } = await import(pathToFileURL(path.join(WASM_DIST, 'rotorlab.mjs')).href);
  // The bytes are handed over, so the module never fetches (Node's fetch is not used).
  return create({ wasmBinary: fs.readFileSync(path.join(WASM_DIST, 'rotorlab.wasm')), printErr: () => {} });
}

export function tempDir(prefix = 'rotorlab-test-') {
  return fs.mkdtempSync(path.join(os.tmpdir(), prefix));
}

// Compiles header text with gcc -std=c99 -Wall -Wextra -Werror and runs its self-test.
export function compileAndRunHeader(headerText, dir = tempDir()) {
  const header = path.join(dir, 'policy.h');
  fs.writeFileSync(header, headerText);
  const exe = path.join(dir, 'policy_test');
  const cc = spawnSync(
    'gcc',
    ['-std=c99', '-Wall', '-Wextra', '-Werror', `-DROTORLAB_POLICY_HEADER="${header}"`, path.join(ROOT, 'tests/web/policy_main.c'), '-o', exe, '-lm'],
    { encoding: 'utf8' },
  );
  if (cc.status !== 0) return { compiled: false, output: cc.stderr };
  const run = spawnSync(exe, [], { encoding: 'utf8' });
  return { compiled: true, status: run.status, output: run.stdout + run.stderr };
}
