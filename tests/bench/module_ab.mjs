// Two builds of the single-threaded WebAssembly module side by side in one Node process,
// so that the machine's drift falls on both alike:
//   node --experimental-wasm-relaxed-simd tests/bench/module_ab.mjs \
//        A B [--steps 60000] [--gemm]
// A and B are module paths without the extension (e.g. wasm/dist/rotorlab, or a build
// with -DROTORLAB_WASM_THREADS=OFF -DROTORLAB_WASM_RELAXED_SIMD=ON -DROTORLAB_WASM_OUTPUT_DIR=DIR).
// By default both train the default recipe from seed 1 in alternating slices of 1000
// steps; it prints each one's time, B's over A's (total and the median slice) and whether
// they end at the same evaluation return (the same arithmetic gives the same bits).
// --gemm instead runs `bench gemm` (core/rl/gemm_benchmark.hpp) in each, three times
// alternating, and prints every kernel's share of each module's own peak.
import fs from 'node:fs';

import { WasmTrainer } from '../../web/src/wasm-api.js';

// Module paths, --steps N and --gemm, in any order.
const paths = [];
let steps = 60000;
let gemm = false;
for (let i = 2; i < process.argv.length; ++i) {
  const a = process.argv[i];
  if (a === '--gemm') gemm = true;
  else if (a === '--steps') steps = Number(process.argv[++i]);
  else paths.push(a);
}
if (paths.length !== 2) {
  console.error('usage: module_ab.mjs A B [--steps N] [--gemm]  (A, B: module paths without .mjs/.wasm)');
  process.exit(2);
}
if (!(Number.isInteger(steps) && steps >= 10000)) {
  console.error('--steps must be a whole number of 10000 or more (slices are compared past the 5000-step warm-up)');
  process.exit(2);
}
const [A, B] = paths;

async function load(file) {
  for (const ext of ['mjs', 'wasm'])
    if (!fs.existsSync(`${file}.${ext}`)) throw new Error(`no module at ${file}.${ext}`);
  const { default: create } = await import(`${fs.realpathSync(`${file}.mjs`)}?${file}`);
  return create({ wasmBinary: fs.readFileSync(`${file}.wasm`), printErr: () => {} });
}
const modules = [await load(A), await load(B)];

if (gemm) {
  const rows = new Map();
  for (let run = 0; run < 3; ++run)
    modules.forEach((m, which) => {
      const r = WasmTrainer.benchGemm(m, 5);
      const kernels = [
        ...r.kernels.map((k) => [`${k.network} ${k.layer} ${k.batch} ${k.pass}${k.input_rows ? ` (${k.input_rows} rows)` : ''}`, k.fraction_of_peak]),
        ["the critic update's products", r.critic_update.fraction_of_peak],
        ["the actor update's products", r.actor_update.fraction_of_peak],
      ];
      for (const [name, f] of kernels) {
        if (!rows.has(name)) rows.set(name, [[], []]);
        rows.get(name)[which].push(Math.round(100 * f));
      }
    });
  console.log(`${'kernel'.padEnd(52)} A (% of its peak)   B`);
  for (const [name, [a, b]] of rows) console.log(`${name.padEnd(52)} ${a.join(' / ').padEnd(18)} ${b.join(' / ')}`);
} else {
  const [ta, tb] = modules.map((m) => WasmTrainer.create(m, { seed: 1, total_steps: steps }));
  let sa = 0;
  let sb = 0;
  const ratios = [];
  while (!ta.finished) {
    let t = performance.now();
    ta.run(1000);
    const da = performance.now() - t;
    t = performance.now();
    tb.run(1000);
    const db = performance.now() - t;
    sa += da;
    sb += db;
    if (ta.step > 5000) ratios.push(db / da); // past the warm-up, when both update
  }
  ratios.sort((x, y) => x - y);
  const [ea, eb] = [ta, tb].map((t) => t.evaluate(32, 12345).return_mean);
  console.log(
    `A ${(sa / 1000).toFixed(2)} s, B ${(sb / 1000).toFixed(2)} s, B/A ${(sb / sa).toFixed(3)} ` +
      `(median slice ${ratios[ratios.length >> 1].toFixed(3)}); evaluation return A ${ea}, B ${eb}: ` +
      (ea === eb ? 'the same' : 'DIFFERENT'),
  );
}
