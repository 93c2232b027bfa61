// JavaScript face of the WebAssembly trainer (wasm/exports.cpp): one class, plain values
// in and out. Used by the Web Worker and by the Node tests; never on the page's thread.

// The module's constants (rl_constants in wasm/exports.cpp): dt, episode_steps,
// frame_values (a flight frame: position, orientation w x y z, rotor speeds),
// start_values (a given start: position, orientation, velocity, angular velocity, force,
// torque), default_total_steps, evaluation_interval. Read once per module.
const constantsOf = new WeakMap();
export function moduleConstants(m) {
  if (!constantsOf.has(m)) constantsOf.set(m, Object.freeze(JSON.parse(m.UTF8ToString(m._rl_constants()))));
  return constantsOf.get(m);
}

function lastError(m) {
  return m.UTF8ToString(m._rl_last_error()) || 'unknown error in the trainer';
}

function withString(m, text, f) {
  const size = m.lengthBytesUTF8(text) + 1;
  const ptr = m._malloc(size);
  try {
    m.stringToUTF8(text, ptr, size);
    return f(ptr);
  } finally {
    m._free(ptr);
  }
}

function json(m, ptr) {
  if (!ptr) throw new Error(lastError(m));
  return JSON.parse(m.UTF8ToString(ptr));
}

// The float buffer of the last rollout: drones lengths, then frames.
function readRollout(m, drones, steps) {
  const ptr = m._rl_floats() >> 2;
  const size = m._rl_floats_size();
  const all = m.HEAPF32.slice(ptr, ptr + size);
  const frameCount = drones * (steps + 1) * moduleConstants(m).frame_values;
  return {
    drones,
    steps,
    lengths: Int32Array.from(all.subarray(0, drones)),
    frames: all.slice(drones, drones + frameCount),
    rest: all.subarray(drones + frameCount),
  };
}

export class WasmTrainer {
  constructor(module, handle) {
    this.m = module;
    this.handle = handle;
  }

  static threads(module) {
    return module._rl_threads() === 1;
  }

  // config: TrainingConfig as an object ({seed, mdp: {...}, td3: {...}}); throws an Error
  // with the core's message (e.g. 'config field "total_steps": ...').
  // An airframe (model JSON object) as the core's strict loader reads it; throws its error
  // naming the field (e.g. 'model field "mass": must be positive, got -1').
  static checkModel(module, model) {
    return json(module, withString(module, JSON.stringify(model), (ptr) => module._rl_check_model(ptr)));
  }

  // The matrix kernels on the recipe's shapes beside this module's own FMA peak, one
  // thread (rotorlab bench gemm's JSON): how far the page is from its own limit.
  static benchGemm(module, repeats = 3) {
    return json(module, module._rl_bench_gemm(repeats));
  }

  static create(module, config) {
    const handle = withString(module, JSON.stringify(config), (ptr) => module._rl_create(ptr));
    if (!handle) throw new Error(lastError(module));
    return new WasmTrainer(module, handle);
  }

  static fromCheckpoint(module, bytes) {
    const ptr = module._rl_checkpoint_input(bytes.length);
    if (!ptr) throw new Error(lastError(module));
    module.HEAPU8.set(bytes, ptr);
    const handle = module._rl_load_checkpoint();
    if (!handle) throw new Error(lastError(module));
    return new WasmTrainer(module, handle);
  }

  destroy() {
    if (this.handle) this.m._rl_destroy(this.handle);
    this.handle = 0;
  }

  run(steps) {
    const n = this.m._rl_run(this.handle, steps);
    if (n < 0) throw new Error(lastError(this.m));
    return n;
  }

  // The core's train-and-evaluate schedule: evaluations every `interval` steps and at the
  // end, and whether the run ends once it flies (core/rl/training_run.hpp); train(steps)
  // stops at the next evaluation and returns whether it is due now.
  setSchedule({ interval, untilFlying = false }) {
    if (!this.m._rl_set_schedule(this.handle, interval, untilFlying ? 1 : 0)) throw new Error(lastError(this.m));
  }
  train(steps) {
    const due = this.m._rl_train(this.handle, steps);
    if (due < 0) throw new Error(lastError(this.m));
    return due === 1;
  }

  get step() {
    return this.m._rl_step(this.handle);
  }
  // The training step of the policy exportHeader() writes: the current one, or the best
  // curve's of a run that spent its budget without flying.
  get keptStep() {
    return this.m._rl_kept_step(this.handle);
  }
  get totalSteps() {
    return this.m._rl_total_steps(this.handle);
  }
  // The budget is spent, or the run trains until it flies and has flown.
  get finished() {
    return this.m._rl_finished(this.handle) === 1;
  }
  // After a curve evaluation (an EvaluationJob that is done): whether the flight check is due.
  evaluated(job) {
    return this.m._rl_evaluated(this.handle, job.handle) === 1;
  }
  // When the run first flew: null, or {step, seconds, check: {flies, episode_length_mean, ...}}.
  flight() {
    return json(this.m, this.m._rl_flight(this.handle));
  }
  // Matrix-product FLOPs of the training so far (the core's count, Td3::work).
  get flops() {
    return this.m._rl_flops(this.handle);
  }

  config() {
    return json(this.m, this.m._rl_config(this.handle));
  }
  timing() {
    return json(this.m, this.m._rl_timing(this.handle));
  }
  evaluate(episodes, seed) {
    return json(this.m, this.m._rl_evaluate(this.handle, episodes, seed));
  }

  rolloutSampled(drones, steps, seed) {
    if (!this.m._rl_rollout_sampled(this.handle, drones, steps, seed)) throw new Error(lastError(this.m));
    const { rest, ...r } = readRollout(this.m, drones, steps);
    return r;
  }

  // starts: Float32Array of drones x moduleConstants(m).start_values.
  rollout(starts, steps, seed) {
    const startValues = moduleConstants(this.m).start_values;
    const drones = starts.length / startValues;
    if (!Number.isInteger(drones) || drones < 1) throw new Error(`rollout starts must be a multiple of ${startValues} values`);
    const ptr = this.m._malloc(starts.length * 4);
    try {
      this.m.HEAPF32.set(starts, ptr >> 2);
      if (!this.m._rl_rollout(this.handle, ptr, drones, steps, seed)) throw new Error(lastError(this.m));
    } finally {
      this.m._free(ptr);
    }
    const { rest, ...r } = readRollout(this.m, drones, steps);
    return r;
  }

  figureEight({ period = 5.5, scale = 1, cycles = 4, seed = 1 } = {}) {
    const summary = json(this.m, this.m._rl_figure_eight(this.handle, period, scale, cycles, seed));
    const { rest, ...flight } = readRollout(this.m, 1, summary.steps);
    return { ...summary, flight, reference: rest.slice() };
  }

  // The current policy flying live toward a setpoint (core/control/live_flight.hpp):
  // `drones` (1 to constants.live.max_drones) in a square `spacing` m apart; a new call
  // starts a new flight. Bad values throw the core's words.
  startLive(drones, spacing, seed) {
    if (!this.m._rl_live_start(this.handle, drones, spacing, seed)) throw new Error(lastError(this.m));
  }
  stopLive() {
    this.m._rl_live_stop(this.handle);
  }
  setLiveSetpoint([x, y, z]) {
    if (!this.m._rl_live_setpoint(this.handle, x, y, z)) throw new Error(lastError(this.m));
  }
  // velocity (world, m/s) and spin (body, rad/s) added over `seconds`.
  pushLive(drone, [vx, vy, vz], [wx, wy, wz], seconds) {
    if (!this.m._rl_live_push(this.handle, drone, vx, vy, vz, wx, wy, wz, seconds)) throw new Error(lastError(this.m));
  }
  advanceLive(steps) {
    if (!this.m._rl_live_advance(this.handle, steps)) throw new Error(lastError(this.m));
  }
  // A copy of the flight's frame now (live-frame.js reads it): the one copy out of the
  // module's memory, which the worker then hands to the page without another.
  liveFrame() {
    const ptr = this.m._rl_live_frame(this.handle);
    if (!ptr) throw new Error(lastError(this.m));
    const live = moduleConstants(this.m).live;
    const at = ptr >> 2;
    const drones = this.m.HEAPF32[at + 7];
    return this.m.HEAPF32.slice(at, at + live.header_values + drones * live.drone_values);
  }
  // The log: drones x samples x constants.live.log_row_values floats, drone-major.
  liveLog() {
    if (!this.m._rl_live_log(this.handle)) throw new Error(lastError(this.m));
    const ptr = this.m._rl_floats() >> 2;
    return this.m.HEAPF32.slice(ptr, ptr + this.m._rl_floats_size());
  }

  exportHeader() {
    const ptr = this.m._rl_export_header(this.handle);
    if (!ptr) throw new Error(lastError(this.m));
    return this.m.UTF8ToString(ptr);
  }

  // A copy of the checkpoint bytes (the module's buffer is freed at once).
  checkpoint() {
    const ptr = this.m._rl_checkpoint(this.handle);
    if (!ptr) throw new Error(lastError(this.m));
    const size = this.m._rl_bytes_size();
    const bytes = this.m.HEAPU8.slice(ptr, ptr + size);
    this.m._rl_release_bytes();
    return bytes;
  }

  memoryBytes() {
    return this.m.HEAPU8.length;
  }
}

// evaluate() in pieces over a snapshot of the current actor: advance(steps) flies that
// many steps of the batch and says whether it is done; result() gives what evaluate gives.
export class EvaluationJob {
  constructor(trainer, episodes, seed) {
    this.m = trainer.m;
    this.handle = this.m._rl_eval_start(trainer.handle, episodes, seed);
    if (!this.handle) throw new Error(lastError(this.m));
  }
  advance(steps) {
    return this.m._rl_eval_advance(this.handle, steps) === 1;
  }
  result() {
    return json(this.m, this.m._rl_eval_result(this.handle));
  }
  destroy() {
    if (this.handle) this.m._rl_eval_destroy(this.handle);
    this.handle = 0;
  }
}

// The full flight check (core/rl/flight_check.hpp) of the current policy in pieces, like
// EvaluationJob; record(seconds) hands its verdict to the run.
export class FlightCheckJob {
  constructor(trainer) {
    this.m = trainer.m;
    this.trainer = trainer;
    this.handle = this.m._rl_check_start(trainer.handle);
    if (!this.handle) throw new Error(lastError(this.m));
  }
  advance(steps) {
    return this.m._rl_check_advance(this.handle, steps) === 1;
  }
  result() {
    return json(this.m, this.m._rl_check_result(this.handle));
  }
  record(seconds) {
    this.m._rl_checked(this.trainer.handle, this.handle, seconds);
  }
  destroy() {
    if (this.handle) this.m._rl_check_destroy(this.handle);
    this.handle = 0;
  }
}

// The flight readiness suite on the kept policy (core/rl/readiness.hpp), one condition or
// figure eight per advance(); toHeader() puts its table into the header's comment from then on.
export class ReadinessJob {
  // suite: a readiness file's text, '' for the shipped one; a bad one throws the core's words.
  constructor(trainer, suite = '') {
    this.m = trainer.m;
    this.trainer = trainer;
    this.handle = withString(this.m, suite, (ptr) => this.m._rl_readiness_start(trainer.handle, ptr));
    if (!this.handle) throw new Error(lastError(this.m));
  }
  advance() {
    const r = this.m._rl_readiness_advance(this.handle);
    if (r < 0) throw new Error(lastError(this.m));
    return r === 1;
  }
  get done() {
    return this.m._rl_readiness_progress(this.handle);
  }
  get total() {
    return this.m._rl_readiness_total(this.handle);
  }
  result() {
    return json(this.m, this.m._rl_readiness_result(this.handle));
  }
  toHeader() {
    this.m._rl_readiness_to_header(this.trainer.handle, this.handle);
  }
  destroy() {
    if (this.handle) this.m._rl_readiness_destroy(this.handle);
    this.handle = 0;
  }
}
