// The settings form and the buttons: reads the form into settings, enables what makes
// sense in each state, and shows status and errors in words.
import { airframeFacts } from './airframe.js';
import { ABLATIONS, ALGORITHMS, RECIPES, algorithmOf, parseSettings, recipeOf } from './settings.js';

const $ = (id) => document.getElementById(id);

// The airframe picker: the presets, then a model from a file (checked by the core first).
const FROM_FILE = 'file';
const CUSTOM = 'custom';
let presets = {};
let customModel = null;

export function buildAirframeChoice(select, modelPresets) {
  presets = modelPresets;
  for (const name of Object.keys(presets)) select.append(new Option(name, name));
  select.append(new Option('From a JSON file…', FROM_FILE));
}

// The model the picker stands for now.
export function chosenAirframe() {
  const key = $('setting-airframe').value;
  return key === CUSTOM ? customModel : presets[key];
}

// A checked model from a file becomes the picker's choice.
export function setCustomAirframe(model) {
  customModel = model;
  const select = $('setting-airframe');
  let option = [...select.options].find((o) => o.value === CUSTOM);
  if (!option) {
    option = new Option('', CUSTOM);
    select.insertBefore(option, select.querySelector(`option[value="${FROM_FILE}"]`));
  }
  option.textContent = `${model.name} (from a file)`;
  select.value = CUSTOM;
  showAirframe();
}

export function wantsAirframeFile() {
  return $('setting-airframe').value === FROM_FILE;
}

// Back to the last real choice (after "From a JSON file…" was picked).
export function restoreAirframe(key) {
  $('setting-airframe').value = key;
}

export function showAirframe() {
  const model = chosenAirframe();
  const list = $('airframe-facts');
  list.replaceChildren();
  if (!model) return;
  for (const [label, value] of airframeFacts(model)) {
    const dt = document.createElement('dt');
    dt.textContent = label;
    const dd = document.createElement('dd');
    dd.textContent = value;
    list.append(dt, dd);
  }
}

function airframeKeyOf(model) {
  const same = Object.keys(presets).find((name) => JSON.stringify(presets[name]) === JSON.stringify(model));
  if (same) return same;
  setCustomAirframe(model);
  return CUSTOM;
}

// The recipe picker's options, and the line under it that says what the chosen one is;
// `onPick(recipe)` when the user picks one (not when a checkpoint's settings are shown).
export function buildRecipeChoice(select, onPick) {
  for (const r of RECIPES) select.append(new Option(r.label, r.key));
  select.addEventListener('change', () => {
    showRecipe();
    onPick(RECIPES.find((x) => x.key === select.value));
  });
}

function showRecipe() {
  const r = RECIPES.find((x) => x.key === $('setting-recipe').value);
  $('recipe-about').textContent = r ? `${r.label}: ${r.about}.` : '';
}

// The algorithm picker, with the line under it that says what the chosen one does.
export function buildAlgorithmChoice(select) {
  for (const a of ALGORITHMS) select.append(new Option(a.label, a.key));
  select.addEventListener('change', showAlgorithm);
  showAlgorithm();
}

function showAlgorithm() {
  const a = ALGORITHMS.find((x) => x.key === $('setting-algorithm').value);
  $('algorithm-about').textContent = a ? `${a.label}: ${a.about}.` : '';
}

export function buildAblationInputs(container) {
  for (const a of ABLATIONS) {
    const label = document.createElement('label');
    label.className = a.kind === 'bool' ? 'switch' : 'number';
    const input = document.createElement('input');
    input.id = `setting-${a.key}`;
    input.name = a.key;
    if (a.kind === 'bool') {
      input.type = 'checkbox';
      input.checked = a.default;
      label.append(input, ` ${a.label}`);
    } else {
      input.type = 'number';
      input.min = String(a.min);
      input.max = String(a.max);
      input.step = '1';
      input.value = String(a.default);
      label.append(`${a.label} `, input);
    }
    container.appendChild(label);
  }
}

// `defaults`: settings.js defaultSettings.
export function readSettings(defaults) {
  const key = $('setting-airframe').value;
  const values = {
    seed: $('setting-seed').value,
    recipe: $('setting-recipe').value,
    algorithm: $('setting-algorithm').value,
    totalSteps: $('setting-total-steps').value,
    airframe: key === CUSTOM ? customModel : key, // a preset by name, a file's model whole
  };
  for (const a of ABLATIONS) {
    const input = $(`setting-${a.key}`);
    values[a.key] = a.kind === 'bool' ? input.checked : input.value;
  }
  return parseSettings(values, defaults);
}

export function writeSettings(config, constants) {
  // From a loaded checkpoint's TrainingConfig.
  $('setting-seed').value = String(config.seed);
  $('setting-airframe').value = airframeKeyOf(config.model);
  showAirframe();
  $('setting-recipe').value = recipeOf(config, constants);
  showRecipe();
  $('setting-algorithm').value = algorithmOf(config);
  showAlgorithm();
  $('setting-total-steps').value = String(config.total_steps);
  for (const a of ABLATIONS) {
    const input = $(`setting-${a.key}`);
    if (a.kind === 'bool') input.checked = Boolean(config.mdp[a.key]);
    else input.value = String(config.mdp[a.key]);
  }
}

export function resetSettings(defaults) {
  $('setting-seed').value = String(defaults.seed);
  $('setting-airframe').value = defaults.airframe;
  showAirframe();
  $('setting-recipe').value = defaults.recipe;
  showRecipe();
  $('setting-algorithm').value = defaults.algorithm;
  showAlgorithm();
  $('setting-total-steps').value = String(defaults.totalSteps);
  for (const a of ABLATIONS) {
    const input = $(`setting-${a.key}`);
    if (a.kind === 'bool') input.checked = a.default;
    else input.value = String(a.default);
  }
}

// Which controls work in which state. `hasRun`: a session exists (trained or loaded).
export function applyState(state, { hasRun, ready }) {
  const running = state === 'running';
  const paused = state === 'paused';
  $('start').disabled = !ready || running;
  const pause = $('pause');
  pause.disabled = !(running || paused);
  pause.textContent = paused ? 'Resume' : 'Pause';
  $('reset').disabled = !ready;
  $('download-header').disabled = !hasRun;
  $('save-checkpoint').disabled = !hasRun;
  $('load-checkpoint').disabled = !ready || running;
  $('fly-figure-eight').disabled = !hasRun || running;
  for (const el of document.querySelectorAll('#settings input, #settings select')) el.disabled = running || paused;
}

export function setStatus(text) {
  $('status').textContent = text;
}

export function showError(text) {
  const box = $('error');
  box.textContent = text;
  box.hidden = !text;
}
