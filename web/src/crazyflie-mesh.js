// Crazyflie 2.x drones for three.js, body frame as in the simulator: x forward, y left,
// z up, rotors at (+-0.028, +-0.028) m in the X configuration:
//   r0 front-right, r1 back-right, r2 back-left, r3 front-left (core/quadrotor_model).
// Props spin about body z, each opposite to its yaw reaction torque.
//
// A whole fleet is three instanced draws (bodies, props, crash rings), not a dozen meshes
// per drone: without a GPU (headless, SwiftShader) every draw call costs CPU time the
// trainer needs too.
import * as THREE from 'three';

export const ROTOR_POSITIONS = Object.freeze([
  [0.028, -0.028],
  [-0.028, -0.028],
  [-0.028, 0.028],
  [0.028, 0.028],
]);
// Sign of each rotor's spin about +z (reaction torque directions -z, +z, -z, +z).
export const ROTOR_SPIN = Object.freeze([1, -1, 1, -1]);

const PROP_HEIGHT = 0.0068;
const COLORS = {
  pcb: new THREE.Color(0x1c2430),
  arm: new THREE.Color(0xe8e8e8),
  motor: new THREE.Color(0x555a60),
  battery: new THREE.Color(0x8a96a3),
  front: new THREE.Color(0xff3b30),
  prop: new THREE.Color(0xb9c3cf),
};

// Above this many drones a fleet draws each as one instance, props still
// (bodyWithPropsGeometry), at MANY_SCALE of its scale: at 2.5 times their size, drones
// 0.15 m apart would overlap.
export const MANY_DRONES = 16;
export const MANY_SCALE = 0.6;

// One part, placed, with its colour in every vertex (merged geometries keep no materials).
function part(geometry, color, { position = [0, 0, 0], rotation = [0, 0, 0] } = {}) {
  const g = geometry.toNonIndexed();
  g.rotateX(rotation[0]);
  g.rotateY(rotation[1]);
  g.rotateZ(rotation[2]);
  g.translate(...position);
  const n = g.attributes.position.count;
  const colors = new Float32Array(3 * n);
  for (let i = 0; i < n; ++i) color.toArray(colors, 3 * i);
  g.setAttribute('color', new THREE.BufferAttribute(colors, 3));
  g.deleteAttribute('uv');
  return g;
}

function merge(parts) {
  const count = parts.reduce((n, g) => n + g.attributes.position.count, 0);
  const merged = new THREE.BufferGeometry();
  for (const name of ['position', 'normal', 'color']) {
    const out = new Float32Array(3 * count);
    let at = 0;
    for (const g of parts) {
      out.set(g.attributes[name].array, at);
      at += g.attributes[name].array.length;
    }
    merged.setAttribute(name, new THREE.BufferAttribute(out, 3));
  }
  merged.computeBoundingSphere();
  return merged;
}

// Everything but the props: PCB, battery, the X of arms, motors, the red nose; `segments`
// round the motors and the nose.
export function bodyGeometry(segments = 10) {
  const parts = [
    part(new THREE.BoxGeometry(0.032, 0.032, 0.0025), COLORS.pcb),
    part(new THREE.BoxGeometry(0.026, 0.016, 0.007), COLORS.battery, { position: [0, 0, 0.005] }),
  ];
  const armLength = Math.hypot(0.056, 0.056);
  for (const angle of [Math.PI / 4, -Math.PI / 4]) {
    parts.push(part(new THREE.BoxGeometry(armLength, 0.004, 0.003), COLORS.arm, { rotation: [0, 0, angle] }));
  }
  for (const [x, y] of ROTOR_POSITIONS) {
    const color = x > 0 ? COLORS.front : COLORS.motor; // front motors red, as the LEDs
    parts.push(part(new THREE.CylinderGeometry(0.0035, 0.0035, 0.008, segments), color, { position: [x, y, 0.002], rotation: [Math.PI / 2, 0, 0] }));
  }
  // Front marker: an arrowhead on the nose (+x).
  parts.push(part(new THREE.ConeGeometry(0.005, 0.012, segments + 2), COLORS.front, { position: [0.024, 0, 0.003], rotation: [0, 0, -Math.PI / 2] }));
  return merge(parts);
}

// The body with its four props standing still, in one geometry and fewer facets: a large
// fleet's drone, drawn smaller (without a GPU every triangle and pixel is CPU time).
export function bodyWithPropsGeometry() {
  const body = bodyGeometry(5);
  const parts = [body];
  const m = new THREE.Matrix4();
  for (let i = 0; i < 4; ++i) {
    const g = part(propGeometry(), COLORS.prop);
    g.applyMatrix4(propLocalMatrix(i, i % 2 ? Math.PI / 4 : -Math.PI / 4, m));
    parts.push(g);
  }
  return merge(parts);
}

// One two-blade prop, a little pitched so the spin reads.
export function propGeometry() {
  const g = new THREE.BoxGeometry(0.046, 0.005, 0.0008);
  g.rotateX(0.15);
  return g;
}

// The body-frame transform of prop i turned by `angle`.
export function propLocalMatrix(i, angle, out = new THREE.Matrix4()) {
  const [x, y] = ROTOR_POSITIONS[i];
  out.makeRotationZ(angle);
  out.setPosition(x, y, PROP_HEIGHT);
  return out;
}

const FADED = new THREE.Color(0xb8bec7);

export class CrazyflieFleet {
  // `scale` enlarges the model so a 9 cm drone reads in a 1.2 m box (positions are not scaled).
  constructor(scene, { max = 8, scale = 2.5, colors = [0x2f80ed] } = {}) {
    this.max = max;
    this.scale = scale;
    this.count = 0;
    this.colors = colors.map((c) => new THREE.Color(c));
    this.bodies = new THREE.InstancedMesh(bodyGeometry(), new THREE.MeshLambertMaterial({ vertexColors: true }), max);
    this.whole = new THREE.InstancedMesh(bodyWithPropsGeometry(), this.bodies.material, max);
    this.many = false;
    this.props = new THREE.InstancedMesh(propGeometry(), new THREE.MeshLambertMaterial({ color: 0xffffff }), 4 * max);
    this.rings = new THREE.InstancedMesh(
      new THREE.RingGeometry(0.06, 0.075, 24),
      new THREE.MeshBasicMaterial({ color: 0xff3b30, side: THREE.DoubleSide, transparent: true, opacity: 0.8 }),
      max,
    );
    for (const mesh of [this.bodies, this.whole, this.props, this.rings]) {
      mesh.frustumCulled = false;
      mesh.count = 0;
      mesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
      scene.add(mesh);
    }
    for (let i = 0; i < 4 * max; ++i) this.props.setColorAt(i, this.colors[Math.floor(i / 4) % this.colors.length]);
    this.spin = new Float32Array(4 * max);
    this.crashed = new Uint8Array(max);
    this.crashedCount = 0;
    this.m = new THREE.Matrix4();
    this.local = new THREE.Matrix4();
    this.p = new THREE.Vector3();
    this.q = new THREE.Quaternion();
    this.s = new THREE.Vector3(scale, scale, scale);
  }

  setCount(n) {
    this.count = Math.min(n, this.max);
    this.many = this.count > MANY_DRONES;
    this.s.setScalar(this.drawnScale());
    this.bodies.count = this.many ? 0 : this.count;
    this.whole.count = this.many ? this.count : 0;
    this.props.count = this.many ? 0 : 4 * this.count;
    for (let d = 0; d < this.max; ++d) this.setCrashed(d, false);
    this.rings.count = 0;
  }

  // Pose of drone d: position [3], quaternion [w, x, y, z].
  setPose(d, position, quaternion) {
    this.p.set(position[0], position[1], position[2]);
    this.q.set(quaternion[1], quaternion[2], quaternion[3], quaternion[0]);
    this.m.compose(this.p, this.q, this.s);
    if (this.many) this.whole.setMatrixAt(d, this.m);
    else {
      this.bodies.setMatrixAt(d, this.m);
      for (let i = 0; i < 4; ++i) {
        propLocalMatrix(i, this.spin[4 * d + i], this.local);
        this.local.premultiply(this.m);
        this.props.setMatrixAt(4 * d + i, this.local);
      }
    }
    // The ring lies flat around a crashed drone, unscaled with it.
    if (this.crashed[d]) this.m.compose(this.p, this.q.identity(), this.s.set(1, 1, 1));
    else this.m.makeScale(0, 0, 0);
    this.rings.setMatrixAt(d, this.m);
    this.s.setScalar(this.drawnScale());
  }

  drawnScale() {
    return this.many ? this.scale * MANY_SCALE : this.scale;
  }

  // Advances drone d's props by `dtSim` simulated seconds at the rotors' speeds (RPM). The
  // visible rate is the true one slowed by `slowdown`: at ~14,500 RPM a prop turns 240
  // times a second, which any frame rate would alias into a standstill.
  spinProps(d, rpm, dtSim, slowdown = 40) {
    for (let i = 0; i < 4; ++i) {
      const k = 4 * d + i;
      this.spin[k] = (this.spin[k] + (ROTOR_SPIN[i] * ((rpm[i] / 60) * 2 * Math.PI * dtSim)) / slowdown) % (2 * Math.PI);
    }
  }

  // A drone that left the position box stays where it left, props faded, ringed in red.
  setCrashed(d, crashed) {
    const c = crashed ? 1 : 0;
    if (this.crashed[d] === c) return;
    this.crashed[d] = c;
    this.crashedCount += crashed ? 1 : -1;
    const color = crashed ? FADED : this.colors[d % this.colors.length];
    for (let i = 0; i < 4; ++i) this.props.setColorAt(4 * d + i, color);
    this.props.instanceColor.needsUpdate = true;
  }

  // After the poses of a frame are set. The rings are drawn only while a drone is down:
  // without a GPU even 64 empty (zero-scaled) transparent rings cost a third of a frame.
  commit() {
    this.rings.count = this.crashedCount > 0 ? this.count : 0;
    if (this.many) this.whole.instanceMatrix.needsUpdate = true;
    else {
      this.bodies.instanceMatrix.needsUpdate = true;
      this.props.instanceMatrix.needsUpdate = true;
    }
    this.rings.instanceMatrix.needsUpdate = true;
  }
}
