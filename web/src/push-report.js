// Words for a push's outcome (live-frame.js's push: {state, peakError, seconds}). Pure.
import { PUSH_STATES } from './live-frame.js';

export function pushText(drone, push) {
  if (!push || !PUSH_STATES.includes(push.state)) return '';
  const peak = `peak error ${(push.peakError * 100).toFixed(1)} cm`;
  const after = `${push.seconds.toFixed(1)} s`;
  const name = `Drone ${drone + 1}`;
  switch (push.state) {
    case 'pushed':
      return `${name} pushed: recovering… (${peak} so far)`;
    case 'recovered':
      return `${name} recovered in ${after}, ${peak}`;
    case 'fell':
      return `${name} fell after ${after}, ${peak}: it starts again in a second`;
    case 'unsettled':
      return `${name} did not settle within ${after} (${peak})`;
    default:
      return '';
  }
}

// The push the page applies from a drag on the drone: the drag across the floor (m, world)
// becomes the velocity added, 4 m/s per metre dragged, at most `max`; a drag shorter than
// 2 cm is no push.
export function dragVelocity(from, to, max = 3) {
  const v = [0, 1, 2].map((i) => (to[i] - from[i]) * 4);
  const n = Math.hypot(...v);
  if (!Number.isFinite(n) || n < 0.08) return null;
  return n > max ? v.map((x) => (x * max) / n) : v;
}
