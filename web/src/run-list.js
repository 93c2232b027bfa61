// The finished runs of this page session, to compare them (issue 29): what each was, when
// it flew, its final evaluation, its learning curve for the charts, and what it takes to
// fly it again (its checkpoint) or download it again (its header text). Pure: no DOM and
// no worker; main.js feeds it the worker's `finished` events and draws what it returns.
import { configLabels, headerFileName } from './settings.js';
import { formatBytes, formatDuration, formatSteps } from './stats.js';

// Memory. A run's curve and header take about 250 kB; its checkpoint holds the replay
// buffer (about 230 bytes a step on 450 kB: 70 MB for the paper's 300k steps). The list keeps the
// newest MAX_RUNS runs (an older one leaves the list, which counts it in `dropped`) and
// checkpoints up to CHECKPOINT_BUDGET bytes in all: beyond it the oldest runs lose theirs
// first (they stay listed, with curve and header, but cannot be re-flown). The newest run
// keeps its checkpoint whatever its size.
export const MAX_RUNS = 20;
export const CHECKPOINT_BUDGET = 256 * 1024 * 1024;

// Overlay colours, by run number, apart from the live curves' blue and orange.
const PALETTE = ['#27ae60', '#9b51e0', '#eb5757', '#219653', '#56ccf2', '#bb6bd9', '#6d4c41', '#828282'];

const finite = (v) => typeof v === 'number' && Number.isFinite(v);

function need(ok, what) {
  if (!ok) throw new TypeError(`a finished run needs ${what}`);
}

// The evaluation points of a curve, checked and copied (the page's array goes on growing).
function curvePoints(evaluations) {
  need(Array.isArray(evaluations), 'its evaluations (an array)');
  return evaluations.map((e, i) => {
    need(e && ['step', 'lengthMean', 'returnMean'].every((k) => finite(e[k])), `evaluation ${i + 1} with finite step, lengthMean and returnMean`);
    return { step: e.step, lengthMean: e.lengthMean, lengthStd: e.lengthStd, returnMean: e.returnMean, returnStd: e.returnStd };
  });
}

// `record`: {config, finished: {step, elapsed, flight}, evaluations, keptStep, header,
// checkpoint, keepError} (the worker's finished event and the page's evaluations);
// `constants`: the trainer module's. Throws TypeError saying what is missing.
function makeRun(record, constants, id) {
  need(record && typeof record === 'object', 'a record (an object)');
  const { config, finished } = record;
  need(config && typeof config === 'object' && finite(config.seed) && config.model, 'its configuration (seed and model)');
  need(finished && finite(finished.step) && finite(finished.elapsed), 'its final step and training time');
  const flight = finished.flight ?? null;
  need(flight === null || (finite(flight.step) && finite(flight.seconds)), 'a flight record with step and seconds, or none');
  need(record.header === null || typeof record.header === 'string', 'its header text, or null');
  need(record.checkpoint === null || record.checkpoint instanceof Uint8Array, 'its checkpoint bytes, or null');
  need(finite(record.keptStep), "its header's training step");
  const labels = configLabels(config, constants);
  const evaluations = curvePoints(record.evaluations);
  return {
    id,
    ...labels,
    seed: config.seed,
    step: finished.step,
    elapsed: finished.elapsed,
    flight: flight && { step: flight.step, seconds: flight.seconds },
    evaluations,
    evaluation: evaluations.length ? evaluations[evaluations.length - 1] : null,
    episodeSteps: constants.episode_steps,
    header: record.header,
    headerName: headerFileName(labels.airframe, config.seed, record.keptStep),
    checkpoint: record.checkpoint,
    keepError: record.keepError || null, // why the worker could not export its header or checkpoint
    // Why it cannot be re-flown, when it cannot.
    checkpointNote: record.checkpoint ? null : `its checkpoint could not be kept (${record.keepError || 'none was made'})`,
    readiness: null,
    overlay: false,
    color: PALETTE[(id - 1) % PALETTE.length],
  };
}

export class RunList {
  constructor({ maxRuns = MAX_RUNS, checkpointBudget = CHECKPOINT_BUDGET } = {}) {
    if (!(Number.isInteger(maxRuns) && maxRuns >= 1)) throw new RangeError('the run list keeps at least one run');
    this.maxRuns = maxRuns;
    this.checkpointBudget = checkpointBudget;
    this.runs = []; // oldest first
    this.nextId = 1;
    this.dropped = 0; // runs that left the list for newer ones
  }

  // Lists a finished run and returns it; a bad record throws and changes nothing.
  add(record, constants) {
    const run = makeRun(record, constants, this.nextId);
    this.nextId += 1;
    this.runs.push(run);
    while (this.runs.length > this.maxRuns) {
      this.runs.shift();
      this.dropped += 1;
    }
    this.boundCheckpoints();
    return run;
  }

  boundCheckpoints() {
    let bytes = this.checkpointBytes();
    for (const run of this.runs.slice(0, -1)) {
      if (bytes <= this.checkpointBudget) return;
      if (!run.checkpoint) continue;
      bytes -= run.checkpoint.length;
      run.checkpoint = null;
      run.checkpointNote = `its checkpoint was dropped to keep the page's memory bounded (checkpoints of newer runs take the ${formatBytes(this.checkpointBudget)} the list keeps)`;
    }
  }

  checkpointBytes() {
    return this.runs.reduce((sum, r) => sum + (r.checkpoint ? r.checkpoint.length : 0), 0);
  }

  get size() {
    return this.runs.length;
  }

  get(id) {
    const run = this.runs.find((r) => r.id === id);
    if (run) return run;
    const gone = Number.isInteger(id) && id >= 1 && id < this.nextId;
    throw new RangeError(gone ? `run ${id} is no longer listed (the list keeps the last ${this.maxRuns} runs)` : `there is no run ${id}`);
  }

  // Newest first, as the page lists them.
  list() {
    return [...this.runs].reverse();
  }

  // After the run's readiness suite: the header it now downloads carries the table.
  setReadiness(id, header, report) {
    if (typeof header !== 'string') throw new TypeError('a header text is needed');
    const run = this.get(id);
    run.header = header;
    run.readiness = report;
  }

  setOverlay(id, on) {
    this.get(id).overlay = Boolean(on);
  }

  // The overlaid runs' mean curves, oldest first: {id, label, color, length: {x, y}, ret: {x, y}}.
  overlays() {
    return this.runs
      .filter((r) => r.overlay)
      .map((r) => {
        const x = r.evaluations.map((e) => e.step);
        return {
          id: r.id,
          label: `run ${r.id}: ${r.algorithm}, ${r.airframe}, seed ${r.seed}`,
          color: r.color,
          length: { x, y: r.evaluations.map((e) => e.lengthMean) },
          ret: { x, y: r.evaluations.map((e) => e.returnMean) },
        };
      });
  }

  // Why run `id` cannot be re-flown now, in words, or null. Re-flying replaces the
  // worker's session, so it waits for a run in training (running or paused) to end or be
  // reset, and for the readiness suite flying after a run (its table goes into that run's
  // header) to end.
  reflyRefusal(id, { state, readinessFlying = false }) {
    let run;
    try {
      run = this.get(id);
    } catch (e) {
      return `Run ${id} cannot be re-flown: ${e.message}`;
    }
    if (!run.checkpoint) return `Run ${id} cannot be re-flown: ${run.checkpointNote}`;
    if (state === 'running' || state === 'paused') {
      return `Run ${id} was not re-flown: a run is ${state === 'running' ? 'training' : 'paused'} and re-flying would replace it; let it finish or press Reset first`;
    }
    if (readinessFlying) return `Run ${id} was not re-flown: the readiness suite is still flying for the last run; try again once its table is shown`;
    return null;
  }

  // {name, text}: the header as the run last downloaded it, readiness notes and all.
  headerDownload(id) {
    const run = this.get(id);
    if (run.header === null) throw new Error(`run ${id} has no header to download (${run.keepError || 'none was exported'})`);
    return { name: run.headerName, text: run.header };
  }
}

// What the page writes for a run: a title and its results, one line each.
export function runText(run) {
  const flight = run.flight ? `flew at step ${formatSteps(run.flight.step)} after ${formatDuration(run.flight.seconds)}` : 'did not fly';
  const e = run.evaluation;
  const evaluation = e
    ? `final evaluation at step ${formatSteps(e.step)}: length ${e.lengthMean.toFixed(0)} / ${run.episodeSteps}, return ${e.returnMean.toFixed(0)}`
    : 'no evaluation';
  return {
    title: `Run ${run.id}: ${run.recipe}, ${run.algorithm}, ${run.airframe}, seed ${run.seed}`,
    results: `${formatSteps(run.step)} steps in ${formatDuration(run.elapsed)}; ${flight}; ${evaluation}`,
  };
}
