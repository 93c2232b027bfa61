import { ABLATIONS, defaultSettings, parseSettings, trainingConfig } from '../../../web/src/settings.js';

// The run length is the trainer module's (tests/web/unit/wasm.test.js checks its value).
const DEFAULTS = defaultSettings({ default_total_steps: 300000 });

describe('settings', () => {
  test("defaults are the paper's", () => {
    expect(DEFAULTS).toEqual({
      seed: 1,
      totalSteps: 300000,
      observation_noise: true,
      disturbances: true,
      asymmetric_critic: true,
      action_history: 32,
      curriculum: true,
      rotor_delay: true,
    });
    expect(ABLATIONS.map((a) => a.key)).toEqual(['observation_noise', 'disturbances', 'asymmetric_critic', 'action_history', 'curriculum', 'rotor_delay']);
  });

  test('form values become the TrainingConfig JSON of the core', () => {
    const s = parseSettings({ seed: '3', totalSteps: '200000', curriculum: false, action_history: '0' }, DEFAULTS);
    expect(trainingConfig(s)).toEqual({
      seed: 3,
      mdp: { observation_noise: true, disturbances: true, asymmetric_critic: true, action_history: 0, curriculum: false, rotor_delay: true },
      td3: { total_steps: 200000 },
    });
  });

  test('bad values are refused in words naming the field', () => {
    expect(() => parseSettings({ seed: 'abc' }, DEFAULTS)).toThrow('Seed must be a whole number (got "abc")');
    expect(() => parseSettings({ seed: '-1' }, DEFAULTS)).toThrow('Seed must be between 0');
    expect(() => parseSettings({ totalSteps: '10' }, DEFAULTS)).toThrow('Total steps must be between 1000 and 1000000 (got 10)');
    expect(() => parseSettings({ totalSteps: '1e5' }, DEFAULTS)).toThrow('Total steps must be a whole number');
    expect(() => parseSettings({ action_history: '65' }, DEFAULTS)).toThrow('Action history (steps) must be between 0 and 64');
  });
});
