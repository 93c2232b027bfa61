// Where things are, for the build, the server, the tests and the benchmark.
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
export const WEB = path.join(ROOT, 'web');
export const DIST = path.join(WEB, 'dist');
export const WASM_DIST = path.join(ROOT, 'wasm', 'dist');
export const WASM_BUILD = path.join(ROOT, 'build-wasm');
export const WASM_THREADS_BUILD = path.join(ROOT, 'build-wasm-threads');
export const WASM_RELAXED_BUILD = path.join(ROOT, 'build-wasm-relaxed');
export const NATIVE_BUILD = path.join(ROOT, 'build');
