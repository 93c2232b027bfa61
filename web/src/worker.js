// The trainer's Web Worker (a module worker): owns the WebAssembly module and the one
// training session, trains in chunks of ~25 ms and answers the page between chunks.
// Nothing here touches the DOM; the page's thread never runs the trainer.
import { ChunkSizer, RateMeter } from './chunking.js';
import { LiveClock } from './live-clock.js';
import { errorText, event, replyError, replyOk, transferables, validateCommand } from './protocol.js';
import { moduleNames, trainerThreads } from './module-choice.js';
import { canResume } from './run-control.js';
import { EvaluationJob, FlightCheckJob, moduleConstants, ReadinessJob, WasmTrainer } from './wasm-api.js';

const DEFAULT_EVALUATION = { episodes: 32, seed: 12345 }; // every evaluation_interval steps (the module's)
const PROGRESS_INTERVAL_MS = 100;

let module = null; // the Emscripten module
let moduleName = null; // which of them (module-choice.js)
let broken = null; // why the module can no longer be used (a WebAssembly trap)
let session = null; // WasmTrainer
let state = 'idle';
let evaluation = null; // {interval, episodes, seed, untilFlying} of the current run
let job = null; // {job: EvaluationJob, step}
let check = null; // {job: FlightCheckJob, step}: the full flight check after a curve that passed the screen
let readiness = null; // ReadinessJob: the readiness suite flying after the run ended
let live = null; // {clock: LiveClock, timer}: the live flight, flown by the real time between turns
let elapsedMs = 0; // training time, pauses excluded
// Of elapsedMs, the slices spent on each kind of work (stats; the benchmark reports them).
let sliceMs = { training: 0, evaluations: 0, checks: 0 };
let sliceStart = 0;
let lastProgress = 0;
let looping = false;
const trainSizer = new ChunkSizer({ targetMs: 25 });
const evalSizer = new ChunkSizer({ targetMs: 15, initial: 20, min: 1, max: 500 });
const rate = new RateMeter(2000);
const flopRate = new RateMeter(2000);  // the same window, for the achieved GFLOP/s

function post(message) {
  const keep = module ? [module.HEAPU8.buffer] : [];
  self.postMessage(message, transferables(message, keep));
}

function setState(next) {
  state = next;
  post(event('state', { state, step: session ? session.step : 0, total: session ? session.totalSteps : 0 }));
}

// A fresh module's first session grows its memory to hold the replay buffer and touches
// it (a quarter of a second, measured in the page); one made and dropped while the page
// loads leaves Start's own session a few milliseconds. One that cannot be made here is
// no reason to refuse the module: Start says why in words if it fails there too.
function warmUp(m) {
  try {
    WasmTrainer.create(m, {}).destroy();
  } catch (e) {
    if (isTrap(e)) throw e;
  }
}

// The page's URL parameters for the worker (main.js passes threads and simd on).
const params = new URL(self.location.href).searchParams;

async function loadModule() {
  const names = moduleNames({
    isolated: self.crossOriginIsolated === true,
    threads: params.get('threads'),
    simd: params.get('simd'),
  });
  let lastError = null;
  for (const name of names) {
    try {
      const url = new URL(`./wasm/${name}.mjs`, import.meta.url).href;
      const { default: create } = await import(url);
      const m = await create({
        print: (text) => console.log(text),
        printErr: (text) => console.warn(text),
      });
      moduleName = name;
      warmUp(m);
      return m;
    } catch (e) {
      lastError = e;
    }
  }
  throw new Error(`the WebAssembly trainer could not be loaded: ${errorText(lastError)}`);
}

// A trap or abort leaves the module in an unknown state: say so and start over on Reset.
function fatal(error) {
  broken = errorText(error);
  session = null;
  job = null;
  state = 'idle';
  post(event('error', { message: `The trainer stopped: ${broken}. Press Reset to start again.` }));
  setState('idle');
}

function isTrap(error) {
  return error instanceof WebAssembly.RuntimeError || /Aborted\(/.test(errorText(error));
}

function evaluationEvent(step, r) {
  return event('evaluation', {
    step,
    lengthMean: r.episode_length_mean,
    lengthStd: r.episode_length_std,
    returnMean: r.return_mean,
    returnStd: r.return_std,
    episodes: r.episodes,
    elapsed: elapsedMs / 1000,
  });
}

function progressEvent() {
  return event('progress', {
    step: session.step,
    total: session.totalSteps,
    stepsPerSecond: rate.rate(),
    gflopsPerSecond: flopRate.rate() * 1e-9,
    elapsed: elapsedMs / 1000,
    memoryBytes: session.memoryBytes(),
  });
}

// A run started from the page trains until it flies unless told otherwise; a loaded
// checkpoint continues to its budget.
function defaultEvaluation() {
  return { ...DEFAULT_EVALUATION, interval: moduleConstants(module).evaluation_interval, untilFlying: true };
}

function setSchedule(untilFlying) {
  session.setSchedule({ interval: evaluation.interval, untilFlying });
}

// How the page reads a flight's frames: seconds per frame and values per frame.
function flightLayout() {
  const c = moduleConstants(module);
  return { dt: c.dt, frameValues: c.frame_values };
}

function startEvaluation() {
  job = { job: new EvaluationJob(session, evaluation.episodes, evaluation.seed), step: session.step };
}

function checkEvent(step, r) {
  return event('flight-check', {
    step,
    flies: r.flies,
    lengthMean: r.episode_length_mean ?? null,
    hoverSurvival: r.hover_survival ?? null,
    hoverErrorXy: r.hover_position_error_xy_m ?? null,
    screen: r.screen
      ? { flights: r.screen.hover_episodes, survival: r.screen.hover_survival, errorXy: r.screen.hover_position_error_xy_m ?? null }
      : null,
    elapsed: elapsedMs / 1000,
  });
}

// What the page keeps of a run that has just finished (its run list, run-list.js), sent
// with the event so that no later command can take the session first: the configuration,
// the header as exported now and the checkpoint that flies it again. One the module
// cannot make (memory) leaves the run listed without it, saying why.
function runRecord() {
  const record = { config: session.config(), keptStep: session.keptStep, header: null, checkpoint: null };
  try {
    record.header = session.exportHeader();
    record.checkpoint = session.checkpoint();
  } catch (e) {
    if (isTrap(e)) throw e;
    record.keepError = errorText(e);
  }
  return record;
}

// One slice of work: a piece of the pending flight check or evaluation, or a chunk of training.
function slice() {
  const t0 = performance.now();
  const kind = check ? 'checks' : job ? 'evaluations' : 'training';
  if (check) {
    const n = evalSizer.next();
    const done = check.job.advance(n);
    evalSizer.record(n, performance.now() - t0);
    if (done) {
      check.job.record((elapsedMs + performance.now() - t0) / 1000);
      post(checkEvent(check.step, check.job.result()));
      check.job.destroy();
      check = null;
    }
  } else if (job) {
    const n = evalSizer.next();
    const done = job.job.advance(n);
    evalSizer.record(n, performance.now() - t0);
    if (done) {
      post(evaluationEvent(job.step, job.job.result()));
      if (session.evaluated(job.job)) check = { job: new FlightCheckJob(session), step: job.step };
      job.job.destroy();
      job = null;
    }
  } else if (!session.finished) {
    // The core stops at the next evaluation and says when one is due.
    const before = session.step;
    const due = session.train(Math.max(1, trainSizer.next()));
    trainSizer.record(session.step - before, performance.now() - t0);
    if (due) startEvaluation();
  }
  const now = performance.now();
  elapsedMs += now - t0;
  sliceMs[kind] += now - t0;
  rate.add(elapsedMs, session.step);
  flopRate.add(elapsedMs, session.flops);
  if (now - lastProgress >= PROGRESS_INTERVAL_MS) {
    lastProgress = now;
    post(progressEvent());
  }
  if (session.finished && !job && !check) {
    post(progressEvent());
    // Made before the state changes, so the page gets `finished` right after it.
    const record = runRecord();
    setState('finished');
    post(event('finished', {
      step: session.step,
      total: session.totalSteps,
      elapsed: elapsedMs / 1000,
      untilFlying: evaluation.untilFlying,
      flight: session.flight(),
      ...record,
    }));
  }
}

// Yields to the worker's message queue without setTimeout's clamping.
const channel = new MessageChannel();
let resumeLoop = null;
channel.port1.onmessage = () => resumeLoop && resumeLoop();
const yieldToMessages = () =>
  new Promise((resolve) => {
    resumeLoop = resolve;
    channel.port2.postMessage(0);
  });

// One turn of the message queue on a channel of its own (the training loop keeps its own).
const yieldTurn = () =>
  new Promise((resolve) => {
    const c = new MessageChannel();
    c.port1.onmessage = () => {
      c.port1.close();
      resolve();
    };
    c.port2.postMessage(0);
  });

async function loop() {
  if (looping) return;
  looping = true;
  try {
    while (state === 'running' && session) {
      try {
        slice();
        liveTick();
      } catch (e) {
        if (isTrap(e)) fatal(e);
        else {
          post(event('error', { message: `Training failed: ${errorText(e)}` }));
          setState('paused');
        }
      }
      await yieldToMessages();
    }
  } finally {
    looping = false;
  }
}

const LIVE_POST_MS = 20; // frames to the page at most 50 times a second: it draws at 40

// The live flight flies the real time since its last turn: between training chunks while
// the run trains, on a timer otherwise. A turn that flew posts the drones' frame, unless
// one went less than LIVE_POST_MS ago (the page would draw only one of the two).
function liveTick() {
  if (!live || !session) return;
  const now = performance.now();
  const steps = live.clock.steps(now);
  if (steps === 0) return;
  session.advanceLive(steps);
  if (now - live.posted < LIVE_POST_MS) return;
  live.posted = now;
  post(event('live-frame', { frame: session.liveFrame() }));
}

function stopLive() {
  if (!live) return;
  clearInterval(live.timer);
  live = null;
  if (session) session.stopLive();
}

function liveTimerTick() {
  if (looping) return; // the training loop flies it
  try {
    liveTick();
  } catch (e) {
    stopLive();
    if (isTrap(e)) fatal(e);
    else post(event('error', { message: `The live flight stopped: ${errorText(e)}` }));
  }
}

function requireLive() {
  if (!live) throw new Error('no live flight: press Fly live first');
  return requireSession();
}

const isVector = (v) => Array.isArray(v) && v.length === 3 && v.every((x) => typeof x === 'number' && Number.isFinite(x));

function destroySession() {
  stopLive();
  if (readiness) readiness.destroy();
  readiness = null;
  if (job) job.job.destroy();
  job = null;
  if (check) check.job.destroy();
  check = null;
  if (session) session.destroy();
  session = null;
  elapsedMs = 0;
  sliceMs = { training: 0, evaluations: 0, checks: 0 };
  rate.reset();
  flopRate.reset();
}

function requireSession() {
  if (!session) throw new Error('no training run: press Start training or load a checkpoint first');
  return session;
}

async function ensureModule() {
  if (broken) {
    module = await loadModule();
    broken = null;
  }
  return module;
}

const handlers = {
  async start(m) {
    await ensureModule();
    destroySession();
    evaluation = { ...defaultEvaluation(), ...(m.evaluation || {}) };
    try {
      const threads = trainerThreads(params.get('threads'));
      session = WasmTrainer.create(module, threads === null ? m.config : { ...m.config, threads });
    } catch (e) {
      setState('idle');
      throw new Error(`Bad settings: ${errorText(e)}`);
    }
    setSchedule(evaluation.untilFlying);
    rate.add(0, 0);
    flopRate.add(0, 0);
    setState('running');
    loop();
  },
  pause() {
    if (state === 'running') setState('paused');
  },
  resume() {
    if (canResume({ state, hasSession: !!session, finished: !!session?.finished, evaluationPending: job !== null || check !== null })) {
      setState('running');
      loop();
    }
  },
  async reset() {
    destroySession();
    await ensureModule();
    setState('idle');
  },
  rollout(m) {
    const s = requireSession();
    if (m.drones < 1 || m.drones > 64 || m.steps < 1 || m.steps > 5000) throw new Error('rollout: 1-64 drones, 1-5000 steps');
    const r = m.starts ? s.rollout(Float32Array.from(m.starts), m.steps, m.seed) : s.rolloutSampled(m.drones, m.steps, m.seed);
    return { ...r, step: s.step, ...flightLayout() };
  },
  'figure-eight'(m) {
    const s = requireSession();
    return { ...s.figureEight({ period: m.period, scale: m.scale, cycles: m.cycles, seed: 1 }), step: s.step, ...flightLayout() };
  },
  async 'check-model'(m) {
    await ensureModule();
    return { model: WasmTrainer.checkModel(module, m.model) };
  },
  // The flight readiness suite on the kept policy, one condition per turn of the message
  // queue (a new run or a reset in between ends it); its table goes into the header.
  async readiness(m) {
    const s = requireSession();
    if (readiness) throw new Error('the readiness suite is already flying');
    const mine = new ReadinessJob(s, m.suite || '');
    readiness = mine;
    try {
      while (!mine.advance()) {
        post(event('readiness-progress', { done: mine.done, total: mine.total }));
        await yieldTurn();
        if (readiness !== mine) throw new Error('the run was replaced before its readiness suite ended');
      }
      post(event('readiness-progress', { done: mine.done, total: mine.total }));
      mine.toHeader();
      // The header with the table, for the run list to download again.
      return { report: mine.result(), step: s.keptStep, header: s.exportHeader() };
    } finally {
      if (readiness === mine) {
        mine.destroy();
        readiness = null;
      }
    }
  },
  'export-header'() {
    const s = requireSession();
    return { text: s.exportHeader(), step: s.keptStep, seed: s.config().seed, airframe: s.config().model.name };
  },
  'save-checkpoint'() {
    const s = requireSession();
    const bytes = s.checkpoint();
    return { bytes, step: s.step, seed: s.config().seed };
  },
  async 'load-checkpoint'(m) {
    await ensureModule();
    const bytes = m.bytes instanceof Uint8Array ? m.bytes : new Uint8Array(m.bytes);
    // Keep the current run until the file has proven good.
    let loaded;
    try {
      loaded = WasmTrainer.fromCheckpoint(module, bytes);
    } catch (e) {
      throw new Error(`Could not load the checkpoint: ${errorText(e)}`);
    }
    destroySession();
    session = loaded;
    job = null;
    evaluation = { ...(evaluation || defaultEvaluation()), untilFlying: false };
    setSchedule(false);
    setState(session.finished ? 'finished' : 'paused');
    return { step: session.step, total: session.totalSteps, config: session.config() };
  },
  // The kernels beside the module's own peak, measured where the page trains; refused
  // while training, which it would slow and be slowed by.
  async 'bench-gemm'(m) {
    await ensureModule();
    if (state === 'running') throw new Error('bench gemm: pause or finish the training first');
    return WasmTrainer.benchGemm(module, m.repeats);
  },
  'live-start'(m) {
    const s = requireSession();
    const { max_drones: most, max_spacing: widest } = moduleConstants(module).live;
    if (!Number.isInteger(m.drones) || m.drones < 1 || m.drones > most) throw new Error(`Drones must be a whole number from 1 to ${most}`);
    if (!(m.spacing >= 0 && m.spacing <= widest)) throw new Error(`Spacing must be 0 to ${widest} m`);
    stopLive();
    // Noise seeds 1 to N, the numbers `rotorlab track` gives its flights.
    s.startLive(m.drones, m.spacing, 1);
    live = { clock: new LiveClock(moduleConstants(module).dt), timer: setInterval(liveTimerTick, 10), posted: 0 };
    const frame = s.liveFrame();
    post(event('live-frame', { frame }));
    return { drones: m.drones, spacing: m.spacing, step: s.step };
  },
  'live-stop'() {
    stopLive();
  },
  'live-setpoint'(m) {
    const s = requireLive();
    if (!isVector(m.position)) throw new Error('the setpoint must be three finite numbers (m)');
    s.setLiveSetpoint(m.position);
  },
  'live-push'(m) {
    const s = requireLive();
    if (!Number.isInteger(m.drone)) throw new Error('a push needs a drone number');
    if (!isVector(m.velocity) || !isVector(m.spin)) throw new Error('a push is a velocity and a spin of three finite numbers each');
    s.pushLive(m.drone, m.velocity, m.spin, m.seconds);
    return { drone: m.drone };
  },
  'live-log'() {
    const s = requireLive();
    const values = s.liveLog();
    const frame = s.liveFrame();
    const drones = frame[7];
    return { values, drones, rowValues: moduleConstants(module).live.log_row_values, seeds: Array.from({ length: drones }, (_, i) => i + 1), seed: s.config().seed, step: s.step };
  },
  stats() {
    return {
      memoryBytes: module ? module.HEAPU8.length : 0,
      threads: module ? WasmTrainer.threads(module) : false,
      state,
      step: session ? session.step : 0,
      timing: session ? session.timing() : null,
      elapsed: elapsedMs / 1000,
      sliceSeconds: Object.fromEntries(Object.entries(sliceMs).map(([k, v]) => [k, v / 1000])),
    };
  },
};

async function handle(message) {
  let m;
  try {
    m = validateCommand(message);
  } catch (e) {
    post(event('error', { message: `The page sent a bad message: ${errorText(e)}` }));
    return;
  }
  try {
    if (!module && m.type !== 'reset') throw new Error(broken || 'the trainer is still loading');
    const result = await handlers[m.type](m);
    if ('id' in m) post(replyOk(m.id, result ?? null));
  } catch (e) {
    if (isTrap(e)) fatal(e);
    if ('id' in m) post(replyError(m.id, e));
    else post(event('error', { message: errorText(e) }));
  }
}

// Messages that arrive while the module loads wait for it.
const ready = loadModule().then(
  (m) => {
    module = m;
    post(event('ready', { threads: WasmTrainer.threads(m), module: moduleName, constants: moduleConstants(m) }));
    setState('idle');
  },
  (e) => {
    broken = errorText(e);
    post(event('error', { message: broken }));
  },
);

self.onmessage = (e) => {
  ready.then(() => handle(e.data));
};
