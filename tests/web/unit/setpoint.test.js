import { KEY_SPEED, Setpoint, clampSetpoint, gamepadVelocity, gamepadsVelocity, isSteeringKey, keysVelocity } from '../../../web/src/setpoint.js';

describe('setpoint', () => {
  test('a click inside the grid is taken as it is, one outside is brought in and said so', () => {
    expect(clampSetpoint([0.3, -0.2, 0.1])).toEqual({ position: [0.3, -0.2, 0.1], clamped: false });
    expect(clampSetpoint([3, -2, 0.9])).toEqual({ position: [1.2, -1.2, 0.5], clamped: true });
    expect(() => clampSetpoint([NaN, 0, 0])).toThrow('three finite numbers');
    expect(() => clampSetpoint([0, 0])).toThrow('three finite numbers');
  });

  test('keys: arrows and WASD in the plane, Q and E for height; opposite keys cancel; a diagonal is no faster', () => {
    expect(keysVelocity(['ArrowUp'])).toEqual([0, KEY_SPEED, 0]);
    expect(keysVelocity(['KeyD'])).toEqual([KEY_SPEED, 0, 0]);
    expect(keysVelocity(['KeyE'])).toEqual([0, 0, KEY_SPEED]);
    expect(keysVelocity(['ArrowLeft', 'KeyD'])).toEqual([0, 0, 0]);
    const diagonal = keysVelocity(['KeyW', 'KeyD']);
    expect(Math.hypot(...diagonal)).toBeCloseTo(KEY_SPEED);
    expect(isSteeringKey('KeyW')).toBe(true);
    expect(isSteeringKey('KeyX')).toBe(false);
  });

  test('held keys move it at their speed for the time that passed, inside the grid', () => {
    const s = new Setpoint();
    expect(s.press('ArrowRight')).toBe(true);
    expect(s.press('Enter')).toBe(false);
    expect(s.advance(0.1)).toBe(true);
    expect(s.position[0]).toBeCloseTo(0.1 * KEY_SPEED);
    // A long pause moves it no more than a tenth of a second's worth.
    s.advance(5);
    expect(s.position[0]).toBeCloseTo(0.2 * KEY_SPEED);
    for (let i = 0; i < 100; ++i) s.advance(0.1);
    expect(s.position[0]).toBe(1.2);
    expect(s.advance(0.1)).toBe(false); // at the edge it stays
    s.release('ArrowRight');
    expect(s.advance(0.1)).toBe(false);
    s.home();
    expect(s.position).toEqual([0, 0, 0]);
  });

  test('a gamepad: left stick in the plane, right stick up for height, a stick at rest is still', () => {
    const pad = (axes) => ({ connected: true, axes });
    expect(gamepadVelocity(pad([1, 0, 0, 0]))).toEqual([0.8, -0, -0]);
    expect(gamepadVelocity(pad([0, -1, 0, -0.5]))).toEqual([0, 0.8, 0.4]);
    expect(gamepadVelocity(pad([0.1, -0.1, 0, 0.05]))).toEqual([0, -0, -0]);
    expect(gamepadVelocity(pad([NaN, 'x']))).toEqual([0, -0, -0]);
    expect(gamepadVelocity({ connected: false, axes: [1, 1, 1, 1] })).toEqual([0, 0, 0]);
    expect(gamepadsVelocity([null, pad([0, 0, 0, 0]), pad([-1, 0, 0, 0])])).toEqual([-0.8, -0, -0]);
    expect(gamepadsVelocity(undefined)).toEqual([0, 0, 0]);
    const s = new Setpoint();
    expect(s.advance(0.05, gamepadVelocity(pad([0, -1, 0, 0])))).toBe(true);
    expect(s.position[1]).toBeCloseTo(0.04);
  });

  test('the height box sets z and keeps x and y', () => {
    const s = new Setpoint();
    s.moveTo([0.5, 0.5, 0]);
    expect(s.setHeight(0.2)).toEqual({ position: [0.5, 0.5, 0.2], clamped: false });
    expect(s.setHeight(2).clamped).toBe(true);
    expect(s.position[2]).toBe(0.5);
  });
});
