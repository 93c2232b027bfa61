// The run settings the page offers, their defaults and how they become the trainer's
// TrainingConfig JSON (core/rl/training_config.hpp). Pure functions: tested in Jest.

// What a run trains from: the core's defaults (rotorlab's recipe), the paper's training
// configuration (the module's constants.paper_config, configs/paper.json) or the tracking
// recipe (constants.tracking_config, configs/tracking.json). `run`: the stop rule picking
// the recipe sets (the tracking recipe's policies are judged on the figure eight, and its
// harder training episodes end sooner than the hover flight check asks, so it trains a
// fixed budget).
export const RECIPES = Object.freeze([
  {
    key: 'rotorlab',
    label: "rotorlab's recipe",
    about: "the paper's MDP with exploration noise 0.5, a pull towards the setpoint (|p| in the reward), integral action on the position error, episodes that end at 2 m/s and mostly short (0.25 s) training episodes, trained for a real drone: the state up to 2 control steps late and position and velocity up to 5, pushes half again the paper's, learning rates that settle over the last 70 % of the run; it hovers within millimetres and tracks the slow figure eight. stopped once it flies it passed the readiness suite on 9 of 10 seeds, trained the full 300k steps (untick \"Stop once it flies\") on 26 of 30",
    config: null,
  },
  {
    key: 'paper',
    label: "The paper's training configuration",
    about: 'as published: exploration noise 0.1, the squared position cost only',
    config: 'paper_config',
  },
  {
    key: 'tracking',
    label: 'The tracking recipe',
    about: "rotorlab's recipe trained for the fast figure eights: a steady force up to 0.3 of the weight, starts up to 1.5 m/s, no exploration-noise decay; it trains a fixed 1M steps (minutes) instead of stopping once it hovers",
    config: 'tracking_config',
    run: { totalSteps: 1000000, untilFlying: false },
  },
]);

// The training algorithms (core/rl/trainer.hpp's make_trainer). SAC squashes its actions
// with tanh, and the header applies one activation to every layer: its runs use tanh.
export const ALGORITHMS = Object.freeze([
  { key: 'td3', label: 'TD3', about: "the paper's algorithm: a deterministic actor explored with Gaussian noise" },
  { key: 'sac', label: 'SAC', about: 'soft actor-critic: a stochastic tanh-squashed Gaussian actor with a learned temperature; it flies the mean' },
]);

// The ablation switches of the core's MdpConfig, in the order the page lists them.
export const ABLATIONS = Object.freeze([
  { key: 'observation_noise', label: 'Observation noise', default: true, kind: 'bool' },
  { key: 'disturbances', label: 'Disturbances', default: true, kind: 'bool' },
  { key: 'asymmetric_critic', label: 'Asymmetric critic', default: true, kind: 'bool' },
  { key: 'action_history', label: 'Action history (steps)', default: 32, kind: 'int', min: 0, max: 64 },
  { key: 'curriculum', label: 'Curriculum', default: true, kind: 'bool' },
  { key: 'rotor_delay', label: 'Rotor delay', default: true, kind: 'bool' },
]);

// The defaults; the run length is the trainer module's (rl_constants, default_total_steps).
export function defaultSettings(constants) {
  return Object.freeze({
    seed: 1,
    recipe: RECIPES[0].key,
    algorithm: ALGORITHMS[0].key,
    airframe: 'crazyflie',
    totalSteps: constants.default_total_steps,
    ...Object.fromEntries(ABLATIONS.map((a) => [a.key, a.default])),
  });
}

export const LIMITS = Object.freeze({
  seed: { min: 0, max: Number.MAX_SAFE_INTEGER },
  totalSteps: { min: 1000, max: 1000000 }, // the replay buffer holds every step: ~260 MB at 1M
});

function integer(value, name, { min, max }) {
  const text = String(value).trim();
  if (!/^-?\d+$/.test(text)) throw new RangeError(`${name} must be a whole number (got "${value}")`);
  const n = Number(text);
  if (!Number.isSafeInteger(n) || n < min || n > max) throw new RangeError(`${name} must be between ${min} and ${max} (got ${text})`);
  return n;
}

function algorithm(key) {
  if (!ALGORITHMS.some((a) => a.key === key))
    throw new RangeError(`Algorithm must be one of ${ALGORITHMS.map((a) => a.key).join(', ')} (got "${key}")`);
  return key;
}

function recipe(key) {
  if (!RECIPES.some((r) => r.key === key)) throw new RangeError(`Recipe must be one of ${RECIPES.map((r) => r.key).join(', ')} (got "${key}")`);
  return key;
}

// Form values (strings, booleans) -> checked settings, `defaults` (defaultSettings) for
// what is missing. Throws RangeError naming the field. `airframe` is a preset's name or
// a checked model object (a file's).
export function parseSettings(values, defaults) {
  const s = {
    seed: integer(values.seed ?? defaults.seed, 'Seed', LIMITS.seed),
    recipe: recipe(values.recipe ?? defaults.recipe),
    algorithm: algorithm(values.algorithm ?? defaults.algorithm),
    airframe: values.airframe ?? defaults.airframe,
    totalSteps: integer(values.totalSteps ?? defaults.totalSteps, 'Total steps', LIMITS.totalSteps),
  };
  for (const a of ABLATIONS) {
    const v = values[a.key] ?? a.default;
    s[a.key] = a.kind === 'bool' ? Boolean(v) : integer(v, a.label, a);
  }
  return s;
}

// Settings -> the TrainingConfig JSON the worker hands to the core. Only what the page
// changes is named (on top of the paper's preset for that recipe); the core fills in the
// rest with its defaults.
export function trainingConfig(settings, constants) {
  const preset = RECIPES.find((r) => r.key === settings.recipe).config;
  const base = preset ? constants[preset] : { mdp: {}, td3: {} };
  const mdp = { ...base.mdp };
  for (const a of ABLATIONS) mdp[a.key] = settings[a.key];
  // The core takes a preset's name or a complete model for "model".
  const config = { seed: settings.seed, model: settings.airframe, total_steps: settings.totalSteps, mdp, td3: { ...base.td3 } };
  if (settings.algorithm === 'sac') Object.assign(config, { algorithm: 'sac', activation: 'tanh' });
  return config;
}

// The algorithm of a TrainingConfig (a loaded checkpoint's; older ones are TD3's).
export function algorithmOf(config) {
  return config.algorithm ?? 'td3';
}

// The recipe a TrainingConfig (a loaded checkpoint's) was trained with: a preset's if it
// has the preset's values apart from what the page sets itself, else rotorlab's.
export function recipeOf(config, constants) {
  const own = new Set(ABLATIONS.map((a) => a.key));
  const matches = (preset) =>
    ['mdp', 'td3'].every((section) =>
      Object.entries(preset[section]).every(([k, v]) => own.has(k) || JSON.stringify(config[section][k]) === JSON.stringify(v)),
    );
  const found = RECIPES.find((r) => r.config && constants[r.config] && matches(constants[r.config]));
  return found ? found.key : 'rotorlab';
}

// What the page calls a TrainingConfig's run (a loaded checkpoint's, a finished run's):
// {recipe, algorithm, airframe} labels.
export function configLabels(config, constants) {
  return {
    recipe: RECIPES.find((r) => r.key === recipeOf(config, constants)).label,
    algorithm: ALGORITHMS.find((a) => a.key === algorithmOf(config)).label,
    airframe: typeof config.model === 'string' ? config.model : config.model.name,
  };
}

// "300k", "1.5M", "12345".
export function stepsLabel(steps) {
  if (steps >= 1e6 && steps % 1e5 === 0) return `${steps / 1e6}M`;
  if (steps >= 1000 && steps % 1000 === 0) return `${steps / 1000}k`;
  return String(steps);
}

// rotorlab_policy_crazyflie_seed1_300k.h: the airframe (the model's name) first, as a
// header only flies the airframe it was trained for.
export function headerFileName(airframe, seed, steps) {
  return `rotorlab_policy_${airframe}_seed${seed}_${stepsLabel(steps)}.h`;
}

export function checkpointFileName(seed, steps) {
  return `rotorlab_seed${seed}_${stepsLabel(steps)}.ckpt`;
}
