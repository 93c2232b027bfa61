// Builds what is missing or out of date: the WebAssembly module (Emscripten through
// CMake, into build-wasm/ and wasm/dist/) and the page (esbuild, into web/dist/).
//   node web/tools/build.mjs [--force] [--no-threads]
// Three modules are built: the single-threaded one, the pthreads one (rotorlab-threads.*),
// which the page uses when it is served cross-origin isolated, and the pthreads one with
// relaxed SIMD (rotorlab-threads-relaxed.*), which it prefers where the browser runs it
// (web/src/module-choice.js). --no-threads builds the first alone.
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

import { DIST, ROOT, WASM_BUILD, WASM_DIST, WASM_RELAXED_BUILD, WASM_THREADS_BUILD, WEB } from './paths.mjs';

const args = new Set(process.argv.slice(2));
const force = args.has('--force');

function newest(dirs, filter) {
  let t = 0;
  const visit = (p) => {
    let st;
    try {
      st = fs.statSync(p);
    } catch {
      return;
    }
    if (st.isDirectory()) {
      if (/(^|\/)(dist|node_modules|native)$/.test(p)) return;
      for (const e of fs.readdirSync(p)) visit(path.join(p, e));
    } else if (filter(p)) t = Math.max(t, st.mtimeMs);
  };
  dirs.forEach(visit);
  return t;
}

function mtime(p) {
  try {
    return fs.statSync(p).mtimeMs;
  } catch {
    return 0;
  }
}

function run(command, argv, env = {}) {
  console.log(`$ ${command} ${argv.join(' ')}`);
  const r = spawnSync(command, argv, { cwd: ROOT, stdio: 'inherit', env: { ...process.env, ...env } });
  if (r.error) throw new Error(`${command} could not run: ${r.error.message}`);
  if (r.status !== 0) throw new Error(`${command} ${argv.join(' ')} failed (exit ${r.status})`);
}

// Debian's Emscripten 3.1.6 tools run on Node and need its bundled modules.
const EMSCRIPTEN_ENV = { NODE_PATH: process.env.NODE_PATH || '/usr/share/nodejs' };

export function buildWasm({ threads = false, relaxed = false } = {}) {
  const name = `rotorlab${threads ? '-threads' : ''}${relaxed ? '-relaxed' : ''}`;
  const out = path.join(WASM_DIST, `${name}.wasm`);
  // models/*.json: the airframe presets are compiled into the module.
  const sources = newest(
    ['core', 'wasm', 'cmake', 'models', 'CMakeLists.txt'].map((p) => path.join(ROOT, p)),
    (p) => /\.(cpp|hpp|h|txt|cmake|json|mjs)$/.test(p),
  );
  if (!force && mtime(out) > sources && mtime(path.join(WASM_DIST, `${name}.mjs`)) > 0) return false;
  const dir = relaxed ? WASM_RELAXED_BUILD : threads ? WASM_THREADS_BUILD : WASM_BUILD;
  if (!fs.existsSync(path.join(dir, 'build.ninja'))) {
    const on = (flag) => (flag ? 'ON' : 'OFF');
    run(
      'emcmake',
      ['cmake', '-S', '.', '-B', dir, '-G', 'Ninja', '-DCMAKE_BUILD_TYPE=Release',
        `-DROTORLAB_WASM_THREADS=${on(threads)}`, `-DROTORLAB_WASM_RELAXED_SIMD=${on(relaxed)}`],
      EMSCRIPTEN_ENV,
    );
  }
  run('cmake', ['--build', dir, '-j2'], EMSCRIPTEN_ENV);
  // wasm/CMakeLists.txt names the module too; a name it did not write is an error here,
  // not a page that quietly falls back to another module.
  for (const ext of ['wasm', 'mjs']) {
    const file = path.join(WASM_DIST, `${name}.${ext}`);
    if (mtime(file) === 0) throw new Error(`the WebAssembly build in ${dir} did not write ${file}`);
  }
  return true;
}

// The npm packages (esbuild, three, uPlot): installed from package-lock.json if missing.
async function loadEsbuild() {
  if (!fs.existsSync(path.join(ROOT, 'node_modules', 'esbuild', 'package.json'))) {
    run('npm', ['ci', '--no-audit', '--no-fund']);
  }
  return import('esbuild');
}

export async function buildPage() {
  const esbuild = await loadEsbuild();
  fs.mkdirSync(path.join(DIST, 'wasm'), { recursive: true });
  await esbuild.build({
    entryPoints: { main: path.join(WEB, 'src/main.js'), worker: path.join(WEB, 'src/worker.js') },
    outdir: DIST,
    bundle: true,
    format: 'esm',
    target: 'es2022',
    minify: true,
    sourcemap: true,
    logLevel: 'warning',
  });
  const copies = [
    [path.join(WEB, 'index.html'), path.join(DIST, 'index.html')],
    [path.join(WEB, 'style.css'), path.join(DIST, 'style.css')],
    [path.join(ROOT, 'node_modules/uplot/dist/uPlot.min.css'), path.join(DIST, 'uPlot.min.css')],
  ];
  for (const f of fs.readdirSync(WASM_DIST)) {
    if (/\.(mjs|wasm|js)$/.test(f)) copies.push([path.join(WASM_DIST, f), path.join(DIST, 'wasm', f)]);
  }
  for (const [from, to] of copies) fs.copyFileSync(from, to);
}

export async function build({ threads = !args.has('--no-threads') } = {}) {
  buildWasm();
  if (threads) {
    buildWasm({ threads: true });
    buildWasm({ threads: true, relaxed: true });
  }
  await buildPage();
  return DIST;
}

if (import.meta.url === `file://${process.argv[1]}`) {
  build().then(
    (dir) => console.log(`built ${path.relative(ROOT, dir)}/`),
    (e) => {
      console.error(`build failed: ${e.message}`);
      process.exit(1);
    },
  );
}
