import { PUSH_STATES, formationError, readLiveDrone, readLiveHeader } from '../../../web/src/live-frame.js';
import { dragVelocity, pushText } from '../../../web/src/push-report.js';

const LAYOUT = { header_values: 8, drone_values: 19 }; // wasm/session.hpp
const FV = 11;

// Two drones: drone 0 flying 3 cm from its place, drone 1 down, pushed and fallen.
function frame() {
  const f = new Float32Array(8 + 2 * 19);
  f.set([1.5, 0.2, 0.1, 0, 0.19, 0.1, 0, 2]);
  f.set([0.23, 0.1, 0, 1, 0, 0, 0, 1, 2, 3, 4, 0.2, 0.1, 0, 0, 0.03, 0, 0, 0], 8);
  f.set([0.5, 0.5, -0.4, 1, 0, 0, 0, 0, 0, 0, 0, 0.4, 0.1, 0, 1, 1.05, 3, 1.05, 0.62], 8 + 19);
  return f;
}

describe('live frame', () => {
  test('reads the header and each drone as the session writes them', () => {
    expect(readLiveHeader(frame())).toMatchObject({ drones: 2 });
    expect(Array.from(readLiveHeader(frame()).setpoint)).toEqual([0.2, 0.1, 0].map(Math.fround));
    const d0 = readLiveDrone(frame(), 0, LAYOUT, FV);
    expect(Array.from(d0.rpm)).toEqual([1, 2, 3, 4]);
    expect(d0.lost).toBe(false);
    expect(d0.push.state).toBe('none');
    const d1 = readLiveDrone(frame(), 1, LAYOUT, FV);
    expect(d1.lost).toBe(true);
    expect(d1.push.state).toBe('fell');
    expect(d1.push.peakError).toBeCloseTo(1.05);
    expect(PUSH_STATES).toEqual(['none', 'pushed', 'recovered', 'fell', 'unsettled']);
  });

  test('the mean distance is over the drones flying; the others are counted down', () => {
    const e = formationError(frame(), LAYOUT, FV);
    expect(e.mean).toBeCloseTo(0.03);
    expect(e.flying).toBe(1);
    expect(e.down).toBe(1);
  });

  test('a push is reported in words with its peak error', () => {
    expect(pushText(2, { state: 'recovered', peakError: 0.2345, seconds: 1.42 })).toBe('Drone 3 recovered in 1.4 s, peak error 23.4 cm');
    expect(pushText(0, { state: 'fell', peakError: 1.05, seconds: 0.62 })).toMatch(/^Drone 1 fell after 0\.6 s, peak error 105\.0 cm/);
    expect(pushText(0, { state: 'pushed', peakError: 0.1, seconds: 0.1 })).toMatch('recovering');
    expect(pushText(0, { state: 'bogus' })).toBe('');
  });

  test('a drag becomes a bounded velocity; a tiny one is no push', () => {
    expect(dragVelocity([0, 0, 0], [0.1, 0, 0])).toEqual([0.4, 0, 0]);
    const v = dragVelocity([0, 0, 0], [5, 0, 0]);
    expect(v[0]).toBeCloseTo(3);
    expect(dragVelocity([0, 0, 0], [0.01, 0, 0])).toBeNull();
    expect(dragVelocity([0, 0, 0], [NaN, 0, 0])).toBeNull();
  });
});
