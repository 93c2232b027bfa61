// The page's flight readiness table (web/src/readiness-table.js) from a worker report.
import { readinessRows, readinessVerdict } from '../../../web/src/readiness-table.js';

const report = {
  ready: false,
  rule: { min_hover_survival: 0.99, max_hover_error_xy_m: 0.03 },
  conditions: [
    { name: 'nominal', passes: true, episode_length_mean: 492.8, hover_survival: 1, hover_position_error_xy_m: 0.0163 },
    { name: 'state 2 steps late', passes: false, episode_length_mean: 275.2, hover_survival: 0.164, hover_position_error_xy_m: 0.041 },
    { name: 'nobody survived', passes: false, episode_length_mean: 20, hover_survival: 0, hover_position_error_xy_m: null },
  ],
  figure_eight: [
    { period_s: 15, rmse_m: 0.05, lost_control: false },
    { period_s: 3.5, rmse_m: null, lost_control: true },
  ],
};

test('one row per condition and per figure eight, failures marked', () => {
  const rows = readinessRows(report);
  expect(rows).toHaveLength(5);
  expect(rows[0]).toEqual({ cells: ['nominal', '100.0 %', '0.016', 'yes'], passes: true });
  expect(rows[1]).toEqual({ cells: ['state 2 steps late', '16.4 %', '0.041', 'NO'], passes: false });
  expect(rows[2].cells[2]).toBe('–'); // no survivor, no error
  expect(rows[3].cells).toEqual(['figure eight, period 15 s', '', 'RMSE 0.050', '']);
  expect(rows[4].cells[2]).toBe('lost control');
  expect(rows[4].passes).toBeNull();
});

test('the verdict counts the conditions that pass and names the rule', () => {
  expect(readinessVerdict(report)).toBe(
    'NOT ready: 1 of 3 conditions pass (hover survival ≥ 99 %, error ≤ 0.03 m in xy); the downloaded header carries this table.',
  );
  expect(readinessVerdict({ ...report, ready: true, conditions: [report.conditions[0]] })).toMatch(/^Ready: 1 of 1/);
});

test('a report without conditions is refused in words', () => {
  expect(() => readinessRows({})).toThrow('a readiness report needs its conditions');
});
