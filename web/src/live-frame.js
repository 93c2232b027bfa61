// Reading a live flight's frame (TrainerSession::live_frame, wasm/session.hpp): a header,
// then per drone a flight frame, its reference, whether it is down, its distance to its
// reference and its last push's outcome. Pure, so Jest checks it.

// PushState in core/control/live_flight.hpp, in its order.
export const PUSH_STATES = Object.freeze(['none', 'pushed', 'recovered', 'fell', 'unsettled']);

// layout: the module's constants.live ({header_values, drone_values}); frameValues: a
// flight frame's values (position 3, orientation w x y z 4, rotor speeds 4).
export function readLiveHeader(frame) {
  return {
    time: frame[0],
    setpoint: [frame[1], frame[2], frame[3]],
    centre: [frame[4], frame[5], frame[6]],
    drones: frame[7],
  };
}

// Drone d's values: {position, quaternion, rpm, reference, lost, distance, push}.
export function readLiveDrone(frame, d, layout, frameValues, out = {}) {
  const at = layout.header_values + d * layout.drone_values;
  out.position = frame.subarray(at, at + 3);
  out.quaternion = frame.subarray(at + 3, at + 7);
  out.rpm = frame.subarray(at + 7, at + 11);
  const k = at + frameValues;
  out.reference = frame.subarray(k, k + 3);
  out.lost = frame[k + 3] !== 0;
  out.distance = frame[k + 4];
  out.push = { state: PUSH_STATES[frame[k + 5]] ?? 'none', peakError: frame[k + 6], seconds: frame[k + 7] };
  return out;
}

// The mean distance of the flying drones to their references (m), and how many are down.
export function formationError(frame, layout, frameValues) {
  const { drones } = readLiveHeader(frame);
  let sum = 0;
  let flying = 0;
  for (let d = 0; d < drones; ++d) {
    const k = layout.header_values + d * layout.drone_values + frameValues;
    if (frame[k + 3] !== 0) continue;
    sum += frame[k + 4];
    flying += 1;
  }
  return { mean: flying ? sum / flying : NaN, flying, down: drones - flying };
}
