import { formatGflops, formatRate } from '../../../web/src/stats.js';

describe('status panel numbers', () => {
  test('achieved GFLOP/s with one decimal, a dash before there is a rate', () => {
    expect(formatGflops(42.345)).toBe('42.3 GFLOP/s');
    expect(formatGflops(0)).toBe('–');
    expect(formatGflops(NaN)).toBe('–');
    expect(formatGflops(undefined)).toBe('–');
  });

  test('steps/s as a whole number', () => {
    expect(formatRate(12345.6)).toBe('12,346 steps/s');
    expect(formatRate(-1)).toBe('–');
  });
});
