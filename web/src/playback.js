// Playing back flights computed by the worker: simulated time advances with real time
// times the speed, and each drone's pose is interpolated between its 100 Hz frames.
// Pure (no three.js), so Jest checks the timing and the interpolation.

export class PlaybackClock {
  constructor(speed = 1) {
    this.speed = speed;
    this.time = 0; // simulated seconds into the current flight
  }
  // Real seconds since the last frame (clamped: a hidden tab must not jump a minute).
  advance(realSeconds) {
    const dt = Math.min(Math.max(realSeconds, 0), 0.1) * this.speed;
    this.time += dt;
    return dt;
  }
  restart() {
    this.time = 0;
  }
}

// A flight as the worker sends it: drones, steps, lengths, frames (frameValues per frame:
// p (3), q w x y z (4), rpm (4)) and dt, seconds per frame.
// The state of drone `d` of `flight` at simulated time t: position [3], quaternion
// [w, x, y, z], rpm [4], crashed (its flight ended before t), and done (t past the end).
export function sample(flight, d, t, out = { position: [0, 0, 0], quaternion: [1, 0, 0, 0], rpm: [0, 0, 0, 0] }) {
  const frames = flight.steps + 1;
  const length = flight.lengths[d];
  const { dt, frameValues } = flight;
  const x = Math.max(0, t / dt);
  const last = length - 1;
  const i = Math.min(Math.floor(x), last);
  const j = Math.min(i + 1, last);
  const f = i >= last ? 0 : x - i;
  const base = d * frames * frameValues;
  const a = base + i * frameValues;
  const b = base + j * frameValues;
  const v = flight.frames;
  for (let k = 0; k < 3; ++k) out.position[k] = v[a + k] + (v[b + k] - v[a + k]) * f;
  // Normalised linear interpolation of the quaternion (frames are 10 ms apart), along
  // the shorter arc.
  let dot = 0;
  for (let k = 0; k < 4; ++k) dot += v[a + 3 + k] * v[b + 3 + k];
  const sign = dot < 0 ? -1 : 1;
  let norm = 0;
  for (let k = 0; k < 4; ++k) {
    out.quaternion[k] = v[a + 3 + k] + (sign * v[b + 3 + k] - v[a + 3 + k]) * f;
    norm += out.quaternion[k] * out.quaternion[k];
  }
  norm = Math.sqrt(norm) || 1;
  for (let k = 0; k < 4; ++k) out.quaternion[k] /= norm;
  for (let k = 0; k < 4; ++k) out.rpm[k] = v[a + 7 + k] + (v[b + 7 + k] - v[a + 7 + k]) * f;
  out.crashed = x > last && length < frames;
  out.done = x >= frames - 1;
  out.frame = i;
  return out;
}

// Simulated length of a flight in seconds.
export function duration(flight) {
  return flight.steps * flight.dt;
}
