// The live flight's log as CSV, in the columns and number formats of `rotorlab track --log`
// (core/cli/track_command.cpp), one flight per drone: `seed` is the drone's noise seed (the
// flight's seed plus the drone's index, LiveFlight::seed), `t` the seconds it has flown.
// Pure, so Jest checks it.

export const FLIGHT_LOG_COLUMNS = Object.freeze([
  'seed', 't', 'x', 'y', 'z', 'qw', 'qx', 'qy', 'qz', 'rpm1', 'rpm2', 'rpm3', 'rpm4', 'x_ref', 'y_ref', 'z_ref',
]);
// Decimals per value column after seed, as track's printf formats them.
const DECIMALS = [2, 5, 5, 5, 6, 6, 6, 6, 1, 1, 1, 1, 5, 5, 5];

// values: drones x samples x rowValues floats, drone-major (rl_live_log): per sample the
// time, then position, orientation, rotor speeds and reference. seeds: one per drone.
export function flightLogCsv(values, { drones, rowValues, seeds }) {
  if (!Number.isInteger(drones) || drones < 1) throw new RangeError('the flight log needs at least one drone');
  if (rowValues !== DECIMALS.length) throw new RangeError(`a flight log row has ${DECIMALS.length} values, not ${rowValues}`);
  if (values.length % (drones * rowValues) !== 0) throw new RangeError('the flight log is not whole samples of every drone');
  if (!seeds || seeds.length !== drones) throw new RangeError('the flight log needs one seed per drone');
  const samples = values.length / (drones * rowValues);
  const lines = [FLIGHT_LOG_COLUMNS.join(',')];
  const row = new Array(FLIGHT_LOG_COLUMNS.length);
  for (let d = 0; d < drones; ++d) {
    row[0] = String(seeds[d]);
    for (let k = 0; k < samples; ++k) {
      const at = (d * samples + k) * rowValues;
      for (let i = 0; i < rowValues; ++i) row[1 + i] = fixed(values[at + i], DECIMALS[i]);
      lines.push(row.join(','));
    }
  }
  return `${lines.join('\n')}\n`;
}

// printf's %.Nf. toFixed rounds an exact tie away from zero where C rounds it to even, and
// float rotor speeds hold exact ties (14001.25) often; those are rounded to even here.
function fixed(v, decimals) {
  if (!Number.isFinite(v)) return v > 0 ? 'inf' : v < 0 ? '-inf' : 'nan';
  const scale = 10 ** decimals;
  const scaled = v * scale;
  if (Math.abs(scaled) < 2 ** 52 && scaled - Math.trunc(scaled) === Math.sign(scaled) * 0.5) {
    const even = 2 * Math.round(scaled / 2);
    return (even / scale).toFixed(decimals);
  }
  return v.toFixed(decimals);
}

// A log's CSV text read back: {columns, rows (arrays of numbers)}; throws naming a bad line.
export function parseFlightLog(text) {
  const lines = text.trimEnd().split('\n');
  const columns = lines[0].split(',');
  const rows = lines.slice(1).map((line, i) => {
    const cells = line.split(',').map(Number);
    if (cells.length !== columns.length || cells.some((c) => Number.isNaN(c))) throw new Error(`flight log line ${i + 2} is not ${columns.length} numbers`);
    return cells;
  });
  return { columns, rows };
}

export function flightLogFileName(seed, step) {
  return `rotorlab_flight_seed${seed}_${Math.round(step / 1000)}k.csv`;
}
