// The messages between the page and the trainer worker, in one place. Both sides build
// messages with these functions and check what they receive with validate(), so a typo
// in a type or a missing field fails loudly instead of being ignored.
//
// Page -> worker: commands. Those with an `id` are requests and get exactly one
// `reply` with the same id ({ok: true, result} or {ok: false, error}).
// Worker -> page: `ready`, `state`, `progress`, `evaluation`, `flight-check`, `finished`,
// `readiness-progress`, `live-frame` (the live flight's drones now), `error`, `reply`.

export const STATES = Object.freeze(['idle', 'running', 'paused', 'finished']);

const COMMANDS = {
  start: { config: 'object', evaluation: 'object?' },
  pause: {},
  resume: {},
  reset: {},
  rollout: { id: 'number', drones: 'number', steps: 'number', seed: 'number', starts: 'object?' },
  'figure-eight': { id: 'number', period: 'number', scale: 'number', cycles: 'number' },
  'export-header': { id: 'number' },
  readiness: { id: 'number', suite: 'string?' },
  'check-model': { id: 'number', model: 'object' },
  'save-checkpoint': { id: 'number' },
  'load-checkpoint': { id: 'number', bytes: 'object' },
  stats: { id: 'number' },
  'bench-gemm': { id: 'number', repeats: 'number' },
  // The live flight (core/control/live_flight.hpp): the current policy flying toward a
  // setpoint the user moves, beside the training.
  'live-start': { id: 'number', drones: 'number', spacing: 'number' },
  'live-stop': {},
  'live-setpoint': { position: 'object' },
  'live-push': { id: 'number', drone: 'number', velocity: 'object', spin: 'object', seconds: 'number' },
  'live-log': { id: 'number' },
};

const EVENTS = {
  ready: { threads: 'boolean', module: 'string', constants: 'object' },
  state: { state: 'string', step: 'number', total: 'number' },
  progress: { step: 'number', total: 'number', stepsPerSecond: 'number', elapsed: 'number' },
  evaluation: { step: 'number', lengthMean: 'number', lengthStd: 'number', returnMean: 'number', returnStd: 'number' },
  'flight-check': { step: 'number', flies: 'boolean', lengthMean: 'number?', screen: 'object?', elapsed: 'number' },
  finished: { step: 'number', elapsed: 'number', flight: 'object?', config: 'object', keptStep: 'number', header: 'string?', checkpoint: 'object?' },
  'readiness-progress': { done: 'number', total: 'number' },
  'live-frame': { frame: 'object' },
  error: { message: 'string' },
  reply: { id: 'number', ok: 'boolean' },
};

export const COMMAND_TYPES = Object.freeze(Object.keys(COMMANDS));
export const EVENT_TYPES = Object.freeze(Object.keys(EVENTS));

function check(schema, message, kind) {
  if (message === null || typeof message !== 'object') throw new TypeError(`${kind} must be an object`);
  const fields = schema[message.type];
  if (!fields) throw new TypeError(`unknown ${kind} type "${message.type}"`);
  for (const [name, spec] of Object.entries(fields)) {
    const optional = spec.endsWith('?');
    const type = optional ? spec.slice(0, -1) : spec;
    const value = message[name];
    if (value === undefined || value === null) {
      if (optional) continue;
      throw new TypeError(`${kind} "${message.type}" needs field "${name}"`);
    }
    if (typeof value !== type || (type === 'number' && !Number.isFinite(value))) {
      throw new TypeError(`${kind} "${message.type}" field "${name}" must be a ${type}`);
    }
  }
  if (message.type === 'state' && !STATES.includes(message.state)) {
    throw new TypeError(`state "${message.state}" is not one of ${STATES.join(', ')}`);
  }
  if (message.type === 'reply' && !message.ok && typeof message.error !== 'string') {
    throw new TypeError('a failed reply needs an error message');
  }
  return message;
}

export const validateCommand = (m) => check(COMMANDS, m, 'command');
export const validateEvent = (m) => check(EVENTS, m, 'event');

// Commands that expect a reply.
export function isRequest(type) {
  return 'id' in (COMMANDS[type] || {});
}

export const command = (type, fields = {}) => validateCommand({ type, ...fields });
export const event = (type, fields = {}) => validateEvent({ type, ...fields });

export function replyOk(id, result) {
  return { type: 'reply', id, ok: true, result };
}

export function replyError(id, error) {
  return { type: 'reply', id, ok: false, error: errorText(error) };
}

// Words for whatever was thrown (Error, string, Emscripten abort), never "[object Object]".
export function errorText(error) {
  if (error instanceof Error) return error.message || error.name;
  if (typeof error === 'string') return error;
  if (error && typeof error.message === 'string') return error.message;
  try {
    return JSON.stringify(error) ?? String(error);
  } catch {
    return String(error);
  }
}

// Objects whose ArrayBuffers can be moved instead of copied. `keep` lists buffers that
// must never move (the WebAssembly heap: transferring it would detach the module's memory).
export function transferables(value, keep = []) {
  const out = new Set();
  const visit = (v) => {
    if (!v || typeof v !== 'object') return;
    if (v instanceof ArrayBuffer) out.add(v);
    else if (ArrayBuffer.isView(v)) out.add(v.buffer);
    else if (Array.isArray(v)) v.forEach(visit);
    else Object.values(v).forEach(visit);
  };
  visit(value);
  return [...out].filter(
    (b) => !keep.includes(b) && !(typeof SharedArrayBuffer !== 'undefined' && b instanceof SharedArrayBuffer),
  );
}
