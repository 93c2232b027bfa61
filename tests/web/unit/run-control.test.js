import { canResume, workLeft } from '../../../web/src/run-control.js';

describe('Pause and Resume', () => {
  test('a run paused during its final evaluation resumes (the page never wedges)', () => {
    expect(canResume({ state: 'paused', hasSession: true, finished: true, evaluationPending: true })).toBe(true);
  });

  test('a run paused while training resumes', () => {
    expect(canResume({ state: 'paused', hasSession: true, finished: false, evaluationPending: false })).toBe(true);
    expect(canResume({ state: 'paused', hasSession: true, finished: false, evaluationPending: true })).toBe(true);
  });

  test('nothing to resume: finished and evaluated, not paused, or no run', () => {
    expect(canResume({ state: 'paused', hasSession: true, finished: true, evaluationPending: false })).toBe(false);
    expect(canResume({ state: 'running', hasSession: true, finished: false, evaluationPending: false })).toBe(false);
    expect(canResume({ state: 'finished', hasSession: true, finished: true, evaluationPending: false })).toBe(false);
    expect(canResume({ state: 'paused', hasSession: false, finished: false, evaluationPending: false })).toBe(false);
  });

  test('work is left while training or an evaluation remains', () => {
    expect(workLeft({ finished: false, evaluationPending: false })).toBe(true);
    expect(workLeft({ finished: true, evaluationPending: true })).toBe(true);
    expect(workLeft({ finished: true, evaluationPending: false })).toBe(false);
  });
});
