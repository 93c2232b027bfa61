// What Pause and Resume may do to the worker's loop. Work is left while training has
// steps to go or an evaluation is still being flown: the final evaluation runs after
// the last training step, so a run paused during it has finished training and must
// still resume, or the page would wait at "Paused" with a Resume that does nothing.
export function workLeft({ finished, evaluationPending }) {
  return !finished || evaluationPending;
}

export function canResume({ state, hasSession, finished, evaluationPending }) {
  return state === 'paused' && hasSession && workLeft({ finished, evaluationPending });
}
