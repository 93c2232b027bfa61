// The WebAssembly trainer through its JavaScript API, in Node.
import { compileAndRunHeader, loadWasm } from '../helpers.mjs';
import { EvaluationJob, FlightCheckJob, moduleConstants, WasmTrainer } from '../../../web/src/wasm-api.js';

let m;
beforeAll(async () => {
  m = await loadWasm();
});

const small = (steps, extra = {}) => ({ seed: 1, total_steps: steps, td3: { critic_warmup: 500, actor_warmup: 1000, ...extra } });

describe('WebAssembly trainer', () => {
  test('is the single-threaded build', () => {
    expect(WasmTrainer.threads(m)).toBe(false);
  });

  test("exports the core's constants the page reads", () => {
    const { paper_config: paper, tracking_config: tracking, model_presets: presets, live, ...constants } = moduleConstants(m);
    expect(constants).toEqual({
      dt: 0.01,
      episode_steps: 500,
      frame_values: 11,
      start_values: 19,
      default_total_steps: 300000,
      evaluation_interval: 10000,
    });
    // The paper's preset (configs/paper.json, checked against the reference in ctest).
    // The live flight's frame layout and limits (wasm/session.hpp, core/control/live_flight.hpp).
    expect(live).toEqual({
      header_values: 8,
      drone_values: 19,
      log_row_values: 15,
      max_drones: 64,
      max_spacing: 0.5,
      setpoint_limit: 5,
      setpoint_speed: 0.5,
      max_push_speed: 5,
      max_push_spin: 60,
      max_push_seconds: 1,
      log_steps: 1000,
    });
    expect(paper.mdp.reward.constant).toBe(2);
    expect(paper.mdp.reward.position_norm_weight).toBe(0);
    expect(paper.mdp.linear_velocity_limit).toBe(1000);
    expect(paper.td3.exploration_noise).toBeCloseTo(0.1, 6);
    expect(Object.keys(paper)).toEqual(['mdp', 'td3']);
    // The tracking recipe (configs/tracking.json over the defaults, checked in ctest).
    expect(tracking.mdp.disturbance_distribution).toBe('uniform');
    expect(tracking.mdp.disturbance_force).toBeCloseTo(0.3, 6);
    expect(tracking.mdp.initial_linear_velocity).toBe(1.5);
    expect(tracking.td3.exploration_noise_decay).toBe(false);
    expect(Object.keys(tracking)).toEqual(['mdp', 'td3']);
    // The airframe presets (models/*.json) for the page's picker.
    expect(Object.keys(presets)).toEqual(['crazyflie', 'crazyflie_brushless']);
    expect(presets.crazyflie_brushless.mass).toBe(0.04338);
    expect(presets.crazyflie_brushless.rpm_range).toEqual([7327, 21662]);
  });

  test("checks an airframe file with the core's loader and names a bad field", () => {
    const { model_presets: presets } = moduleConstants(m);
    expect(WasmTrainer.checkModel(m, presets.crazyflie_brushless)).toEqual(presets.crazyflie_brushless);
    expect(() => WasmTrainer.checkModel(m, { ...presets.crazyflie, mass: -1 })).toThrow('model field "mass": must be positive, got -1');
    expect(() => WasmTrainer.checkModel(m, { ...presets.crazyflie, wings: 2 })).toThrow('model field "wings": unknown field');
    // A preset by name trains, and its header names it.
    const t = WasmTrainer.create(m, { ...small(200), model: 'crazyflie_brushless' });
    t.run(200);
    expect(t.config().model.name).toBe('crazyflie_brushless');
    expect(t.exportHeader()).toContain('#define ROTORLAB_POLICY_AIRFRAME "crazyflie_brushless"');
    t.destroy();
  });

  test("measures the kernels on the recipe's shapes beside the module's own FMA peak", () => {
    const r = WasmTrainer.benchGemm(m, 1);
    expect(r.simd).toBe('SIMD128');
    expect(r.lanes).toBe(4);
    expect(r.peak_gflops).toBeGreaterThan(0);
    expect(r.kernels.length).toBeGreaterThan(10);
    for (const k of r.kernels) {
      expect(k.gflops).toBeGreaterThan(0);
      expect(k.fraction_of_peak).toBeGreaterThan(0);
    }
    expect(r.critic_update.flops).toBeGreaterThan(r.actor_update.flops);
    expect(() => WasmTrainer.benchGemm(m, 0)).toThrow('1 to 100 repeats');
  });

  test('trains up to each evaluation the core schedules, and says when one is due', () => {
    const t = WasmTrainer.create(m, small(2500));
    t.setSchedule({ interval: 1000 });
    const due = [];
    while (!t.finished) if (t.train(300)) due.push(t.step);
    expect(due).toEqual([1000, 2000, 2500]);
    expect(() => t.setSchedule({ interval: 0 })).toThrow('evaluation interval');
    t.destroy();
  });

  test("runs the core's flight check in pieces after a curve evaluation, and an unflown run ends at its budget", () => {
    const t = WasmTrainer.create(m, small(2000));
    t.setSchedule({ interval: 1000, untilFlying: true });
    while (!t.train(500)) {}
    const curve = new EvaluationJob(t, 8, 1);
    while (!curve.advance(100)) {}
    // An untrained policy falls at once: below the screen, no check is due.
    expect(curve.result().episode_length_mean).toBeLessThan(470);
    expect(t.evaluated(curve)).toBe(false);
    curve.destroy();
    // The check itself, as the worker runs it when the screen passes.
    const check = new FlightCheckJob(t);
    let pieces = 0;
    while (!check.advance(8)) pieces += 1;
    expect(pieces).toBeGreaterThan(3);
    const r = check.result();
    expect(r.flies).toBe(false);
    // It falls in the hover screen's 32 flights: no episodes, no hover test flown.
    expect(r.screen.hover_episodes).toBe(32);
    expect(r.screen.hover_survival).toBeLessThan(0.5);
    expect(r.episode_length_mean).toBeUndefined();
    expect(r.hover_survival).toBeUndefined();
    check.record(1.5);
    check.destroy();
    expect(t.flight()).toBeNull();
    while (!t.finished) t.train(1000);
    expect(t.step).toBe(2000);
    t.destroy();
  });

  test("counts the training's arithmetic for the page's GFLOP/s", () => {
    const t = WasmTrainer.create(m, small(1200, { critic_interval: 10, actor_interval: 20 }));
    expect(t.flops).toBe(0);
    t.run(499);  // actions only: the critics start at 500
    const acting = t.flops;
    expect(acting).toBeGreaterThan(0);
    t.run(1);  // the first critic update
    const oneUpdate = t.flops - acting;
    expect(oneUpdate).toBeGreaterThan(100 * (acting / 499));
    t.run(700);  // through the actor's start at 1000
    expect(t.flops).toBeGreaterThan(acting + 70 * oneUpdate);
    // The breakdown the page's benchmark reports: every phase ran, and with no helper
    // thread in this build none of its tasks was taken back.
    const timing = t.timing();
    for (const phase of ['simulation', 'action_inference', 'critic_updates', 'actor_updates'])
      expect(timing[phase]).toBeGreaterThan(0);
    expect(timing.helper_tasks_taken_back).toBe(0);
    t.destroy();
  });

  test('bad settings fail with the field named, and the module stays usable', () => {
    expect(() => WasmTrainer.create(m, { seed: 1, mdp: { action_history: -1 } })).toThrow('config field "mdp.action_history"');
    expect(() => WasmTrainer.create(m, { seed: -3 })).toThrow('config field "seed"');
    expect(() => WasmTrainer.create(m, { td3: { totl_steps: 5 } })).toThrow('config field "td3.totl_steps": unknown field');
    const t = WasmTrainer.create(m, small(100));
    expect(t.run(1000)).toBe(100);
    expect(t.finished).toBe(true);
    t.destroy();
  });

  test('trains in chunks, evaluates, and evaluation in pieces gives the same numbers', () => {
    const t = WasmTrainer.create(m, small(3000));
    expect(t.config().threads).toBe(1);
    let n = 0;
    while (!t.finished) n += t.run(250);
    expect(n).toBe(3000);
    expect(t.step).toBe(3000);
    const whole = t.evaluate(16, 99);
    const job = new EvaluationJob(t, 16, 99);
    let pieces = 0;
    while (!job.advance(7)) pieces += 1;
    expect(pieces).toBeGreaterThan(0);
    expect(job.result()).toEqual(whole);
    job.destroy();
    expect(whole.episodes).toBe(16);
    expect(whole.episode_length_mean).toBeGreaterThan(0);
    t.destroy();
  });

  test('rolls out the current policy from sampled and from given starts', () => {
    const t = WasmTrainer.create(m, small(1000));
    t.run(1000);
    const { frame_values: FRAME_VALUES, start_values: START_VALUES } = moduleConstants(m);
    const r = t.rolloutSampled(3, 50, 4);
    expect(r.frames.length).toBe(3 * 51 * FRAME_VALUES);
    expect(r.lengths.length).toBe(3);
    for (const l of r.lengths) expect(l).toBeGreaterThanOrEqual(1);
    // Given starts: level at the origin, still, no disturbance; rotors start mid-range.
    const starts = new Float32Array(2 * START_VALUES);
    starts.set([0, 0, 0, 1, 0, 0, 0], 0);
    starts.set([0.1, 0.2, -0.1, 1, 0, 0, 0], START_VALUES);
    const g = t.rollout(starts, 20, 5);
    expect(Array.from(g.frames.slice(0, 7))).toEqual([0, 0, 0, 1, 0, 0, 0]);
    expect(g.frames[21 * FRAME_VALUES + 0]).toBeCloseTo(0.1, 6);
    expect(g.frames[7]).toBeCloseTo(10851, 0);
    expect(() => t.rollout(new Float32Array(5), 10, 1)).toThrow('multiple of 19');
    t.destroy();
  });

  test('flies the figure-eight and reports the RMSE', () => {
    const t = WasmTrainer.create(m, small(1000));
    const r = t.figureEight({ period: 5.5, scale: 1, cycles: 1 });
    // 2 s of hover at the first point, then one cycle; a crash ends the flight early.
    expect(r.steps).toBeLessThanOrEqual(200 + 550);
    expect(r.flight.frames.length).toBe((r.steps + 1) * 11);
    expect(r.reference.length).toBe((r.steps + 1) * 3);
    expect(Array.from(r.reference.slice(0, 3))).toEqual([1, 0, 0]);
    expect(Array.from(r.flight.frames.slice(0, 7))).toEqual([1, 0, 0, 1, 0, 0, 0]); // level at the first point
    if (r.crashed) {
      expect(r.rmse).toBeNull(); // infinite
    } else {
      expect(r.steps).toBe(750);
      expect(r.reference[(200 + 275) * 3]).toBeCloseTo(-1, 4); // half a period in: (-1, 0, 0)
      expect(r.rmse).toBeGreaterThan(0);
    }
    expect(() => t.figureEight({ period: 0.2 })).toThrow('period');
    t.destroy();
  });

  test('exports a header that compiles as C99 with -Werror and passes its self-test', () => {
    const t = WasmTrainer.create(m, small(2000));
    t.run(2000);
    const header = t.exportHeader();
    expect(header).toContain('#define ROTORLAB_POLICY_STEPS 2000LL');
    expect(header).toContain('#define ROTORLAB_POLICY_SEED 1ULL');
    const r = compileAndRunHeader(header);
    expect(r.output).toContain('self-test passed');
    expect(r.status).toBe(0);
    t.destroy();
  });

  test('a checkpoint continues bit for bit', () => {
    const a = WasmTrainer.create(m, small(4000));
    a.run(2500);
    const bytes = a.checkpoint();
    const b = WasmTrainer.fromCheckpoint(m, bytes);
    expect(b.step).toBe(2500);
    a.run(1500);
    b.run(1500);
    expect(b.evaluate(8, 3)).toEqual(a.evaluate(8, 3));
    expect(Array.from(b.checkpoint())).toEqual(Array.from(a.checkpoint()));
    a.destroy();
    b.destroy();
  });

  test('bad checkpoint files fail in words', () => {
    const a = WasmTrainer.create(m, small(1000));
    a.run(600);
    const bytes = a.checkpoint();
    a.destroy();
    expect(() => WasmTrainer.fromCheckpoint(m, new TextEncoder().encode('hello, not a checkpoint'))).toThrow('not a rotorlab checkpoint');
    expect(() => WasmTrainer.fromCheckpoint(m, bytes.slice(0, bytes.length - 100))).toThrow('truncated');
    const corrupt = bytes.slice();
    corrupt[corrupt.length - 50] ^= 0xff;
    expect(() => WasmTrainer.fromCheckpoint(m, corrupt)).toThrow('corrupted');
    // Still usable afterwards.
    expect(WasmTrainer.fromCheckpoint(m, bytes).step).toBe(600);
  });
});
