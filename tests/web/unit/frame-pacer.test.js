import { FramePacer } from '../../../web/src/frame-pacer.js';

// Draws per whole second over `seconds` of 60 Hz ticks; `stall(t)` says whether the tick at
// t ms is lost (a busy main thread).
function drawsPerSecond(pacer, seconds, stall = () => false) {
  const counts = new Array(seconds).fill(0);
  for (let i = 0; i < seconds * 60; ++i) {
    const t = (i * 1000) / 60;
    if (stall(t)) continue;
    if (pacer.draws(t)) counts[Math.floor(t / 1000)] += 1;
  }
  return counts;
}

describe('frame pacer', () => {
  test('draws the cap rate on 60 Hz ticks, not every tick', () => {
    for (const cap of [32, 40]) {
      const counts = drawsPerSecond(new FramePacer(cap), 5);
      for (const n of counts) expect(Math.abs(n - cap)).toBeLessThanOrEqual(1);
    }
  });

  test('no cap draws on every tick', () => {
    const counts = drawsPerSecond(new FramePacer(0), 2);
    expect(counts).toEqual([60, 60]);
  });

  test('a 200 ms stall is made up within its second', () => {
    const counts = drawsPerSecond(new FramePacer(32), 3, (t) => t >= 1300 && t < 1500);
    expect(counts[1]).toBeGreaterThanOrEqual(31);
  });

  test('a stall longer than the catch-up is dropped, not drawn in a burst', () => {
    const p = new FramePacer(32, { catchUpMs: 250 });
    p.draws(0);
    let burst = 0;
    for (let i = 120; i < 138; ++i) burst += p.draws((i * 1000) / 60) ? 1 : 0;
    // After 2 s without ticks: what 250 ms owe and the 300 ms that follow, at most.
    expect(burst).toBeLessThanOrEqual(Math.ceil((250 + 300) / (1000 / 32)));
    expect(burst).toBeGreaterThan(10);
  });

  test('refuses a cap that is not a rate', () => {
    expect(() => new FramePacer(-1)).toThrow(/frame cap/);
    expect(() => new FramePacer(NaN)).toThrow(/frame cap/);
  });
});
