// Which of the trainer's WebAssembly modules to load, best first: pthreads with relaxed
// SIMD's fused multiply-add, pthreads alone, then the single-threaded module, which
// every browser with SIMD128 runs. Threads need a cross-origin isolated page.

// The smallest module that uses f32x4.relaxed_madd: three v128 constants and the
// multiply-add, in a function returning a v128.
function relaxedProbe() {
  const constant = [0xfd, 0x0c, ...new Array(16).fill(0)];
  const body = [0x00, ...constant, ...constant, ...constant, 0xfd, 0x85, 0x02, 0x0b];
  const header = [0x00, 0x61, 0x73, 0x6d, 0x01, 0x00, 0x00, 0x00];
  const types = [0x01, 0x05, 0x01, 0x60, 0x00, 0x01, 0x7b];
  const functions = [0x03, 0x02, 0x01, 0x00];
  const code = [0x0a, body.length + 2, 0x01, body.length, ...body];
  return new Uint8Array([...header, ...types, ...functions, ...code]);
}

export function relaxedSimdSupported(wasm = globalThis.WebAssembly) {
  try {
    return Boolean(wasm) && wasm.validate(relaxedProbe());
  } catch {
    return false;
  }
}

// threads: '0' asks for the single-threaded module; simd: '128' leaves relaxed SIMD out
// (both for comparisons; the URL's parameters of the same names). cores: the threads the
// browser offers (navigator.hardwareConcurrency); the trainer's work splits two ways, so
// with one core the second thread would only take turns with the first.
export function moduleNames({
  isolated, threads = null, simd = null, relaxed = relaxedSimdSupported(),
  cores = globalThis.navigator?.hardwareConcurrency ?? 2,
}) {
  if (threads === '0' || !isolated || cores < 2) return ['rotorlab'];
  const names = ['rotorlab-threads', 'rotorlab'];
  return relaxed && simd !== '128' ? ['rotorlab-threads-relaxed', ...names] : names;
}

// How many threads the trainer itself uses in a threaded module: threads '1' (the URL's
// parameter) keeps the module and its arithmetic but trains on one thread, as `rotorlab
// train --threads 1` does, so that the benchmark can set one thread beside two; null: the
// configuration's own (two).
export function trainerThreads(threads) {
  return threads === '1' ? 1 : null;
}

// What the status panel says of a module (trained on `trainer` threads: trainerThreads()).
export function moduleDescription(name, trainer = null) {
  const threads = name.includes('-threads') && trainer !== 1 ? '2 threads' : '1 thread';
  return `${threads}, ${name.endsWith('-relaxed') ? 'relaxed SIMD (fused multiply-add)' : 'SIMD128'}`;
}
