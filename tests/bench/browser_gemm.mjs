// `rotorlab bench gemm` inside the page's WebAssembly module, where the page trains: the
// matrix kernels on the recipe's shapes beside the module's own FMA peak (one thread,
// core/rl/gemm_benchmark.hpp), in headless Chromium with the module the page picks.
//   node tests/bench/browser_gemm.mjs [--repeats 5] [--query simd=128] [--json FILE]
// Prints one row per kernel and the 64-row products' share of the peak (their median and
// lowest), the number the page's distance to its own limit is read from.
import fs from 'node:fs';

import { launch, loadPage } from '../web/browser.mjs';

function option(name, fallback) {
  const i = process.argv.indexOf(`--${name}`);
  return i < 0 ? fallback : process.argv[i + 1];
}
const repeats = Number(option('repeats', 5));
const query = option('query', '');
const jsonOut = option('json', null);

const b = await launch();
let r;
let module;
try {
  await loadPage(b, query);
  module = await b.page.evaluate(() => window.__rotorlab.page.module);
  r = await b.page.evaluate((n) => window.__rotorlab.client.request('bench-gemm', { repeats: n }), repeats);
} finally {
  await b.close();
}
const pct = (x) => `${(100 * x).toFixed(0)} %`;
console.log(`bench gemm in the page's module ${module} (${r.simd}, ${r.lanes} lanes, median of ${r.repeats}); peak ${r.peak_gflops.toFixed(1)} GFLOP/s`);
for (const k of r.kernels) {
  const rows = k.pass === 'input gradient' && k.input_rows < k.inputs ? ` (${k.input_rows} rows)` : '';
  console.log(`  ${k.network.padEnd(7)} ${k.layer.padEnd(9)} ${String(k.batch).padStart(5)}  ${(k.pass + rows).padEnd(24)} ${k.gflops.toFixed(1).padStart(7)} GFLOP/s ${pct(k.fraction_of_peak).padStart(6)}`);
}
// The products with 64 result rows: forward and weight gradient of a 64-output layer, the
// input gradient of a 64-input one (all of its rows asked for).
const rows64 = r.kernels.filter((k) => (k.pass === 'input gradient' ? k.input_rows : k.outputs) === 64);
const shares = rows64.map((k) => k.fraction_of_peak).sort((a, b) => a - b);
console.log(`  critic update's products ${r.critic_update.gflops.toFixed(1)} GFLOP/s (${pct(r.critic_update.fraction_of_peak)}), actor update's ${r.actor_update.gflops.toFixed(1)} GFLOP/s (${pct(r.actor_update.fraction_of_peak)})`);
console.log(`  64-row products: median ${pct(shares[shares.length >> 1])}, lowest ${pct(shares[0])} of the module's peak (${shares.length} kernels)`);
if (jsonOut) fs.writeFileSync(jsonOut, `${JSON.stringify({ module, ...r }, null, 2)}\n`);
