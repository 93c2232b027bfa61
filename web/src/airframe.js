// The airframe a run trains for: one of the core's presets (the module's
// constants.model_presets, models/*.json) or a model JSON file the person gives, which the
// core's strict loader checks (worker 'check-model'). Pure functions: tested in Jest.

// The Crazyflie 2.x's arm (centre to rotor, m): the 3D model is drawn for it and scaled by
// an airframe's own arm.
export const MESH_ARM_M = Math.hypot(0.028, 0.028);

export function armLength(model) {
  return Math.max(...model.rotors.map((r) => Math.hypot(r.position[0], r.position[1])));
}

// How much larger than the Crazyflie 2.x mesh an airframe is drawn.
export function meshScale(model) {
  return armLength(model) / MESH_ARM_M;
}

function thrust(model, rpm) {
  const [k0, k1, k2] = model.thrust_curve;
  return k0 + k1 * rpm + k2 * rpm * rpm;
}

// The hover speed per rotor (body-z thrust equals the weight): the positive root of the curve.
export function hoverRpm(model) {
  const g = Math.hypot(...model.gravity);
  const lift = model.rotors.reduce((sum, r) => sum + r.thrust_direction[2], 0);
  const f = (model.mass * g) / lift;
  const [k0, k1, k2] = model.thrust_curve;
  if (k2 === 0) return (f - k0) / k1;
  return (-k1 + Math.sqrt(k1 * k1 - 4 * k2 * (k0 - f))) / (2 * k2);
}

// The numbers the page shows for an airframe, as label/value pairs.
export function airframeFacts(model) {
  const g = Math.hypot(...model.gravity);
  const [rpmMin, rpmMax] = model.rpm_range;
  const i = model.inertia;
  const toWeight = model.rotors.reduce((sum, r) => sum + r.thrust_direction[2], 0) * thrust(model, rpmMax) / (model.mass * g);
  return [
    ['Mass', `${(model.mass * 1000).toFixed(1)} g`],
    ['Arm (centre to rotor)', `${(armLength(model) * 1000).toFixed(1)} mm`],
    ['Inertia (diagonal)', `${[i[0][0], i[1][1], i[2][2]].map((x) => (x * 1e6).toFixed(2)).join(', ')} g cm²`],
    ['Rotor speed', `${rpmMin.toFixed(0)}–${rpmMax.toFixed(0)} RPM, hover ${hoverRpm(model).toFixed(0)}`],
    ['Thrust to weight', toWeight.toFixed(2)],
    ['Motor time constant', `${(model.motor_time_constant * 1000).toFixed(0)} ms`],
  ];
}

// The text of an airframe file as a model object, or a RangeError in words (the core then
// checks every field).
export function parseAirframeFile(text, fileName) {
  let value;
  try {
    value = JSON.parse(text);
  } catch (e) {
    throw new RangeError(`${fileName} is not JSON (${e.message})`);
  }
  if (value === null || typeof value !== 'object' || Array.isArray(value)) throw new RangeError(`${fileName} must hold one model object`);
  return value;
}
