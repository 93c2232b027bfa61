// The settings form and the buttons: reads the form into settings, enables what makes
// sense in each state, and shows status and errors in words.
import { ABLATIONS, RECIPES, parseSettings, recipeOf } from './settings.js';

const $ = (id) => document.getElementById(id);

// The recipe picker's options, and the line under it that says what the chosen one is.
export function buildRecipeChoice(select) {
  for (const r of RECIPES) select.append(new Option(r.label, r.key));
  select.addEventListener('change', showRecipe);
}

function showRecipe() {
  const r = RECIPES.find((x) => x.key === $('setting-recipe').value);
  $('recipe-about').textContent = r ? `${r.label}: ${r.about}.` : '';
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
  const values = { seed: $('setting-seed').value, recipe: $('setting-recipe').value, totalSteps: $('setting-total-steps').value };
  for (const a of ABLATIONS) {
    const input = $(`setting-${a.key}`);
    values[a.key] = a.kind === 'bool' ? input.checked : input.value;
  }
  return parseSettings(values, defaults);
}

export function writeSettings(config, constants) {
  // From a loaded checkpoint's TrainingConfig.
  $('setting-seed').value = String(config.seed);
  $('setting-recipe').value = recipeOf(config, constants);
  showRecipe();
  $('setting-total-steps').value = String(config.td3.total_steps);
  for (const a of ABLATIONS) {
    const input = $(`setting-${a.key}`);
    if (a.kind === 'bool') input.checked = Boolean(config.mdp[a.key]);
    else input.value = String(config.mdp[a.key]);
  }
}

export function resetSettings(defaults) {
  $('setting-seed').value = String(defaults.seed);
  $('setting-recipe').value = defaults.recipe;
  showRecipe();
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
