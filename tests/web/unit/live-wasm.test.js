// The live flight through the WebAssembly module's JavaScript API, in Node: the frame the
// worker posts, a setpoint, a push, the log, and bad values refused in words.
import { loadWasm } from '../helpers.mjs';
import { moduleConstants, WasmTrainer } from '../../../web/src/wasm-api.js';
import { formationError, readLiveDrone, readLiveHeader } from '../../../web/src/live-frame.js';
import { flightLogCsv, parseFlightLog } from '../../../web/src/flight-log.js';

let m;
let t;
beforeAll(async () => {
  m = await loadWasm();
  t = WasmTrainer.create(m, { seed: 1, total_steps: 2000 });
});
afterAll(() => t && t.destroy());

describe('live flight in the module', () => {
  test('flies N drones from their places and posts a frame of the documented layout', () => {
    const c = moduleConstants(m);
    t.startLive(6, 0.2, 1);
    const f0 = t.liveFrame();
    expect(f0).toHaveLength(c.live.header_values + 6 * c.live.drone_values);
    expect(readLiveHeader(f0)).toMatchObject({ time: 0, drones: 6 });
    // 3 x 2 formation 0.2 m apart: drone 0 at (-0.2, -0.1, 0), level, at its place.
    const d0 = readLiveDrone(f0, 0, c.live, c.frame_values);
    expect(Array.from(d0.reference)).toEqual([-0.2, -0.1, 0].map(Math.fround));
    expect(Array.from(d0.position)).toEqual(Array.from(d0.reference));
    expect(Array.from(d0.quaternion)).toEqual([1, 0, 0, 0]);
    expect(d0.distance).toBeLessThan(1e-6); // its reference in double, the frame in float
    t.setLiveSetpoint([0.3, 0, 0]);
    t.advanceLive(10);
    const f1 = t.liveFrame();
    const h = readLiveHeader(f1);
    expect(h.time).toBeCloseTo(0.1, 5);
    expect(Array.from(h.setpoint)).toEqual([0.3, 0, 0].map(Math.fround));
    expect(h.centre[0]).toBeCloseTo(0.0055, 5); // from rest at 1 m/s^2: 10 ms at 0.01, 0.02, ..., 0.1 m/s
    expect(formationError(f1, c.live, c.frame_values).mean).toBeGreaterThan(0);
  });

  test('a push is followed; the log has every drone since the start', () => {
    const c = moduleConstants(m);
    t.pushLive(2, [1, 0, 0], [0, 0, 0], 0.1);
    t.advanceLive(1);
    expect(readLiveDrone(t.liveFrame(), 2, c.live, c.frame_values).push.state).toMatch(/pushed|fell/);
    const values = t.liveLog();
    expect(values.length).toBe(6 * 12 * c.live.log_row_values); // the start and 11 steps
    const { columns, rows } = parseFlightLog(flightLogCsv(values, { drones: 6, rowValues: c.live.log_row_values, seeds: [1, 2, 3, 4, 5, 6] }));
    expect(columns[0]).toBe('seed');
    expect(rows).toHaveLength(72);
    expect(rows[12][0]).toBe(2);
    expect(rows[11][1]).toBeCloseTo(0.11, 5);
  });

  test('refuses bad values in words and keeps flying', () => {
    expect(() => t.setLiveSetpoint([0, 0, 9])).toThrow('within 5');
    expect(() => t.setLiveSetpoint([NaN, 0, 0])).toThrow('finite');
    expect(() => t.pushLive(6, [1, 0, 0], [0, 0, 0], 0.1)).toThrow('there is no drone 6 (0 to 5)');
    expect(() => t.pushLive(0, [0, 0, 0], [100, 0, 0], 0.1)).toThrow('at most');
    expect(() => t.advanceLive(5000)).toThrow('0 to 1000 steps');
    expect(() => t.startLive(65, 0.1, 1)).toThrow('1 to 64 drones');
    t.advanceLive(1);
    expect(readLiveHeader(t.liveFrame()).drones).toBe(6); // the old flight stays after a refused start
    t.stopLive();
    expect(() => t.liveFrame()).toThrow('no live flight');
    expect(() => t.advanceLive(1)).toThrow('no live flight');
  });
});
