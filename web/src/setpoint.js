// The live flight's setpoint as the user moves it: a click on the grid, keys held down
// (arrows or WASD in the horizontal plane, Q and E or Page Down and Page Up for height), a
// gamepad's sticks, the Home button. Kept inside the grid the page draws, moving at a speed
// the drones can follow. Pure (no DOM), so Jest checks it.

// The drawn grid: 2.4 m square, its floor 0.6 m below the origin (scene.js).
export const SETPOINT_BOUNDS = Object.freeze({ x: [-1.2, 1.2], y: [-1.2, 1.2], z: [-0.5, 0.5] });
export const KEY_SPEED = 0.5; // m/s while a key is held
export const GAMEPAD_SPEED = 0.8; // m/s at a stick's end
export const DEADZONE = 0.15; // a stick at rest reads a little off its centre

// World directions of the keys (the view looks from -y toward +y, x to the right).
const KEYS = {
  ArrowUp: [0, 1, 0], KeyW: [0, 1, 0],
  ArrowDown: [0, -1, 0], KeyS: [0, -1, 0],
  ArrowLeft: [-1, 0, 0], KeyA: [-1, 0, 0],
  ArrowRight: [1, 0, 0], KeyD: [1, 0, 0],
  KeyE: [0, 0, 1], PageUp: [0, 0, 1],
  KeyQ: [0, 0, -1], PageDown: [0, 0, -1],
};

export const isSteeringKey = (code) => Object.prototype.hasOwnProperty.call(KEYS, code);

const clampTo = (v, [lo, hi]) => Math.min(hi, Math.max(lo, v));

// A point clamped into the bounds: {position, clamped} (clamped: it had to be moved in).
export function clampSetpoint(p, bounds = SETPOINT_BOUNDS) {
  if (!Array.isArray(p) || p.length !== 3 || !p.every(Number.isFinite)) throw new RangeError('a setpoint is three finite numbers (m)');
  const position = [clampTo(p[0], bounds.x), clampTo(p[1], bounds.y), clampTo(p[2], bounds.z)];
  return { position, clamped: position.some((v, i) => v !== p[i]) };
}

// The velocity (m/s) of the held keys: opposite keys cancel, a diagonal is no faster.
export function keysVelocity(held, speed = KEY_SPEED) {
  const v = [0, 0, 0];
  for (const code of held) {
    const k = KEYS[code];
    if (k) for (let i = 0; i < 3; ++i) v[i] += k[i];
  }
  const h = Math.hypot(v[0], v[1]);
  if (h > 1) {
    v[0] /= h;
    v[1] /= h;
  }
  v[2] = Math.sign(v[2]);
  return v.map((x) => x * speed);
}

// The velocity from a gamepad (the standard mapping: left stick x and y in the plane, the
// right stick's y for height; up is negative on a stick). Missing axes or NaN read as rest.
export function gamepadVelocity(pad, speed = GAMEPAD_SPEED, deadzone = DEADZONE) {
  if (!pad || !pad.connected || !pad.axes) return [0, 0, 0];
  const axis = (i) => {
    const a = Number(pad.axes[i]);
    if (!Number.isFinite(a) || Math.abs(a) < deadzone) return 0;
    return Math.max(-1, Math.min(1, a));
  };
  return [axis(0) * speed, -axis(1) * speed, -axis(3) * speed];
}

// The first gamepad's velocity among those navigator.getGamepads() gives (nulls allowed).
export function gamepadsVelocity(pads) {
  for (const pad of pads || []) {
    const v = gamepadVelocity(pad);
    if (v.some((x) => x !== 0)) return v;
  }
  return [0, 0, 0];
}

export class Setpoint {
  constructor(bounds = SETPOINT_BOUNDS) {
    this.bounds = bounds;
    this.position = [0, 0, 0];
    this.held = new Set();
  }
  // Where a click puts it: {position, clamped}.
  moveTo(p) {
    const r = clampSetpoint(p, this.bounds);
    this.position = r.position;
    return r;
  }
  home() {
    this.position = [0, 0, 0];
  }
  setHeight(z) {
    return this.moveTo([this.position[0], this.position[1], z]);
  }
  press(code) {
    if (!isSteeringKey(code)) return false;
    this.held.add(code);
    return true;
  }
  release(code) {
    return this.held.delete(code);
  }
  releaseAll() {
    this.held.clear();
  }
  // Moves by the keys and the gamepad velocity for `seconds`; true when it moved.
  advance(seconds, pad = [0, 0, 0]) {
    const dt = Math.min(Math.max(seconds, 0), 0.1);
    const keys = keysVelocity(this.held);
    const v = keys.map((x, i) => x + pad[i]);
    if (!dt || v.every((x) => x === 0)) return false;
    const before = this.position;
    this.position = clampSetpoint(before.map((x, i) => x + v[i] * dt), this.bounds).position;
    return this.position.some((x, i) => x !== before[i]);
  }
}
