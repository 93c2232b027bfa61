// The run settings the page offers, their defaults (the paper's) and how they become the
// trainer's TrainingConfig JSON (core/rl/training_config.hpp). Pure functions: tested in Jest.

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

// Form values (strings, booleans) -> checked settings, `defaults` (defaultSettings) for
// what is missing. Throws RangeError naming the field.
export function parseSettings(values, defaults) {
  const s = {
    seed: integer(values.seed ?? defaults.seed, 'Seed', LIMITS.seed),
    totalSteps: integer(values.totalSteps ?? defaults.totalSteps, 'Total steps', LIMITS.totalSteps),
  };
  for (const a of ABLATIONS) {
    const v = values[a.key] ?? a.default;
    s[a.key] = a.kind === 'bool' ? Boolean(v) : integer(v, a.label, a);
  }
  return s;
}

// Settings -> the TrainingConfig JSON the worker hands to the core. Only what the page
// changes is named; the core fills in the rest with its defaults.
export function trainingConfig(settings) {
  const mdp = {};
  for (const a of ABLATIONS) mdp[a.key] = settings[a.key];
  return { seed: settings.seed, mdp, td3: { total_steps: settings.totalSteps } };
}

// "300k", "1.5M", "12345".
export function stepsLabel(steps) {
  if (steps >= 1e6 && steps % 1e5 === 0) return `${steps / 1e6}M`;
  if (steps >= 1000 && steps % 1000 === 0) return `${steps / 1000}k`;
  return String(steps);
}

// rotorlab_policy_seed1_300k.h
export function headerFileName(seed, steps) {
  return `rotorlab_policy_seed${seed}_${stepsLabel(steps)}.h`;
}

export function checkpointFileName(seed, steps) {
  return `rotorlab_seed${seed}_${stepsLabel(steps)}.ckpt`;
}
