import { LiveClock } from '../../../web/src/live-clock.js';

describe('live clock', () => {
  test('owes whole control steps for the real time that passed, keeping the rest', () => {
    const c = new LiveClock(0.01);
    expect(c.steps(1000)).toBe(0); // the first turn only starts the clock
    expect(c.steps(1025)).toBe(2);
    expect(c.steps(1030)).toBe(1); // 5 ms left over + 5 ms
    expect(c.steps(1031)).toBe(0);
    let total = 3;
    for (let t = 1032; t <= 2030; t += 1) total += c.steps(t);
    expect(total).toBe(103); // 1.03 s in all, in steps of 10 ms
  });

  test('a long pause flies at most maxSteps and drops the rest instead of a burst', () => {
    const c = new LiveClock(0.01, { maxSteps: 10 });
    c.steps(0);
    expect(c.steps(5000)).toBe(10);
    expect(c.steps(5005)).toBe(0);
    expect(c.steps(5010)).toBe(1);
    c.restart();
    expect(c.steps(9000)).toBe(0);
  });

  test('refuses a step that is not positive', () => {
    expect(() => new LiveClock(0)).toThrow('positive step');
  });
});
