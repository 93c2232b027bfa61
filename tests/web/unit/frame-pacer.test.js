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

  test('of a stall longer than the catch-up, catchUpMs is made up and the rest dropped', () => {
    const p = new FramePacer(32, { catchUpMs: 250 });
    p.draws(0);
    // The second after 2 s without ticks: its 32 frames and the 250 ms (8 frames) owed; a
    // pacer that made up only a frame would draw about 34, one that made up all about 60.
    let drawn = 0;
    for (let i = 120; i < 180; ++i) drawn += p.draws((i * 1000) / 60) ? 1 : 0;
    expect(drawn).toBeGreaterThanOrEqual(38);
    expect(drawn).toBeLessThanOrEqual(42);
  });

  test('a clock that steps back draws nothing extra and keeps the cap', () => {
    const p = new FramePacer(32);
    p.draws(1000);
    expect(p.draws(500)).toBe(false);
    const counts = drawsPerSecond(p, 1);
    expect(Math.abs(counts[0] - 32)).toBeLessThanOrEqual(2);
  });

  test('refuses a cap that is not a rate', () => {
    expect(() => new FramePacer(-1)).toThrow(/frame cap/);
    expect(() => new FramePacer(NaN)).toThrow(/frame cap/);
    expect(() => new FramePacer(32, { catchUpMs: NaN })).toThrow(/catch-up/);
  });
});
