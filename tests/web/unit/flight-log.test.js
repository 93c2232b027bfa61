import { FLIGHT_LOG_COLUMNS, flightLogCsv, flightLogFileName, parseFlightLog } from '../../../web/src/flight-log.js';

const ROW = 15; // time, position 3, orientation 4, rotor speeds 4, reference 3

// Two drones, two samples each, drone-major as rl_live_log writes them.
function log() {
  const values = new Float32Array(2 * 2 * ROW);
  const put = (d, k, t, x) => values.set([t, x, 0.25, -0.1, 1, 0, 0, 0, 14000, 14001.25, 14002, 14003, x + 0.5, 0, 0.1], (d * 2 + k) * ROW);
  put(0, 0, 0, 0.1);
  put(0, 1, 0.01, 0.2);
  put(1, 0, 0, -0.3);
  put(1, 1, 0.01, -0.4);
  return values;
}

describe('flight log CSV', () => {
  test('has the columns of rotorlab track --log, one flight per drone, in its number formats', () => {
    const text = flightLogCsv(log(), { drones: 2, rowValues: ROW, seeds: [1, 2] });
    const lines = text.trimEnd().split('\n');
    expect(lines[0]).toBe('seed,t,x,y,z,qw,qx,qy,qz,rpm1,rpm2,rpm3,rpm4,x_ref,y_ref,z_ref');
    expect(lines).toHaveLength(5);
    // As track's printf: %zu,%.2f, %.5f position, %.6f quaternion, %.1f rpm, %.5f reference.
    expect(lines[1]).toBe('1,0.00,0.10000,0.25000,-0.10000,1.000000,0.000000,0.000000,0.000000,14000.0,14001.2,14002.0,14003.0,0.60000,0.00000,0.10000');
    expect(lines[3].startsWith('2,0.00,-0.30000,')).toBe(true);
    expect(lines[4].startsWith('2,0.01,-0.40000,')).toBe(true);
    expect(text.endsWith('\n')).toBe(true);
  });

  test('rounds an exact tie to even, as printf does', () => {
    const values = new Float32Array(ROW);
    values.set([0.125, 0, 0, 0, 1, 0, 0, 0, 14001.25, 14001.75, -0.25, 2.5, 0, 0, 0]);
    const line = flightLogCsv(values, { drones: 1, rowValues: ROW, seeds: [1] }).split('\n')[1];
    expect(line).toBe('1,0.12,0.00000,0.00000,0.00000,1.000000,0.000000,0.000000,0.000000,14001.2,14001.8,-0.2,2.5,0.00000,0.00000,0.00000');
  });

  test('reads back as numbers under the documented columns', () => {
    const { columns, rows } = parseFlightLog(flightLogCsv(log(), { drones: 2, rowValues: ROW, seeds: [7, 8] }));
    expect(columns).toEqual([...FLIGHT_LOG_COLUMNS]);
    expect(rows).toHaveLength(4);
    expect(rows[2][0]).toBe(8);
    expect(rows[1][columns.indexOf('x')]).toBeCloseTo(0.2, 5);
    expect(rows[1][columns.indexOf('x_ref')]).toBeCloseTo(0.7, 5);
  });

  test('refuses a log that is not whole samples, or lacks seeds, in words', () => {
    expect(() => flightLogCsv(new Float32Array(ROW + 1), { drones: 1, rowValues: ROW, seeds: [1] })).toThrow('not whole samples');
    expect(() => flightLogCsv(log(), { drones: 2, rowValues: ROW, seeds: [1] })).toThrow('one seed per drone');
    expect(() => flightLogCsv(log(), { drones: 0, rowValues: ROW, seeds: [] })).toThrow('at least one drone');
    expect(() => flightLogCsv(log(), { drones: 2, rowValues: 11, seeds: [1, 2] })).toThrow('has 15 values');
    expect(() => parseFlightLog('seed,t\n1,x\n')).toThrow('line 2');
  });

  test('is named after the run', () => {
    expect(flightLogFileName(3, 41200)).toBe('rotorlab_flight_seed3_41k.csv');
  });
});
