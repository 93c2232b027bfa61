import { ChunkSizer, RateMeter } from '../../../web/src/chunking.js';

describe('ChunkSizer', () => {
  test('sizes chunks to the time target from measured step costs', () => {
    const c = new ChunkSizer({ targetMs: 25, initial: 100 });
    expect(c.next()).toBe(100);
    c.record(100, 10); // 0.1 ms per step
    expect(c.next()).toBe(250);
  });

  test('a step that gets dearer takes effect at once, cheaper ones gradually', () => {
    const c = new ChunkSizer({ targetMs: 25 });
    c.record(1000, 10); // 0.01 ms
    c.record(100, 30); // 0.3 ms: 30x dearer (critic updates started)
    expect(c.next()).toBe(83);
    c.record(100, 3); // cheaper again
    expect(c.next()).toBeGreaterThan(83);
    expect(c.next()).toBeLessThan(250);
  });

  test('stays within its bounds and ignores nonsense', () => {
    const c = new ChunkSizer({ targetMs: 25, min: 10, max: 1000 });
    c.record(10, 0);
    expect(c.next()).toBe(1000);
    c.record(1, 1000);
    expect(c.next()).toBe(10);
    c.record(0, 5);
    c.record(5, NaN);
    expect(c.next()).toBe(10);
  });
});

describe('RateMeter', () => {
  test('steps per second over a sliding window', () => {
    const r = new RateMeter(2000);
    expect(r.rate()).toBe(0);
    r.add(0, 0);
    r.add(1000, 3000);
    expect(r.rate()).toBe(3000);
    r.add(5000, 3000 + 4 * 1000);
    expect(r.rate()).toBeCloseTo(1000);
    r.reset();
    expect(r.rate()).toBe(0);
  });
});
