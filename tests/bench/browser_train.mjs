// The browser trainer's benchmark: full training runs in the page in headless Chromium.
//   node tests/bench/browser_train.mjs [--runs 3] [--steps 300000] [--seed 1]
//        [--eval-interval 10000] [--threads 0|1] [--simd 128|both] [--query K=V&...]
//        [--native] [--json FILE]
//   node tests/bench/browser_train.mjs --default-run [--seeds 1,2,3] [--native] ...
//   node tests/bench/browser_train.mjs --default-run --seeds 1,2,3 --drones 64 [--steer]
// For each run: a fresh page, Start training, wait for the run's end. Reports the
// wall time from the click to the end (the median over the runs), the worker's own
// training time and how it split (`slice_seconds`: training, the learning curve's
// evaluations, the flight checks; `timing`: the training's phases, and the helper thread's
// tasks the training thread ran itself), steps/s, the last evaluation, the frame rate while training (per
// second, minimum and median) and the worker's memory (the WebAssembly heap's peak, and
// the browser's measurement of the whole worker, performance.measureUserAgentSpecificMemory). --native also times the same configuration natively
// (wasm/native/reference, the same session code) for the ratio. --threads 0 loads the
// single-threaded module; --threads 1 the threaded one, training on one thread (the same
// arithmetic, as `rotorlab train --threads 1`). --simd 128 leaves relaxed
// SIMD out (web/src/module-choice.js); --simd both alternates the module the browser picks
// with that one, run by run, and reports each. --query adds the page's other parameters
// (main.js: maxfps, scale, aa). --default-run times the page's default run as a user
// meets it: only the seed is set (run k takes the k-th of --seeds), the run trains until
// it flies (the flight check, core/rl/flight_check.hpp) and the time is the time to a
// flying policy; --native then times `rotorlab train --seed N` (build/rotorlab, the same
// stop; with --threads 1, `--threads 1`) on the same seeds, for the ratio. --drones N flies each seed twice in the same
// browser, one after the other: as the page starts (six drones playing back rollouts), then
// with N drones flying the policy live beside the training (Fly live, 0.15 m apart); with
// --steer the benchmark also clicks the grid at a new point every second, holds an arrow
// key and gusts a drone every third second, as a user would. It reports both and the ratio
// of their median times.
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';

import { buildNativeReference } from '../web/native-reference.mjs';
import { launch, loadPage } from '../web/browser.mjs';

function option(name, fallback) {
  const i = process.argv.indexOf(`--${name}`);
  if (i < 0) return fallback;
  const v = process.argv[i + 1];
  return v === undefined || v.startsWith('--') ? true : v;
}

const defaultRun = Boolean(option('default-run', false));
const seedList = String(option('seeds', '')).split(',').filter(Boolean).map(Number);
const runs = Number(option('runs', seedList.length || 3));
const steps = Number(option('steps', 300000));
const seedOption = Number(option('seed', 1));
const evalInterval = Number(option('eval-interval', 10000));
const threads = option('threads', null);
const simd = option('simd', null);
const extraQuery = option('query', null);
const variants = simd === 'both' ? [null, '128'] : [simd];
const native = Boolean(option('native', false));
const jsonOut = option('json', null);
const liveDrones = option('drones', null) === null ? null : Number(option('drones', null));
const steer = Boolean(option('steer', false));
if (liveDrones !== null && !(Number.isInteger(liveDrones) && liveDrones >= 1 && liveDrones <= 64)) {
  console.error('--drones must be a whole number from 1 to 64');
  process.exit(2);
}

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
};

// A user at the live flight: a click on the grid at a new point, an arrow key held, a gust.
async function steerOnce(page, tick) {
  const p = [Math.sin(tick * 1.7) * 0.5, Math.cos(tick * 1.3) * 0.5, 0];
  const [x, y] = await page.evaluate((q) => window.__rotorlab.scene.screenPoint(q), p);
  await page.mouse.click(x, y);
  await page.keyboard.down('ArrowLeft');
  await page.waitForTimeout(100);
  await page.keyboard.up('ArrowLeft');
  if (tick % 3 === 0) await page.getByRole('button', { name: 'Gust', exact: true }).click();
}

async function oneRun(index, b, simd, live = null) {
  const { page } = b;
  const seed = seedList.length ? seedList[index % seedList.length] : seedOption;
  const query = new URLSearchParams(extraQuery || '');
  if (threads !== null) query.set('threads', threads);
  if (simd !== null) query.set('simd', simd);
  await loadPage(b, query.toString());
  await page.fill('#setting-seed', String(seed));
  if (!defaultRun) {
    await page.fill('#setting-total-steps', String(steps));
    await page.fill('#setting-eval-interval', String(evalInterval));
    await page.uncheck('#setting-until-flying');
  }
  await page.evaluate(() => {
    // Frames the 3D view actually drew, per whole second of training; and the run's time
    // on the page's clock, from the click on Start to the run's end (to this tick's 50 ms:
    // the benchmark's own once-a-second look would add up to a second).
    const w = window.__rotorlab;
    w.bench = { seconds: [], start: 0, frames: 0, clickedAt: null, endedAt: null };
    document.getElementById('start').addEventListener('click', () => (w.bench.clickedAt = performance.now()), { capture: true, once: true });
    const tick = () => {
      const b = w.bench;
      const now = performance.now();
      if (w.page.finishedAt) b.endedAt = now;
      if (w.page.state === 'running') {
        if (!b.start) {
          b.start = now;
          b.frames = w.scene.frames;
        } else if (now - b.start >= 1000) {
          b.seconds.push(((w.scene.frames - b.frames) * 1000) / (now - b.start));
          b.start = now;
          b.frames = w.scene.frames;
        }
      }
      if (!w.page.finishedAt) setTimeout(tick, 50);
    };
    tick();
  });
  if (live) await page.selectOption('#drone-count', String(live));
  const t0 = Date.now();
  await page.getByRole('button', { name: 'Start training' }).click();
  if (live) {
    await page.getByRole('button', { name: 'Fly live', exact: true }).click();
    await page.waitForFunction(() => window.__rotorlab.live.active, null, { timeout: 20000 });
  }
  let tick = 0;
  let peakWasm = 0;
  let timing = null; // the worker's breakdown of its training time (seconds), last seen
  let sliceSeconds = null; // its time by kind of work: training, evaluations, flight checks
  const deadline = t0 + 20 * 60 * 1000;
  for (;;) {
    const s = await page.evaluate(async () => {
      const w = window.__rotorlab;
      // The browser's own account of the worker's memory (JavaScript heap, the WebAssembly
      // memory included), started once training is well under way; it resolves at a GC.
      if (!w.memory && w.page.step > 0.6 * w.page.total && performance.measureUserAgentSpecificMemory) {
        w.memory = performance.measureUserAgentSpecificMemory().then(
          (m) => (w.memoryResult = m),
          (e) => (w.memoryResult = { error: String(e) }),
        );
      }
      const stats = await w.client.request('stats').catch(() => null);
      return { done: Boolean(w.page.finishedAt), stats, errors: w.page.errors };
    });
    if (s.stats) {
      peakWasm = Math.max(peakWasm, s.stats.memoryBytes || 0);
      if (s.stats.timing) timing = s.stats.timing;
      if (s.stats.sliceSeconds) sliceSeconds = s.stats.sliceSeconds;
    }
    if (s.errors.length) throw new Error(`page error: ${s.errors.join('; ')}`);
    if (s.done) break;
    if (Date.now() > deadline) throw new Error('training did not finish in 20 minutes');
    if (live && steer) {
      const t = Date.now();
      await steerOnce(page, ++tick);
      await page.waitForTimeout(Math.max(0, 1000 - (Date.now() - t)));
    } else await page.waitForTimeout(1000);
  }
  // The page's own tick marks the end up to 50 ms after the run's end, which this loop
  // may have seen first.
  await page.waitForFunction(() => window.__rotorlab.bench.endedAt !== null, null, { timeout: 10000, polling: 50 }).catch(() => {});
  const clock = await page.evaluate(() => window.__rotorlab.bench);
  // The breakdowns as the run ended (the loop above saw them up to a second before).
  const last = await page.evaluate(() => window.__rotorlab.client.request('stats').catch(() => null));
  if (last?.timing) timing = last.timing;
  if (last?.sliceSeconds) sliceSeconds = last.sliceSeconds;
  if (clock.clickedAt === null || clock.endedAt === null) throw new Error('the page saw no click on Start or no end of the run');
  const wall = (clock.endedAt - clock.clickedAt) / 1000;
  await page.waitForFunction(() => !window.__rotorlab.memory || window.__rotorlab.memoryResult, null, { timeout: 120000, polling: 1000 }).catch(() => {});
  const measured = await page.evaluate(() => {
    const m = window.__rotorlab.memoryResult;
    if (!m || !m.breakdown) return null;
    const worker = m.breakdown.filter((b) => b.attribution.some((a) => a.scope === 'DedicatedWorkerGlobalScope'));
    return { worker: worker.reduce((n, b) => n + b.bytes, 0), total: m.bytes };
  });
  const r = await page.evaluate(() => {
    const w = window.__rotorlab;
    const evals = w.page.evaluations;
    const liveDrones = w.live.active && w.live.frame ? w.live.frame[7] : 0;
    return { finished: w.page.finishedAt, module: w.page.module, last: evals[evals.length - 1], evaluations: evals.length, fps: w.bench.seconds, liveDrones };
  });
  const fps = r.fps.length ? r.fps : [0];
  const result = {
    run: index + 1,
    seed,
    drones: live ? `${live} live${steer ? ', steered and pushed' : ''}` : 'six playing back',
    live_drones_at_end: r.liveDrones,
    module: r.module,
    wall_s: wall,
    train_s: r.finished.elapsed,
    steps: r.finished.step,
    steps_per_s: r.finished.step / r.finished.elapsed,
    flew: r.finished.flight ? { step: r.finished.flight.step, seconds: r.finished.flight.seconds } : null,
    last_evaluation: {
      step: r.last.step,
      episode_length_mean: r.last.lengthMean,
      episode_length_std: r.last.lengthStd,
      return_mean: r.last.returnMean,
    },
    evaluations: r.evaluations,
    fps_min: Math.min(...fps),
    fps_median: median(fps),
    fps_seconds_below_30: fps.filter((f) => f < 30).length,
    fps_seconds: fps.length,
    // Which seconds dip says what caused them (the start, a flight check, the end).
    fps_per_second: fps.map((f) => Math.round(f * 10) / 10),
    peak_wasm_heap_mb: peakWasm / 2 ** 20,
    timing,
    slice_seconds: sliceSeconds,
    worker_memory_mb: measured ? measured.worker / 2 ** 20 : null,
    page_memory_mb: measured ? measured.total / 2 ** 20 : null,
  };
  console.log(JSON.stringify(result));
  return result;
}

const results = [];
const b = await launch();
try {
  for (let i = 0; i < runs; ++i)
    for (const v of variants) {
      results.push(await oneRun(i, b, v));
      if (liveDrones !== null) results.push(await oneRun(i, b, v, liveDrones));
    }
} finally {
  await b.close();
}

const summarise = (rs) => ({
  median_wall_s: median(rs.map((r) => r.wall_s)),
  median_train_s: median(rs.map((r) => r.train_s)),
  median_last_length: median(rs.map((r) => r.last_evaluation.episode_length_mean)),
  min_fps: Math.min(...rs.map((r) => r.fps_min)),
  median_fps: median(rs.map((r) => r.fps_median)),
  peak_wasm_heap_mb: Math.max(...rs.map((r) => r.peak_wasm_heap_mb)),
  worker_memory_mb: Math.max(...rs.map((r) => r.worker_memory_mb || 0)),
});
const baseline = liveDrones === null ? results : results.filter((r) => r.drones === 'six playing back');
const modules = [...new Set(results.map((r) => r.module))];
const summary = {
  steps: defaultRun ? 'until it flies' : steps,
  seeds: [...new Set(results.map((r) => r.seed))],
  runs,
  flew: baseline.filter((r) => r.flew).length,
  threads: threads === null ? 'auto' : threads,
  modules,
  ...summarise(baseline),
  load_average: fs.readFileSync('/proc/loadavg', 'utf8').trim(),
};
if (liveDrones !== null) {
  const liveRuns = results.filter((r) => !baseline.includes(r));
  summary.live = { drones: liveRuns[0].drones, flew: liveRuns.filter((r) => r.flew).length, ...summarise(liveRuns) };
  summary.live_over_default_wall = summary.live.median_wall_s / summary.median_wall_s;
  summary.live_over_default_train = summary.live.median_train_s / summary.median_train_s;
}
if (modules.length > 1) summary.by_module = Object.fromEntries(modules.map((m) => [m, summarise(results.filter((r) => r.module === m))]));

if (native && defaultRun) {
  // The command a user types, timed as a whole (its evaluations, checks and files included).
  const times = [];
  for (const r of results) {
    const dir = fs.mkdtempSync('/tmp/rotorlab-native-');
    const t0 = process.hrtime.bigint();
    // One trainer thread in the page (--threads 1): one natively too.
    const oneThread = threads === '1' ? ['--threads', '1'] : [];
    const p = spawnSync('build/rotorlab', ['train', '--seed', String(r.seed), ...oneThread, '--out', `${dir}/run`], { encoding: 'utf8' });
    const seconds = Number(process.hrtime.bigint() - t0) / 1e9;
    fs.rmSync(dir, { recursive: true, force: true });
    if (p.status !== 0) throw new Error(`rotorlab train failed: ${p.stderr}`);
    times.push(seconds);
    console.log(JSON.stringify({ native_seed: r.seed, seconds, last_line: p.stderr.trim().split('\n').pop() }));
  }
  summary.native_median_s = median(times);
  summary.browser_over_native = summary.median_wall_s / summary.native_median_s;
} else if (native) {
  const seed = seedOption;
  const exe = buildNativeReference();
  const config = JSON.stringify({ seed, total_steps: steps });
  const times = [];
  for (let i = 0; i < runs; ++i) {
    const p = spawnSync(exe, ['train', config, String(evalInterval), '32', '12345'], { encoding: 'utf8' });
    if (p.status !== 0) throw new Error(`native reference failed: ${p.stderr}`);
    const done = JSON.parse(p.stdout.trim().split('\n').pop());
    times.push(done.seconds);
    console.log(JSON.stringify({ native_run: i + 1, seconds: done.seconds, final: done.final }));
  }
  summary.native_median_s = median(times);
  summary.browser_over_native = summary.median_wall_s / summary.native_median_s;
}

console.log(JSON.stringify(summary, null, 2));
if (jsonOut) fs.writeFileSync(jsonOut, `${JSON.stringify({ summary, results }, null, 2)}\n`);
