// The browser trainer's session code built natively (CMake target rotorlab_web_reference
// of the native build), for the WASM-vs-native test and the benchmark.
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

import { NATIVE_BUILD, ROOT } from '../../web/tools/paths.mjs';

function run(cmd, args) {
  const r = spawnSync(cmd, args, { cwd: ROOT, stdio: ['ignore', 'inherit', 'inherit'] });
  if (r.status !== 0) throw new Error(`${cmd} ${args.join(' ')} failed`);
}

export function buildNativeReference() {
  if (!fs.existsSync(path.join(NATIVE_BUILD, 'build.ninja'))) run('cmake', ['-S', '.', '-B', NATIVE_BUILD, '-G', 'Ninja', '-DCMAKE_BUILD_TYPE=Release']);
  run('cmake', ['--build', NATIVE_BUILD, '--target', 'rotorlab_web_reference', '-j2']);
  return path.join(NATIVE_BUILD, 'rotorlab_web_reference');
}
