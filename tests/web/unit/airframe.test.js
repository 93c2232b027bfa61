// The airframe picker's arithmetic (web/src/airframe.js) against the presets' own numbers
// (the core computes the same in `rotorlab model list`).
import fs from 'node:fs';
import path from 'node:path';

import { airframeFacts, armLength, hoverRpm, meshScale, parseAirframeFile } from '../../../web/src/airframe.js';

const preset = (name) => JSON.parse(fs.readFileSync(path.join(import.meta.dirname, '../../../models', `${name}.json`), 'utf8'));

describe('airframe', () => {
  test('the Brushless is drawn 1.26 times the Crazyflie 2.x, which is drawn as the mesh', () => {
    expect(meshScale(preset('crazyflie'))).toBeCloseTo(1, 6);
    expect(armLength(preset('crazyflie_brushless'))).toBeCloseTo(0.05, 5);
    expect(meshScale(preset('crazyflie_brushless'))).toBeCloseTo(0.05 / 0.0396, 2);
  });

  test('hover: thrust equals weight', () => {
    for (const name of ['crazyflie', 'crazyflie_brushless']) {
      const m = preset(name);
      const w = hoverRpm(m);
      const [k0, k1, k2] = m.thrust_curve;
      expect(4 * (k0 + k1 * w + k2 * w * w)).toBeCloseTo(m.mass * 9.81, 10);
    }
    expect(hoverRpm(preset('crazyflie'))).toBeCloseTo(14476, 0);
  });

  test('shows the numbers that tell airframes apart', () => {
    const facts = Object.fromEntries(airframeFacts(preset('crazyflie_brushless')));
    expect(facts.Mass).toBe('43.4 g');
    expect(facts['Arm (centre to rotor)']).toBe('50.0 mm');
    expect(facts['Rotor speed']).toBe('7327–21662 RPM, hover 15897');
    expect(facts['Thrust to weight']).toBe('1.88');
    expect(facts['Motor time constant']).toBe('65 ms');
    expect(Object.fromEntries(airframeFacts(preset('crazyflie')))['Thrust to weight']).toBe('2.25');
  });

  test('a file that is not one JSON object is refused in words', () => {
    expect(() => parseAirframeFile('{"mass": ', 'mine.json')).toThrow('mine.json is not JSON');
    expect(() => parseAirframeFile('[1, 2]', 'mine.json')).toThrow('mine.json must hold one model object');
    expect(parseAirframeFile('{"name": "x"}', 'x.json')).toEqual({ name: 'x' });
  });
});
