import { checkText, finishedText } from '../../../web/src/flight-status.js';

describe('what the page says about the flight check', () => {
  test('a check that flew and one whose episodes missed the bar', () => {
    expect(checkText({ step: 150000, flies: true, lengthMean: 483.91, hoverSurvival: 0.9961, hoverErrorXy: 0.0085 })).toBe(
      'flight check at step 150,000: flies (episode length 483.9, hover 99.6 % survive, 0.9 cm in xy)',
    );
    expect(checkText({ step: 90000, flies: false, lengthMean: 431.2, hoverSurvival: null, hoverErrorXy: null })).toBe(
      'flight check at step 90,000: not yet (episode length 431.2, no hover test)',
    );
  });

  test('a check the hover screen stopped says so, with the screen\'s flights', () => {
    const screen = { flights: 32, survival: 1, errorXy: 0.0542 };
    expect(checkText({ step: 60000, flies: false, lengthMean: null, hoverSurvival: null, hoverErrorXy: null, screen })).toBe(
      'flight check at step 60,000: not yet (hover screen of 32 flights: 100.0 % survive, 5.4 cm in xy)',
    );
    expect(checkText({ step: 10000, flies: false, lengthMean: null, screen: { flights: 32, survival: 0, errorXy: null } })).toBe(
      'flight check at step 10,000: not yet (hover screen of 32 flights: 0.0 % survive, none survived)',
    );
  });

  test('a run that flew says when; one that did not says so and what it kept', () => {
    const flight = { step: 150000, seconds: 12.34, check: { flies: true, episode_length_mean: 483.9, hover_survival: 1, hover_position_error_xy_m: 0.004 } };
    expect(finishedText({ step: 150000, total: 300000, elapsed: 12.5, untilFlying: true, flight })).toBe(
      'Flies: it passed the flight check at step 150,000 after 12.3 s (episode length 483.9, hover 100.0 % survive, 0.4 cm in xy); training stopped there',
    );
    expect(finishedText({ step: 300000, total: 300000, elapsed: 40, untilFlying: false, flight })).toContain(
      '; trained on to 300,000 steps in 40.0 s',
    );
    expect(finishedText({ step: 300000, total: 300000, elapsed: 40, untilFlying: true, flight: null })).toBe(
      'Training finished: 300,000 steps in 40.0 s without passing the flight check: the download holds the best policy the curve saw',
    );
    expect(finishedText({ step: 5000, total: 5000, elapsed: 2, untilFlying: false, flight: null })).toBe('Training finished: 5,000 steps in 2.0 s');
  });
});
