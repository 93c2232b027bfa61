// The page: wires the trainer worker, the 3D view, the learning curves and the controls.
// The trainer runs only in the worker; this thread draws and reacts.
import { LearningCurves } from './charts.js';
import { meshScale, parseAirframeFile } from './airframe.js';
import {
  applyState,
  buildAblationInputs,
  buildAirframeChoice,
  buildAlgorithmChoice,
  buildRecipeChoice,
  chosenAirframe,
  readSettings,
  resetSettings,
  restoreAirframe,
  setCustomAirframe,
  setStatus,
  showAirframe,
  showError,
  wantsAirframeFile,
  writeSettings,
} from './controls.js';
import { checkHeader, CHECKPOINT_TYPE, HEADER_TYPE, readFileBytes, saveFile } from './download.js';
import { checkText, finishedText } from './flight-status.js';
import { errorText } from './protocol.js';
import { moduleDescription, trainerThreads } from './module-choice.js';
import { readinessVerdict, renderReadiness } from './readiness-table.js';
import { RunList } from './run-list.js';
import { renderRunList } from './run-list-view.js';
import { LiveView } from './live-view.js';
import { FlightScene } from './scene.js';
import { ALGORITHMS, RECIPES, checkpointFileName, configLabels, defaultSettings, headerFileName, trainingConfig } from './settings.js';
import { eta, formatBytes, formatDuration, formatGflops, formatRate, formatSteps } from './stats.js';
import { TrainerClient } from './trainer-client.js';

const $ = (id) => document.getElementById(id);

const page = {
  ready: false,
  constants: null, // the trainer module's (rl_constants): dt, episode_steps, default_total_steps, ...
  defaults: null, // defaultSettings(constants)
  state: 'idle',
  hasRun: false,
  step: 0,
  total: 0,
  evaluations: [],
  checks: [], // flight checks of this run (flight-check events)
  errors: [],
  rolloutSeed: 1000,
  rolloutPending: false,
  trackingPending: false,
  runId: null, // the run list's number of the run the worker's session is (null: none listed)
  readinessRun: null, // the run whose readiness suite is flying
  starts: 0, // Start and Reset presses: a reply that arrives after one is stale
};
const runs = new RunList();

buildAblationInputs($('ablations'));
// A recipe brings its stop rule (settings.js RECIPES' run), the others the page's defaults.
buildRecipeChoice($('setting-recipe'), (recipe) => {
  if (!page.defaults) return; // before the module is ready: its arrival resets the form anyway
  const run = recipe.run ?? { totalSteps: page.defaults.totalSteps, untilFlying: true };
  $('setting-total-steps').value = String(run.totalSteps);
  $('setting-until-flying').checked = run.untilFlying;
});
buildAlgorithmChoice($('setting-algorithm'));
const query = new URLSearchParams(location.search);
// A number from the address (?scale=0.5, ?maxfps=0); one out of range (below `min`, or
// empty, or not a number) is left out, with a word in the console, and the view keeps
// its default.
const queryNumber = (name, min) => {
  if (!query.has(name)) return undefined;
  const text = query.get(name).trim();
  const v = Number(text);
  if (text !== '' && Number.isFinite(v) && v >= min) return v;
  console.warn(`?${name}=${query.get(name)} is not a number >= ${min}; ignored`);
  return undefined;
};
const scene = new FlightScene($('scene'), {
  antialias: query.has('aa') ? query.get('aa') === '1' : undefined,
  pixelRatio: queryNumber('scale', 0.1),
  maxFps: queryNumber('maxfps', 0),
});
const curves = new LearningCurves($('chart-length'), $('chart-return'));

const workerUrl = new URL('./worker.js', import.meta.url);
for (const name of ['threads', 'simd']) if (query.has(name)) workerUrl.searchParams.set(name, query.get(name));
const client = new TrainerClient(new Worker(workerUrl, { type: 'module' }));

const live = new LiveView({ client, scene, hasRun: () => page.hasRun, fail: (text) => fail(text) });

function refreshControls() {
  applyState(page.state, { hasRun: page.hasRun, ready: page.ready });
}

function fail(text) {
  page.errors.push(text);
  showError(text);
}

const STATUS = {
  idle: () => (page.ready ? 'Ready: choose the settings and press Start training' : 'Loading the trainer…'),
  running: () => `Training (${page.recipeLabel})…`,
  paused: () => `Paused at step ${page.step.toLocaleString('en-US')}: press Resume to continue`,
  finished: () => `Training finished: ${page.step.toLocaleString('en-US')} steps`,
};

client.on('ready', (m) => {
  page.ready = true;
  page.threads = m.threads;
  page.module = m.module;
  $('stat-module').textContent = moduleDescription(m.module, trainerThreads(query.get('threads')));
  page.constants = m.constants;
  live.setConstants(m.constants);
  page.defaults = defaultSettings(m.constants);
  buildAirframeChoice($('setting-airframe'), m.constants.model_presets);
  resetSettings(page.defaults);
  $('setting-until-flying').checked = true;
  drawAirframe();
  $('setting-eval-interval').value = String(m.constants.evaluation_interval);
  curves.setTotal(page.defaults.totalSteps);
  curves.setEpisodeSteps(m.constants.episode_steps);
  setStatus(STATUS.idle());
  refreshControls();
});

client.on('state', (m) => {
  page.state = m.state;
  page.step = m.step;
  page.total = m.total || page.total;
  setStatus(STATUS[m.state]());
  refreshControls();
  if (m.state === 'running' && !scene.flight) requestFlights();
});

client.on('progress', (m) => {
  page.step = m.step;
  page.total = m.total;
  page.lastProgress = m;
  $('stat-steps').textContent = formatSteps(m.step, m.total);
  $('stat-rate').textContent = formatRate(m.stepsPerSecond);
  $('stat-gflops').textContent = formatGflops(m.gflopsPerSecond);
  $('stat-elapsed').textContent = formatDuration(m.elapsed);
  $('stat-eta').textContent = page.state === 'running' ? formatDuration(eta(m.step, m.total, m.stepsPerSecond)) : '–';
  $('stat-memory').textContent = formatBytes(m.memoryBytes);
  $('progress').value = m.total ? m.step / m.total : 0;
});

client.on('evaluation', (m) => {
  page.evaluations.push(m);
  curves.add(m);
  $('stat-eval').textContent = `length ${m.lengthMean.toFixed(0)} / ${page.constants.episode_steps}, return ${m.returnMean.toFixed(0)} (step ${formatSteps(m.step)})`;
});

client.on('flight-check', (m) => {
  page.checks.push(m);
  $('stat-check').textContent = checkText(m);
});

client.on('finished', (m) => {
  const { config, keptStep, header, checkpoint, keepError, ...finished } = m;
  page.finishedAt = finished;
  $('stat-eta').textContent = '0 s';
  setStatus(finishedText(m));
  refreshControls();
  keepRun({ config, keptStep, header, checkpoint, keepError, finished, evaluations: page.evaluations });
  page.readiness = null;
  $('readiness-table').replaceChildren();
  flyReadiness();
});

// The run list: every finished run stays in it (run-list.js says how many), whatever the
// page does next; a record it refuses is said in words and the page goes on.
function keepRun(record) {
  try {
    page.runId = runs.add(record, page.constants).id;
  } catch (e) {
    page.runId = null;
    fail(`This run could not be listed: ${errorText(e)}`);
  }
  drawRuns();
}

function drawRuns() {
  renderRunList($('runs'), runs, { overlay: overlayRun, refly: reflyRun, download: downloadRun });
  curves.setOverlays(runs.overlays());
}

function overlayRun(id, on) {
  runs.setOverlay(id, on);
  curves.setOverlays(runs.overlays());
}

// The header as the run last had it (with its readiness table), under the name it had.
function downloadRun(id) {
  try {
    const h = runs.headerDownload(id);
    saveFile(h.name, checkHeader(h.text), HEADER_TYPE);
    page.lastDownload = h.name;
  } catch (e) {
    fail(`Could not download the header of run ${id}: ${errorText(e)}`);
  }
}

// A listed run's checkpoint becomes the worker's session again: its policy flies the
// drones (however the scene flies them) and its curve is the live one. Refused in words
// while a run trains or its readiness suite flies (run-list.js reflyRefusal).
async function reflyRun(id) {
  const refusal = runs.reflyRefusal(id, { state: page.state, readinessFlying: page.readinessRun !== null });
  if (refusal) {
    fail(refusal);
    return;
  }
  showError('');
  const run = runs.get(id);
  const starts = page.starts;
  try {
    // Copied to the worker, not moved: the list keeps the bytes for the next time.
    const r = await client.request('load-checkpoint', { bytes: run.checkpoint });
    if (page.starts !== starts) return; // Start or Reset was pressed meanwhile
    adoptRun(r, run.evaluations);
    page.finishedAt = { step: r.step, total: r.total, reflown: id };
    if (run.readiness) {
      renderReadiness($('readiness-table'), run.readiness);
      $('readiness-verdict').textContent = readinessVerdict(run.readiness);
      $('readiness').hidden = false;
    }
    setStatus(`Re-flying run ${id} (${run.algorithm}, ${run.airframe}, seed ${run.seed}): its policy flies the drones again`);
  } catch (e) {
    fail(`Could not re-fly run ${id}: ${errorText(e)}`);
  }
}

// Once a run has ended: the readiness suite in the worker, its progress, then its table.
// `suite` ({name, text}): a user's own file instead of the shipped one; one the core refuses
// is answered in words and the table already shown stays.
async function flyReadiness(suite = null) {
  const run = page.finishedAt;
  const listed = page.runId;
  page.readinessRun = run;
  const before = $('readiness-verdict').textContent;
  $('readiness').hidden = false;
  $('readiness-progress').hidden = false;
  $('readiness-progress').value = 0;
  $('readiness-verdict').textContent = suite ? `Flying the conditions of ${suite.name}…` : 'Flying the readiness suite…';
  try {
    const r = await client.request('readiness', suite ? { suite: suite.text } : {});
    if (page.finishedAt !== run) return; // a newer run took the page meanwhile
    page.readiness = r.report;
    renderReadiness($('readiness-table'), r.report);
    $('readiness-verdict').textContent = readinessVerdict(r.report);
    if (listed !== null && listed === page.runId) runs.setReadiness(listed, r.header, r.report);
  } catch (e) {
    if (page.finishedAt !== run) return;
    $('readiness-verdict').textContent = before;
    if (suite) fail(`The readiness file was refused: ${errorText(e)}`);
    else $('readiness-verdict').textContent = `The readiness suite could not fly: ${errorText(e)}`;
  } finally {
    if (page.readinessRun === run) page.readinessRun = null;
    if (page.finishedAt === run) $('readiness-progress').hidden = true;
  }
}

$('readiness-file-button').addEventListener('click', () => $('readiness-file').click());
$('readiness-file').addEventListener('change', async (e) => {
  const file = e.target.files[0];
  e.target.value = '';
  if (!file || !page.finishedAt) return;
  const text = await file.text();
  try {
    JSON.parse(text);
  } catch {
    fail(`The readiness file was refused: ${file.name} is not JSON`);
    return;
  }
  showError('');
  flyReadiness({ name: file.name, text });
});

client.on('readiness-progress', (m) => {
  $('readiness-progress').value = m.total ? m.done / m.total : 0;
});

client.on('error', (m) => fail(m.message));

async function requestFlights() {
  if (!page.hasRun || page.rolloutPending || scene.mode !== 'hover') return;
  page.rolloutPending = true;
  try {
    const drones = Number($('drone-count').value);
    // One episode's length of flight from each start.
    const flight = await client.request('rollout', { drones, steps: page.constants.episode_steps, seed: page.rolloutSeed++ });
    scene.showFlights(flight);
  } catch (e) {
    if (page.hasRun) fail(`Could not fly the policy: ${errorText(e)}`);
  } finally {
    page.rolloutPending = false;
  }
}
scene.needNext = requestFlights;

function evaluationInterval() {
  const v = Number($('setting-eval-interval').value);
  if (!Number.isInteger(v) || v < 500 || v > 1000000) throw new RangeError('Evaluate every must be a whole number of steps from 500 to 1000000');
  return v;
}

$('start').addEventListener('click', () => {
  showError('');
  let settings;
  let interval;
  try {
    settings = readSettings(page.defaults);
    interval = evaluationInterval();
  } catch (e) {
    fail(`Bad settings: ${errorText(e)}`);
    return;
  }
  page.starts += 1;
  page.runId = null;
  page.evaluations = [];
  page.checks = [];
  $('stat-check').textContent = '–';
  page.finishedAt = null;
  page.readiness = null;
  $('readiness').hidden = true;
  page.hasRun = true;
  page.seed = settings.seed;
  const airframe = typeof settings.airframe === 'string' ? settings.airframe : settings.airframe.name;
  const algorithmLabel = ALGORITHMS.find((a) => a.key === settings.algorithm).label;
  page.recipeLabel = `${RECIPES.find((r) => r.key === settings.recipe).label}, ${algorithmLabel}, ${airframe}`;
  curves.setTotal(settings.totalSteps);
  curves.clear();
  live.forget();
  scene.reset();
  $('tracking-result').textContent = '';
  $('show-hover').hidden = true;
  $('stat-eval').textContent = '–';
  client.send('start', {
    config: trainingConfig(settings, page.constants),
    evaluation: { interval, untilFlying: $('setting-until-flying').checked },
  });
});

$('pause').addEventListener('click', () => {
  client.send(page.state === 'paused' ? 'resume' : 'pause');
});

$('reset').addEventListener('click', () => {
  showError('');
  page.starts += 1;
  page.runId = null;
  page.hasRun = false;
  page.finishedAt = null;
  page.readiness = null;
  $('readiness').hidden = true;
  page.evaluations = [];
  page.checks = [];
  $('stat-check').textContent = '–';
  page.finishedAt = null;
  curves.clear();
  live.forget();
  scene.reset();
  resetSettings(page.defaults);
  $('setting-until-flying').checked = true;
  airframeKey = page.defaults.airframe;
  drawAirframe();
  for (const id of ['stat-steps', 'stat-rate', 'stat-gflops', 'stat-elapsed', 'stat-eta', 'stat-eval', 'stat-memory']) $(id).textContent = '–';
  $('progress').value = 0;
  $('tracking-result').textContent = '';
  $('show-hover').hidden = true;
  client.send('reset');
});

$('download-header').addEventListener('click', async () => {
  try {
    const r = await client.request('export-header');
    const name = headerFileName(r.airframe, r.seed, r.step);
    saveFile(name, checkHeader(r.text), HEADER_TYPE);
    page.lastDownload = name;
  } catch (e) {
    fail(`Could not export the policy header: ${errorText(e)}`);
  }
});

$('save-checkpoint').addEventListener('click', async () => {
  try {
    const r = await client.request('save-checkpoint');
    saveFile(checkpointFileName(r.seed, r.step), r.bytes, CHECKPOINT_TYPE);
  } catch (e) {
    fail(`Could not save a checkpoint: ${errorText(e)}`);
  }
});

// The airframe: the 3D model at its size; a file is checked by the core before it is offered.
function drawAirframe() {
  const model = chosenAirframe();
  if (model) scene.setAirframeScale(meshScale(model));
}

let airframeKey = 'crazyflie'; // the picker's last real choice
$('setting-airframe').addEventListener('change', () => {
  if (wantsAirframeFile()) {
    restoreAirframe(airframeKey);
    $('airframe-file').click();
    return;
  }
  airframeKey = $('setting-airframe').value;
  showAirframe();
  drawAirframe();
});
// A file input's chosen file goes to `handle` (the input is cleared, so the same file can
// be chosen again).
function onFileChosen(id, handle) {
  $(id).addEventListener('change', (event) => {
    const input = event.target;
    const file = input.files && input.files[0];
    input.value = '';
    if (!file) return;
    showError('');
    handle(file);
  });
}

onFileChosen('airframe-file', async (file) => {
  try {
    const model = parseAirframeFile(await file.text(), file.name);
    const r = await client.request('check-model', { model });
    setCustomAirframe(r.model);
    airframeKey = $('setting-airframe').value;
    drawAirframe();
    setStatus(`Airframe ${r.model.name} from ${file.name}`);
  } catch (e) {
    fail(`The airframe file was refused: ${errorText(e)}`);
  }
});

// The worker's session is now a loaded one (a checkpoint file, or a listed run flown
// again, whose curve is `evaluations`): the form, labels, progress and drones follow it.
function adoptRun(r, evaluations = []) {
  writeSettings(r.config, page.constants);
  airframeKey = $('setting-airframe').value;
  drawAirframe();
  const l = configLabels(r.config, page.constants);
  page.recipeLabel = `${l.recipe}, ${l.algorithm}, ${l.airframe}`;
  page.hasRun = true;
  page.runId = null;
  page.seed = r.config.seed;
  page.step = r.step;
  page.evaluations = [...evaluations];
  page.checks = [];
  $('stat-check').textContent = '–';
  page.finishedAt = null;
  page.readiness = null;
  $('readiness').hidden = true;
  curves.setTotal(r.total);
  curves.show(evaluations);
  live.forget(); // the session it flew is replaced
  scene.reset();
  $('stat-steps').textContent = formatSteps(r.step, r.total);
  $('progress').value = r.step / r.total;
  refreshControls();
  requestFlights();
}

$('load-checkpoint').addEventListener('click', () => $('checkpoint-file').click());
onFileChosen('checkpoint-file', async (file) => {
  try {
    const bytes = await readFileBytes(file);
    setStatus(`Loading ${file.name}…`);
    const r = await client.request('load-checkpoint', { bytes }, { transfer: true });
    adoptRun(r);
    setStatus(
      r.step >= r.total
        ? `Loaded ${file.name}: a finished run of ${r.step.toLocaleString('en-US')} steps`
        : `Loaded ${file.name} at step ${r.step.toLocaleString('en-US')}: press Resume to continue`,
    );
  } catch (e) {
    fail(errorText(e).startsWith('Could not load') ? errorText(e) : `Could not load the checkpoint: ${errorText(e)}`);
    setStatus(STATUS[page.state]());
  }
});

$('fly-figure-eight').addEventListener('click', async () => {
  if (page.trackingPending) return;
  page.trackingPending = true;
  $('tracking-result').textContent = 'Flying the figure-eight…';
  try {
    const period = Number($('tracking-period').value);
    const r = await client.request('figure-eight', { period, scale: 1, cycles: 4 });
    live.stop();
    scene.showTracking(r);
    $('show-hover').hidden = false;
    $('tracking-result').textContent = r.crashed
      ? `Lost the figure-eight after ${(r.steps * r.dt).toFixed(1)} s of ${(2 + 4 * period).toFixed(1)} s (T = ${period} s): more than 2 m from the reference`
      : `RMSE ${(r.rmse * 100).toFixed(1)} cm (${(r.rmse_xy * 100).toFixed(1)} cm in xy) over 4 cycles of T = ${period} s`;
  } catch (e) {
    $('tracking-result').textContent = '';
    fail(`Could not fly the figure-eight: ${errorText(e)}`);
  } finally {
    page.trackingPending = false;
  }
});

$('show-hover').addEventListener('click', () => {
  $('show-hover').hidden = true;
  live.stop();
  scene.setMode('hover');
  scene.flight = null;
  requestFlights();
});

$('playback-speed').addEventListener('change', (e) => scene.setSpeed(Number(e.target.value)));
$('drone-count').addEventListener('change', () => {
  if (live.active) live.start();
  else if (scene.mode === 'hover') {
    scene.flight = null;
    requestFlights();
  }
});

// Frame rate readout, twice a second.
setInterval(() => {
  $('stat-fps').textContent = `${scene.fps().toFixed(0)} frames/s`;
}, 500);

// For the browser tests and the benchmark.
window.__rotorlab = { page, scene, curves, client, runs, live, requestFlights, fps: () => scene.fps() };
refreshControls();
drawRuns();
