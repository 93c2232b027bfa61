import { ABLATIONS, ALGORITHMS, RECIPES, algorithmOf, configLabels, defaultSettings, parseSettings, recipeOf, trainingConfig } from '../../../web/src/settings.js';

// The run length is the trainer module's (tests/web/unit/wasm.test.js checks its value).
// The paper's preset as the module exports it (constants.paper_config; a few fields here,
// tests/web/unit/wasm.test.js checks the module's).
const CONSTANTS = {
  default_total_steps: 300000,
  paper_config: { mdp: { reward: { constant: 2, position_norm_weight: 0 }, curriculum: true }, td3: { exploration_noise: 0.1 } },
  tracking_config: { mdp: { reward: { constant: 3, position_norm_weight: 5 }, disturbance_force: 0.3, curriculum: true }, td3: { exploration_noise: 0.5, exploration_noise_decay: false } },
};
const DEFAULTS = defaultSettings(CONSTANTS);

describe('settings', () => {
  test("defaults are rotorlab's recipe with the paper's MDP switches", () => {
    expect(DEFAULTS).toEqual({
      seed: 1,
      recipe: 'rotorlab',
      algorithm: 'td3',
      airframe: 'crazyflie',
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
    expect(trainingConfig(s, CONSTANTS)).toEqual({
      seed: 3,
      model: 'crazyflie',
      mdp: { observation_noise: true, disturbances: true, asymmetric_critic: true, action_history: 0, curriculum: false, rotor_delay: true },
      total_steps: 200000,
      td3: {},
    });
  });

  test('the airframe goes to the core as a preset name or a whole model', () => {
    expect(trainingConfig(parseSettings({ airframe: 'crazyflie_brushless' }, DEFAULTS), CONSTANTS).model).toBe('crazyflie_brushless');
    const own = { name: 'mine', mass: 0.05 };
    expect(trainingConfig(parseSettings({ airframe: own }, DEFAULTS), CONSTANTS).model).toEqual(own);
  });

  test("the paper's recipe trains from the module's preset, with the page's switches on top", () => {
    const s = parseSettings({ recipe: 'paper', curriculum: false, totalSteps: '100000' }, DEFAULTS);
    const c = trainingConfig(s, CONSTANTS);
    expect(c.mdp).toEqual({ reward: { constant: 2, position_norm_weight: 0 }, observation_noise: true, disturbances: true, asymmetric_critic: true, action_history: 32, curriculum: false, rotor_delay: true });
    expect(c.td3).toEqual({ exploration_noise: 0.1 });
    expect(c.total_steps).toBe(100000);
    expect(RECIPES.map((r) => r.key)).toEqual(['rotorlab', 'paper', 'tracking']);
  });

  test('a loaded configuration is recognised as the paper preset or the recipe', () => {
    const paper = trainingConfig(parseSettings({ recipe: 'paper', action_history: '16' }, DEFAULTS), CONSTANTS);
    expect(recipeOf(paper, CONSTANTS)).toBe('paper');
    const recipe = { mdp: { ...paper.mdp, reward: { constant: 3, position_norm_weight: 5 } }, td3: { ...paper.td3, exploration_noise: 0.5 } };
    expect(recipeOf(recipe, CONSTANTS)).toBe('rotorlab');
    const tracking = trainingConfig(parseSettings({ recipe: 'tracking', rotor_delay: false }, DEFAULTS), CONSTANTS);
    expect(recipeOf(tracking, CONSTANTS)).toBe('tracking');
    expect(recipeOf({ ...tracking, mdp: { ...tracking.mdp, disturbance_force: 0.05 } }, CONSTANTS)).toBe('rotorlab');
  });

  test('the tracking recipe trains from its preset and brings its own stop rule: a fixed 1M steps', () => {
    const c = trainingConfig(parseSettings({ recipe: 'tracking' }, DEFAULTS), CONSTANTS);
    expect(c.mdp.disturbance_force).toBe(0.3);
    expect(c.td3).toEqual({ exploration_noise: 0.5, exploration_noise_decay: false });
    expect(RECIPES.find((r) => r.key === 'tracking').run).toEqual({ totalSteps: 1000000, untilFlying: false });
    expect(RECIPES.find((r) => r.key === 'rotorlab').run).toBeUndefined(); // the page's defaults
  });

  test("a configuration's labels: recipe, algorithm and the airframe's name (a preset's or a file's model)", () => {
    const paper = trainingConfig(parseSettings({ recipe: 'paper', algorithm: 'sac' }, DEFAULTS), CONSTANTS);
    expect(configLabels(paper, CONSTANTS)).toEqual({ recipe: "The paper's training configuration", algorithm: 'SAC', airframe: 'crazyflie' });
    expect(configLabels({ ...trainingConfig(DEFAULTS, CONSTANTS), model: { name: 'big' } }, CONSTANTS)).toEqual({
      recipe: "rotorlab's recipe",
      algorithm: 'TD3',
      airframe: 'big',
    });
  });

  test('SAC trains the same MDP, with the tanh its squashed actions need; a checkpoint says its algorithm', () => {
    expect(ALGORITHMS.map((a) => a.key)).toEqual(['td3', 'sac']);
    const sac = trainingConfig(parseSettings({ algorithm: 'sac' }, DEFAULTS), CONSTANTS);
    expect(sac.algorithm).toBe('sac');
    expect(sac.activation).toBe('tanh');
    const td3 = trainingConfig(DEFAULTS, CONSTANTS);
    expect(td3.algorithm).toBeUndefined(); // the core's default
    expect(sac.mdp).toEqual(td3.mdp);
    expect(algorithmOf(sac)).toBe('sac');
    expect(algorithmOf({ mdp: {}, td3: {} })).toBe('td3'); // a checkpoint from before SAC
  });

  test('bad values are refused in words naming the field', () => {
    expect(() => parseSettings({ recipe: 'fast' }, DEFAULTS)).toThrow('Recipe must be one of rotorlab, paper, tracking (got "fast")');
    expect(() => parseSettings({ algorithm: 'ppo' }, DEFAULTS)).toThrow('Algorithm must be one of td3, sac (got "ppo")');
    expect(() => parseSettings({ seed: 'abc' }, DEFAULTS)).toThrow('Seed must be a whole number (got "abc")');
    expect(() => parseSettings({ seed: '-1' }, DEFAULTS)).toThrow('Seed must be between 0');
    expect(() => parseSettings({ totalSteps: '10' }, DEFAULTS)).toThrow('Total steps must be between 1000 and 1000000 (got 10)');
    expect(() => parseSettings({ totalSteps: '1e5' }, DEFAULTS)).toThrow('Total steps must be a whole number');
    expect(() => parseSettings({ action_history: '65' }, DEFAULTS)).toThrow('Action history (steps) must be between 0 and 64');
  });
});
