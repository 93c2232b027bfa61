import { duration, PlaybackClock, sample } from '../../../web/src/playback.js';

const FRAME_VALUES = 11; // as the worker sends flights (frameValues)

// Two drones, 2 steps: drone 0 flies along x, drone 1 crashes after its first step.
function flight() {
  const frames = new Float32Array(2 * 3 * FRAME_VALUES);
  const put = (d, t, x, rpm) => {
    const k = (d * 3 + t) * FRAME_VALUES;
    frames.set([x, 0, 0, 1, 0, 0, 0, rpm, rpm, rpm, rpm], k);
  };
  put(0, 0, 0, 100);
  put(0, 1, 1, 200);
  put(0, 2, 2, 300);
  put(1, 0, 5, 100);
  put(1, 1, 6, 100);
  put(1, 2, 6, 100);
  return { drones: 2, steps: 2, lengths: Int32Array.from([3, 2]), frames, dt: 0.01, frameValues: FRAME_VALUES };
}

describe('playback', () => {
  test('interpolates between 10 ms frames', () => {
    const s = sample(flight(), 0, 0.015);
    expect(s.position[0]).toBeCloseTo(1.5);
    expect(s.rpm[2]).toBeCloseTo(250);
    expect(s.quaternion).toEqual([1, 0, 0, 0]);
    expect(s.crashed).toBe(false);
  });

  test('a crashed drone stays where its flight ended', () => {
    const s = sample(flight(), 1, 0.02);
    expect(s.position[0]).toBeCloseTo(6);
    expect(s.crashed).toBe(true);
    expect(s.done).toBe(true);
    expect(sample(flight(), 1, 0.005).crashed).toBe(false);
  });

  test('interpolates quaternions along the shorter arc', () => {
    const f = flight();
    // q and -q are the same rotation: the second frame stored negated.
    f.frames.set([-1, 0, 0, 0], (0 * 3 + 1) * FRAME_VALUES + 3);
    const s = sample(f, 0, 0.005);
    expect(Math.abs(s.quaternion[0])).toBeCloseTo(1);
  });

  test('the clock runs at the playback speed and never jumps', () => {
    const c = new PlaybackClock(2);
    expect(c.advance(0.016)).toBeCloseTo(0.032);
    c.advance(5); // a hidden tab
    expect(c.time).toBeCloseTo(0.232);
    c.restart();
    expect(c.time).toBe(0);
    expect(duration(flight())).toBeCloseTo(0.02);
  });
});
