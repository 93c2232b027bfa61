// The page's list of finished runs (web/src/run-list.js): what it keeps, how much, in
// which order, the curves it overlays and the words it refuses in.
import { CHECKPOINT_BUDGET, MAX_RUNS, RunList, runText } from '../../../web/src/run-list.js';

// The module's constants, as far as the list reads them (settings.js recipeOf reads the
// paper's preset).
const CONSTANTS = { episode_steps: 500, paper_config: { mdp: { reward: { constant: 2 } }, td3: { exploration_noise: 0.1 } } };

function record({ seed = 1, steps = 3000, flight = null, algorithm, checkpoint = new Uint8Array(100), evaluations } = {}) {
  return {
    config: { seed, model: { name: 'crazyflie' }, total_steps: steps, mdp: { reward: { constant: 1 } }, td3: { exploration_noise: 0.5 }, ...(algorithm ? { algorithm } : {}) },
    finished: { step: steps, total: steps, elapsed: 4.25, untilFlying: false, flight },
    evaluations: evaluations ?? [
      { step: 1500, lengthMean: 40, lengthStd: 5, returnMean: -300, returnStd: 20 },
      { step: 3000, lengthMean: 120.4, lengthStd: 9, returnMean: -150.6, returnStd: 30 },
    ],
    keptStep: steps,
    header: `#ifndef ROTORLAB_POLICY_H /* seed ${seed} */`,
    checkpoint,
  };
}

describe('RunList', () => {
  test('lists a finished run with its labels, flight, final evaluation and header name', () => {
    const runs = new RunList();
    const run = runs.add(record({ seed: 7, flight: { step: 45000, seconds: 12.34, check: {} }, steps: 50000 }), CONSTANTS);
    expect(run).toMatchObject({ id: 1, recipe: "rotorlab's recipe", algorithm: 'TD3', airframe: 'crazyflie', seed: 7, headerName: 'rotorlab_policy_crazyflie_seed7_50k.h' });
    expect(runText(run)).toEqual({
      title: "Run 1: rotorlab's recipe, TD3, crazyflie, seed 7",
      results: '50,000 steps in 4.3 s; flew at step 45,000 after 12.3 s; final evaluation at step 3,000: length 120 / 500, return -151',
    });
    expect(runText(runs.add(record({ algorithm: 'sac' }), CONSTANTS)).results).toContain('; did not fly;');
    expect(runs.get(2).algorithm).toBe('SAC');
    expect(runText(runs.add(record({ evaluations: [] }), CONSTANTS)).results).toMatch(/; no evaluation$/);
  });

  test('keeps its own copy of the curve: the page goes on adding to its array', () => {
    const runs = new RunList();
    const r = record();
    runs.add(r, CONSTANTS);
    r.evaluations.push({ step: 4500, lengthMean: 1, returnMean: 1 });
    r.evaluations[0].lengthMean = 999;
    expect(runs.get(1).evaluations.map((e) => e.lengthMean)).toEqual([40, 120.4]);
  });

  test('lists the newest first, numbers never reused', () => {
    const runs = new RunList();
    for (const seed of [1, 2, 3]) runs.add(record({ seed }), CONSTANTS);
    expect(runs.list().map((r) => [r.id, r.seed])).toEqual([
      [3, 3],
      [2, 2],
      [1, 1],
    ]);
  });

  test(`keeps the last ${MAX_RUNS} runs by default, and counts those that left`, () => {
    const runs = new RunList();
    for (let seed = 0; seed < MAX_RUNS + 3; ++seed) runs.add(record({ seed }), CONSTANTS);
    expect(runs.size).toBe(MAX_RUNS);
    expect(runs.dropped).toBe(3);
    expect(runs.list().at(-1).id).toBe(4);
    expect(() => runs.get(2)).toThrow(`run 2 is no longer listed (the list keeps the last ${MAX_RUNS} runs)`);
    expect(() => runs.get(99)).toThrow('there is no run 99');
  });

  test('bounds the checkpoints: the oldest lose theirs first, the newest keeps its own whatever its size', () => {
    expect(CHECKPOINT_BUDGET).toBe(256 * 1024 * 1024);
    const kB = 1024;
    const runs = new RunList({ checkpointBudget: 250 * kB });
    for (let i = 0; i < 3; ++i) runs.add(record({ checkpoint: new Uint8Array(100 * kB) }), CONSTANTS);
    expect(runs.checkpointBytes()).toBe(200 * kB);
    expect(runs.get(1).checkpoint).toBeNull();
    expect(runs.get(2).checkpoint).not.toBeNull();
    expect(runs.reflyRefusal(1, { state: 'finished' })).toBe(
      "Run 1 cannot be re-flown: its checkpoint was dropped to keep the page's memory bounded (checkpoints of newer runs take the 250 kB the list keeps)",
    );
    // Still listed, curve and header kept.
    expect(runs.headerDownload(1).text).toContain('ROTORLAB_POLICY_H');
    runs.add(record({ checkpoint: new Uint8Array(1000 * kB) }), CONSTANTS);
    expect(runs.runs.map((r) => (r.checkpoint ? r.checkpoint.length / kB : 0))).toEqual([0, 0, 0, 1000]);
  });

  test('a bad record is refused in words and changes nothing', () => {
    const runs = new RunList();
    expect(() => runs.add(null, CONSTANTS)).toThrow('a finished run needs a record (an object)');
    expect(() => runs.add({ ...record(), config: { model: 'x' } }, CONSTANTS)).toThrow('a finished run needs its configuration (seed and model)');
    expect(() => runs.add({ ...record(), checkpoint: [1, 2] }, CONSTANTS)).toThrow('a finished run needs its checkpoint bytes, or null');
    expect(() => runs.add(record({ evaluations: [{ step: 1, lengthMean: NaN, returnMean: 0 }] }), CONSTANTS)).toThrow(
      'a finished run needs evaluation 1 with finite step, lengthMean and returnMean',
    );
    expect(() => runs.add({ ...record(), finished: { step: 3000, elapsed: 1, flight: { step: 1 } } }, CONSTANTS)).toThrow('a flight record with step and seconds');
    expect(runs.size).toBe(0);
    expect(runs.add(record(), CONSTANTS).id).toBe(1);
  });

  test('a run the worker could not keep a checkpoint or header of is listed, and says why it cannot be re-flown or downloaded', () => {
    const runs = new RunList();
    runs.add({ ...record(), checkpoint: null, header: null, keepError: 'out of memory' }, CONSTANTS);
    expect(runs.reflyRefusal(1, { state: 'idle' })).toBe('Run 1 cannot be re-flown: its checkpoint could not be kept (out of memory)');
    expect(() => runs.headerDownload(1)).toThrow('run 1 has no header to download (out of memory)');
  });

  test('overlays the chosen runs, oldest first, with labels and colours of their own', () => {
    const runs = new RunList();
    for (const seed of [1, 2, 3]) runs.add(record({ seed }), CONSTANTS);
    expect(runs.overlays()).toEqual([]);
    runs.setOverlay(3, true);
    runs.setOverlay(1, true);
    const overlays = runs.overlays();
    expect(overlays.map((o) => o.label)).toEqual(['run 1: TD3, crazyflie, seed 1', 'run 3: TD3, crazyflie, seed 3']);
    expect(overlays[0].length).toEqual({ x: [1500, 3000], y: [40, 120.4] });
    expect(overlays[0].ret).toEqual({ x: [1500, 3000], y: [-300, -150.6] });
    expect(overlays[0].color).not.toBe(overlays[1].color);
    runs.setOverlay(1, false);
    expect(runs.overlays().map((o) => o.id)).toEqual([3]);
    expect(() => runs.setOverlay(9, true)).toThrow('there is no run 9');
  });

  test('re-flying is refused in words while a run trains, is paused or its readiness suite flies', () => {
    const runs = new RunList();
    runs.add(record(), CONSTANTS);
    expect(runs.reflyRefusal(1, { state: 'finished' })).toBeNull();
    expect(runs.reflyRefusal(1, { state: 'idle' })).toBeNull();
    expect(runs.reflyRefusal(1, { state: 'running' })).toBe(
      'Run 1 was not re-flown: a run is training and re-flying would replace it; let it finish or press Reset first',
    );
    expect(runs.reflyRefusal(1, { state: 'paused' })).toMatch('a run is paused and re-flying would replace it');
    expect(runs.reflyRefusal(1, { state: 'finished', readinessFlying: true })).toMatch('the readiness suite is still flying');
    expect(runs.reflyRefusal(5, { state: 'idle' })).toBe('Run 5 cannot be re-flown: there is no run 5');
  });

  test('the readiness table replaces the header a run downloads again, under the same name', () => {
    const runs = new RunList();
    runs.add(record(), CONSTANTS);
    const before = runs.headerDownload(1);
    runs.setReadiness(1, '#ifndef ROTORLAB_POLICY_H\n * ready: 15 of 15 conditions pass', { ready: true });
    expect(runs.headerDownload(1)).toEqual({ name: before.name, text: '#ifndef ROTORLAB_POLICY_H\n * ready: 15 of 15 conditions pass' });
    expect(runs.get(1).readiness).toEqual({ ready: true });
    expect(() => runs.setReadiness(1, undefined, {})).toThrow('a header text is needed');
  });
});
