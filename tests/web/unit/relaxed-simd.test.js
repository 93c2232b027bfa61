// Relaxed SIMD: the rewrite of LLVM 14's early multiply-add encoding (wasm/relaxed_madd.mjs)
// and the worker's choice of module (web/src/module-choice.js).
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

import { rewriteRelaxedMadd } from '../../../wasm/relaxed_madd.mjs';
import { moduleDescription, moduleNames, relaxedSimdSupported, trainerThreads } from '../../../web/src/module-choice.js';
import { tempDir } from '../helpers.mjs';
import { WASM_DIST } from '../../../web/tools/paths.mjs';

const EARLY_MADD = [0xfd, 0xaf, 0x01];

// f(a, b, c): the early multiply-add of three splats, lane 0; then an i32 constant whose
// encoding holds the same three bytes (22525 = 0xfd 0xaf 0x01 as LEB128), dropped.
function testModule() {
  const splat = (i) => [0x20, i, 0xfd, 0x13];
  const body = [0x00, ...splat(0), ...splat(1), ...splat(2), ...EARLY_MADD, 0xfd, 0x1f, 0x00, 0x41, ...EARLY_MADD, 0x1a, 0x0b];
  return new Uint8Array([
    0x00, 0x61, 0x73, 0x6d, 0x01, 0x00, 0x00, 0x00,
    0x01, 0x08, 0x01, 0x60, 0x03, 0x7d, 0x7d, 0x7d, 0x01, 0x7d, // type (f32 f32 f32) -> f32
    0x03, 0x02, 0x01, 0x00, // one function of that type
    0x07, 0x05, 0x01, 0x01, 0x66, 0x00, 0x00, // exported as "f"
    0x0a, body.length + 2, 0x01, body.length, ...body,
  ]);
}

function count(bytes, pattern) {
  let n = 0;
  for (let i = 0; i + pattern.length <= bytes.length; ++i) if (pattern.every((b, k) => bytes[i + k] === b)) ++n;
  return n;
}

// Runs `code` (an ES module body) in a Node with relaxed SIMD switched on (Node 20 needs
// the flag; a Node that runs relaxed SIMD anyway may no longer know it).
function nodeWithRelaxedSimd(code) {
  const flag = relaxedSimdSupported() ? [] : ['--experimental-wasm-relaxed-simd'];
  const p = spawnSync(process.execPath, [...flag, '--input-type=module', '-e', code], { encoding: 'utf8' });
  return { status: p.status, out: p.stdout.trim(), err: p.stderr };
}

describe('relaxed multiply-add rewrite', () => {
  test('rewrites the instruction, not the same bytes inside a constant', () => {
    const bytes = testModule();
    expect(count(bytes, EARLY_MADD)).toBe(2);
    expect(rewriteRelaxedMadd(bytes)).toEqual({ rewritten: 1, standard: 0 });
    expect(count(bytes, EARLY_MADD)).toBe(1); // the constant's
    expect(count(bytes, [0xfd, 0x85, 0x02])).toBe(1);
    expect(rewriteRelaxedMadd(bytes)).toEqual({ rewritten: 0, standard: 1 }); // a second pass changes nothing
  });

  test('the rewritten module computes a * b + c (the operand order the kernels rely on)', () => {
    const bytes = testModule();
    rewriteRelaxedMadd(bytes);
    const file = path.join(tempDir(), 'madd.wasm');
    fs.writeFileSync(file, bytes);
    const r = nodeWithRelaxedSimd(
      `import fs from 'node:fs';
       const { instance } = await WebAssembly.instantiate(fs.readFileSync(${JSON.stringify(file)}));
       console.log(instance.exports.f(2, 3, 4));`,
    );
    expect(r.err).toBe('');
    expect(r.out).toBe('10');
  });

  test('refuses what is not a module, or one that ends inside an instruction', () => {
    expect(() => rewriteRelaxedMadd(new Uint8Array([1, 2, 3]))).toThrow('not a WebAssembly module');
    const cut = testModule();
    cut[cut.length - 6] = 0x44; // an f64.const with too few bytes after it
    expect(() => rewriteRelaxedMadd(cut)).toThrow(/ends inside/);
  });

  test("the page's relaxed module uses the standard encoding only", () => {
    const file = path.join(WASM_DIST, 'rotorlab-threads-relaxed.wasm');
    const r = nodeWithRelaxedSimd(
      `import fs from 'node:fs';
       console.log(WebAssembly.validate(fs.readFileSync(${JSON.stringify(file)})));`,
    );
    expect(r.out).toBe('true');
  });
});

describe('module choice', () => {
  test('the probe module validates where relaxed SIMD runs', () => {
    const r = nodeWithRelaxedSimd(
      `import { relaxedSimdSupported } from ${JSON.stringify(new URL('../../../web/src/module-choice.js', import.meta.url).href)};
       console.log(relaxedSimdSupported());`,
    );
    expect(r.out).toBe('true');
    expect(relaxedSimdSupported({ validate: () => false })).toBe(false);
    expect(relaxedSimdSupported({ validate: () => { throw new Error('no SIMD'); } })).toBe(false);
    expect(relaxedSimdSupported(null)).toBe(false);
  });

  test('best module first, the single-threaded one always last', () => {
    expect(moduleNames({ isolated: true, relaxed: true })).toEqual(['rotorlab-threads-relaxed', 'rotorlab-threads', 'rotorlab']);
    expect(moduleNames({ isolated: true, relaxed: false })).toEqual(['rotorlab-threads', 'rotorlab']);
    expect(moduleNames({ isolated: true, relaxed: true, simd: '128' })).toEqual(['rotorlab-threads', 'rotorlab']);
    expect(moduleNames({ isolated: true, relaxed: true, threads: '0' })).toEqual(['rotorlab']);
    expect(moduleNames({ isolated: false, relaxed: true })).toEqual(['rotorlab']);
    // One core offered: the second thread would only take turns with the first.
    expect(moduleNames({ isolated: true, relaxed: true, cores: 1 })).toEqual(['rotorlab']);
    expect(moduleNames({ isolated: true, relaxed: true, cores: 16 })[0]).toBe('rotorlab-threads-relaxed');
  });

  test('?threads=1 keeps the threaded module and trains on one thread; anything else keeps two', () => {
    expect(moduleNames({ isolated: true, relaxed: true, threads: '1' })[0]).toBe('rotorlab-threads-relaxed');
    expect(trainerThreads('1')).toBe(1);
    for (const other of [null, '0', '2', '']) expect(trainerThreads(other)).toBeNull();
  });

  test('the status panel names threads and SIMD', () => {
    expect(moduleDescription('rotorlab-threads-relaxed')).toBe('2 threads, relaxed SIMD (fused multiply-add)');
    expect(moduleDescription('rotorlab-threads')).toBe('2 threads, SIMD128');
    expect(moduleDescription('rotorlab')).toBe('1 thread, SIMD128');
    expect(moduleDescription('rotorlab-threads-relaxed', 1)).toBe('1 thread, relaxed SIMD (fused multiply-add)');
  });
});
