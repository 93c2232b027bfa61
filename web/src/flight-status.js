// What the page says about the flight check (core/rl/flight_check.hpp): after each check,
// and when the run ends, whether and when the policy flew.
import { formatDuration } from './stats.js';

const steps = (n) => Math.round(n).toLocaleString('en-US');

// One check: {step, flies, lengthMean, hoverSurvival, hoverErrorXy, screen} (hover numbers
// null when the episodes already missed the bar; lengthMean null and screen {flights,
// survival, errorXy} when the hover screen stopped the check before its episodes).
export function checkText(c) {
  if (c.lengthMean === null || c.lengthMean === undefined) {
    const s = c.screen;
    const error = s.errorXy === null ? 'none survived' : `${(100 * s.errorXy).toFixed(1)} cm in xy`;
    return `flight check at step ${steps(c.step)}: not yet (hover screen of ${s.flights} flights: ` +
      `${(100 * s.survival).toFixed(1)} % survive, ${error})`;
  }
  const hover = c.hoverSurvival === null || c.hoverSurvival === undefined
    ? 'no hover test'
    : `hover ${(100 * c.hoverSurvival).toFixed(1)} % survive, ${(100 * c.hoverErrorXy).toFixed(1)} cm in xy`;
  return `flight check at step ${steps(c.step)}: ${c.flies ? 'flies' : 'not yet'} (episode length ${c.lengthMean.toFixed(1)}, ${hover})`;
}

// The end of a run: {step, total, elapsed, untilFlying, flight: null | {step, seconds, check}}.
export function finishedText(m) {
  if (m.flight) {
    const c = m.flight.check;
    return `Flies: it passed the flight check at step ${steps(m.flight.step)} after ${formatDuration(m.flight.seconds)} ` +
      `(episode length ${c.episode_length_mean.toFixed(1)}, hover ${(100 * c.hover_survival).toFixed(1)} % survive, ` +
      `${(100 * c.hover_position_error_xy_m).toFixed(1)} cm in xy)` +
      (m.untilFlying ? '; training stopped there' : `; trained on to ${steps(m.step)} steps in ${formatDuration(m.elapsed)}`);
  }
  return `Training finished: ${steps(m.step)} steps in ${formatDuration(m.elapsed)}` +
    (m.untilFlying ? ' without passing the flight check: the download holds the best policy the curve saw' : '');
}
