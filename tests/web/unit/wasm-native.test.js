// The WebAssembly build against the native build, same seed, same steps: the browser
// trainer's session code (wasm/session.cpp) built both ways (wasm/native/reference.cpp).
//
// What agrees: the simulator, the initial networks and the evaluation (to float rounding,
// ~1e-7 relative), and any saved policy evaluated by either build. What does not stay
// equal: the trained weights. The native build contracts a*b+c into fused multiply-adds
// (GCC's default with -march=native), WebAssembly SIMD has no FMA, so the products round
// differently in the last bit; thousands of gradient steps amplify that, as any change of
// floating-point order would. Reported here, not asserted.
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

import { loadWasm, tempDir } from '../helpers.mjs';
import { buildNativeReference } from '../native-reference.mjs';
import { WasmTrainer } from '../../../web/src/wasm-api.js';

const CONFIG = { seed: 1, total_steps: 5000, td3: { critic_warmup: 1000, actor_warmup: 2000 } };
const INTERVAL = 1000;
const EPISODES = 32;
const EVAL_SEED = 12345;

let m;
let native;
let dir;
beforeAll(async () => {
  m = await loadWasm();
  const exe = buildNativeReference();
  dir = tempDir();
  const p = spawnSync(exe, ['train', JSON.stringify(CONFIG), String(INTERVAL), String(EPISODES), String(EVAL_SEED), path.join(dir, 'native.ckpt')], {
    encoding: 'utf8',
  });
  if (p.status !== 0) throw new Error(`native reference failed: ${p.stderr}`);
  const lines = p.stdout.trim().split('\n').map((l) => JSON.parse(l));
  native = { evaluations: lines.filter((l) => !l.done), done: lines.find((l) => l.done), exe };
});

afterAll(() => fs.rmSync(dir, { recursive: true, force: true }));

const close = (a, b, rel) => Math.abs(a - b) <= rel * Math.max(1, Math.abs(a), Math.abs(b));

describe('WebAssembly and native builds', () => {
  test('agree on every evaluation before the actor is first trained', () => {
    const t = WasmTrainer.create(m, CONFIG);
    const wasm = [];
    while (!t.finished) {
      t.run(INTERVAL);
      wasm.push({ step: t.step, ...t.evaluate(EPISODES, EVAL_SEED) });
    }
    expect(wasm.map((e) => e.step)).toEqual(native.evaluations.map((e) => e.step));
    const report = [];
    wasm.forEach((w, i) => {
      const n = native.evaluations[i];
      report.push(`step ${w.step}: length ${w.episode_length_mean} vs ${n.episode_length_mean}, return ${w.return_mean.toFixed(6)} vs ${n.return_mean.toFixed(6)}`);
      if (w.step <= CONFIG.td3.actor_warmup) {
        expect(w.episode_length_mean).toBe(n.episode_length_mean);
        expect(close(w.return_mean, n.return_mean, 1e-5)).toBe(true);
        expect(close(w.return_std, n.return_std, 1e-5)).toBe(true);
      }
    });
    console.log(`WASM vs native (same seed, same steps):\n${report.join('\n')}`);
    t.destroy();
  });

  test('evaluate the same policy (a native checkpoint) to float tolerance', () => {
    const bytes = new Uint8Array(fs.readFileSync(path.join(dir, 'native.ckpt')));
    const t = WasmTrainer.fromCheckpoint(m, bytes);
    expect(t.step).toBe(5000);
    const w = t.evaluate(EPISODES, EVAL_SEED);
    const n = native.done.final;
    expect(w.episode_length_mean).toBeCloseTo(n.episode_length_mean, 6);
    expect(close(w.return_mean, n.return_mean, 1e-5)).toBe(true);
    expect(close(w.return_std, n.return_std, 1e-4)).toBe(true);

    // Same weights, same header, apart maybe from the last digit of the test action
    // (computed by each build's own forward pass).
    const nativeHeader = spawnSync(native.exe, ['header', path.join(dir, 'native.ckpt')], { encoding: 'utf8' }).stdout;
    const strip = (h) => h.replace(/rotorlab_policy_test_action\[[^\]]*\][^;]*;/s, '');
    expect(strip(t.exportHeader())).toBe(strip(nativeHeader));
    t.destroy();
  });

  test('load a checkpoint of a threaded native run (parallel critics) in the single-threaded module', () => {
    const file = path.join(dir, 'threaded.ckpt');
    const config = JSON.stringify({ seed: 2, td3: { total_steps: 1500, critic_warmup: 500, actor_warmup: 1000 } });
    const p = spawnSync(native.exe, ['train', config, '1500', '8', '1', file], { encoding: 'utf8', env: { ...process.env, ROTORLAB_THREADS: '1' } });
    expect(p.status).toBe(0);
    const done = JSON.parse(p.stdout.trim().split('\n').pop());
    expect(done.threads).toBe(true);
    const t = WasmTrainer.fromCheckpoint(m, new Uint8Array(fs.readFileSync(file)));
    // The flag stays as trained; without threads the module runs both critics inline.
    expect(t.config().threads).toBe(2);
    expect(t.step).toBe(1500);
    const w = t.evaluate(8, 1);
    expect(w.episode_length_mean).toBe(done.final.episode_length_mean);
    expect(close(w.return_mean, done.final.return_mean, 1e-5)).toBe(true);
    t.destroy();
  });
});
