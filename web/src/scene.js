// The 3D view: ground grid and axes, the position box, the target, drones flying the
// worker's rollouts of the current policy with their trails, the figure-eight view, and
// the live flight (drones posed from the worker's frames, the setpoint they fly to, picking
// a point on the grid or a drone).
// World frame as in the simulator: z up, target at the origin.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

import { CrazyflieFleet } from './crazyflie-mesh.js';
import { FramePacer } from './frame-pacer.js';
import { readLiveDrone, readLiveHeader } from './live-frame.js';
import { PlaybackClock, duration, sample } from './playback.js';

const DRONE_COLORS = [0x2f80ed, 0xf2994a, 0x27ae60, 0x9b51e0, 0xeb5757, 0x56ccf2, 0xf2c94c, 0x6fcf97];
const TRAIL_POINTS = 150;
const MAX_DRONES = 64; // the live flight's most (core/control/live_flight.hpp); trails for the first colours only
const PICK_RADIUS = 0.08; // m from a drone's centre that a click still picks it
// The software-rendered view's frame rate: the 30 frames/s the page promises, and three to
// spare for a stall whose frames are made up only in the next second.
const SOFTWARE_FPS = 33;

function trailLine(color) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(TRAIL_POINTS * 3), 3));
  geometry.setDrawRange(0, 0);
  const line = new THREE.Line(geometry, new THREE.LineBasicMaterial({ color, transparent: true, opacity: 0.8 }));
  line.frustumCulled = false;
  return line;
}

// Whether WebGL runs on the CPU here.
export function softwareRenderer() {
  try {
    const gl = document.createElement('canvas').getContext('webgl2') || document.createElement('canvas').getContext('webgl');
    if (!gl) return true;
    const info = gl.getExtension('WEBGL_debug_renderer_info');
    const name = info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
    gl.getExtension('WEBGL_lose_context')?.loseContext();
    return /swiftshader|llvmpipe|softpipe|software/i.test(String(name));
  } catch {
    return false;
  }
}

export class FlightScene {
  constructor(container, { droneScale = 2.5, positionLimit = 0.6, antialias, pixelRatio, maxFps } = {}) {
    this.container = container;
    this.droneScale = droneScale;
    this.clock = new PlaybackClock(1);
    this.flight = null; // what is playing
    this.next = null; // what plays when it ends
    this.mode = 'hover'; // or 'figure-eight'
    this.needNext = null; // callback: the flight is about to end, compute another
    this.asked = false;
    this.frameTimes = [];
    this.frames = 0;
    this.trails = [];
    this.droneCount = 0;
    this.sampleOut = { position: [0, 0, 0], quaternion: [1, 0, 0, 0], rpm: [0, 0, 0, 0] };

    // A software rasteriser (SwiftShader, llvmpipe: headless, or no GPU) pays for every
    // multisampled pixel on the CPU the trainer needs too; it draws without antialiasing.
    this.software = softwareRenderer();
    this.renderer = new THREE.WebGLRenderer({ antialias: antialias ?? !this.software });
    this.renderer.setPixelRatio(pixelRatio ?? Math.min(globalThis.devicePixelRatio || 1, this.software ? 1 : 2));
    this.renderer.debug.checkShaderErrors = false; // no synchronous wait for each shader compile
    // Without a GPU every frame is drawn, read back and composited on the CPU the trainer
    // needs (docs/results.md, "Browser trainer"): there the view is drawn at SOFTWARE_FPS,
    // not 60 (maxFps 0 lifts the cap).
    this.pacer = new FramePacer(maxFps ?? (this.software ? SOFTWARE_FPS : 0));
    this.renderer.setClearColor(0xf4f6f9);
    container.appendChild(this.renderer.domElement);
    this.renderer.domElement.setAttribute('aria-label', '3D view of the drones flying the current policy');
    this.renderer.domElement.setAttribute('role', 'img');

    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.01, 50);
    this.camera.up.set(0, 0, 1);
    this.camera.position.set(1.5, -1.7, 1.0);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0, 0, 0);
    this.controls.enableDamping = true;
    this.controls.update();

    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8f99, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(2, -1, 4);
    this.scene.add(sun);

    // Ground grid (10 cm squares) at the bottom of the position box, axes at the target.
    this.ground = new THREE.GridHelper(2.4, 24, 0x9aa4b2, 0xd5dae1);
    this.ground.rotation.x = Math.PI / 2;
    this.ground.position.z = -positionLimit;
    this.scene.add(this.ground);
    const axes = new THREE.AxesHelper(0.25);
    this.scene.add(axes);
    this.box = new THREE.LineSegments(
      new THREE.EdgesGeometry(new THREE.BoxGeometry(2 * positionLimit, 2 * positionLimit, 2 * positionLimit)),
      new THREE.LineBasicMaterial({ color: 0xb0b8c4, transparent: true, opacity: 0.6 }),
    );
    this.scene.add(this.box);
    this.target = new THREE.Group();
    this.target.add(new THREE.Mesh(new THREE.SphereGeometry(0.012, 16, 12), new THREE.MeshBasicMaterial({ color: 0x27ae60 })));
    const ring = new THREE.Mesh(
      new THREE.RingGeometry(0.03, 0.036, 32),
      new THREE.MeshBasicMaterial({ color: 0x27ae60, side: THREE.DoubleSide }),
    );
    this.target.add(ring);
    this.scene.add(this.target);

    // Figure-eight: the reference curve and a marker moving along it.
    this.referenceLine = null;
    this.referenceMarker = new THREE.Mesh(
      new THREE.SphereGeometry(0.02, 16, 12),
      new THREE.MeshBasicMaterial({ color: 0x27ae60, transparent: true, opacity: 0.8 }),
    );
    this.referenceMarker.visible = false;
    this.scene.add(this.referenceMarker);

    this.fleet = new CrazyflieFleet(this.scene, { max: MAX_DRONES, scale: droneScale, colors: DRONE_COLORS });
    this.liveFrame = null; // the live flight's last frame (live-frame.js)
    this.liveLayout = null; // {layout, frameValues}
    this.liveOut = {};
    this.raycaster = new THREE.Raycaster();
    this.pointer = new THREE.Vector2();
    this.plane = new THREE.Plane(new THREE.Vector3(0, 0, 1), 0);
    this.hit = new THREE.Vector3();
    // The setpoint's shadow on the floor: where it is in the plane reads at any height.
    this.setpointFloor = new THREE.Mesh(
      new THREE.RingGeometry(0.04, 0.05, 32),
      new THREE.MeshBasicMaterial({ color: 0x27ae60, side: THREE.DoubleSide, transparent: true, opacity: 0.5 }),
    );
    this.setpointFloor.position.z = -positionLimit + 0.001;
    this.setpointFloor.visible = false;
    this.scene.add(this.setpointFloor);
    this.setDroneCount(1);
    this.placeIdle();

    this.resize();
    if (typeof ResizeObserver !== 'undefined') {
      this.resizeObserver = new ResizeObserver(() => this.resize());
      this.resizeObserver.observe(container);
    }
    this.last = performance.now();
    this.animate = this.animate.bind(this);
    this.running = true;
    requestAnimationFrame(this.animate);
  }

  // The airframe's size relative to the Crazyflie 2.x mesh (airframe.js meshScale): drawn
  // droneScale times its own size.
  setAirframeScale(ratio) {
    this.fleet.scale = this.droneScale * ratio;
    this.fleet.s.setScalar(this.fleet.drawnScale());
  }

  setDroneCount(n) {
    n = Math.min(n, MAX_DRONES);
    const trails = this.mode === 'live' ? 0 : Math.min(n, DRONE_COLORS.length);
    while (this.trails.length < trails) {
      const trail = trailLine(DRONE_COLORS[this.trails.length]);
      this.scene.add(trail);
      this.trails.push(trail);
    }
    this.trails.forEach((t, i) => {
      t.visible = i < trails;
    });
    this.droneCount = n;
    this.fleet.setCount(n);
  }

  // Before any flight: one drone resting on the target.
  placeIdle() {
    this.flight = null;
    this.next = null;
    this.setDroneCount(1);
    this.fleet.setPose(0, [0, 0, 0], [1, 0, 0, 0]);
    this.fleet.commit();
    this.trails[0].geometry.setDrawRange(0, 0);
  }

  reset() {
    this.setMode('hover');
    this.placeIdle();
  }

  setSpeed(speed) {
    this.clock.speed = speed;
  }

  setMode(mode) {
    this.mode = mode;
    const tracking = mode === 'figure-eight';
    this.box.visible = !tracking;
    this.target.visible = !tracking;
    this.referenceMarker.visible = tracking;
    if (this.referenceLine) this.referenceLine.visible = tracking;
    this.setpointFloor.visible = mode === 'live';
    if (mode !== 'live') {
      this.liveFrame = null;
      this.target.position.set(0, 0, 0);
    } else {
      this.flight = null;
      this.next = null;
      for (const t of this.trails) t.visible = false;
    }
  }

  // The live flight's newest frame (the worker's live-frame event); drawn on the next tick.
  showLive(frame, layout, frameValues) {
    if (this.mode !== 'live') this.setMode('live');
    this.liveFrame = frame;
    this.liveLayout = { layout, frameValues };
  }

  updateLive(dtSim) {
    const frame = this.liveFrame;
    if (!frame) return;
    const { layout, frameValues } = this.liveLayout;
    const header = readLiveHeader(frame);
    if (this.fleet.count !== header.drones) this.setDroneCount(header.drones);
    const out = this.liveOut;
    for (let d = 0; d < header.drones; ++d) {
      const s = readLiveDrone(frame, d, layout, frameValues, out);
      if (!s.lost) this.fleet.spinProps(d, s.rpm, dtSim);
      this.fleet.setCrashed(d, s.lost);
      this.fleet.setPose(d, s.position, s.quaternion);
    }
    this.fleet.commit();
    const [x, y, z] = header.setpoint;
    this.target.position.set(x, y, z);
    this.setpointFloor.position.x = x;
    this.setpointFloor.position.y = y;
  }

  // The ray under a point of the page (clientX, clientY).
  rayAt(clientX, clientY) {
    const r = this.renderer.domElement.getBoundingClientRect();
    this.pointer.set(((clientX - r.left) / r.width) * 2 - 1, -((clientY - r.top) / r.height) * 2 + 1);
    this.raycaster.setFromCamera(this.pointer, this.camera);
    return this.raycaster.ray;
  }

  // Where the ray under (clientX, clientY) meets the horizontal plane at height z: [x, y, z],
  // or null when it does not (a click on the sky, or behind the camera).
  pointOnPlane(clientX, clientY, z) {
    const ray = this.rayAt(clientX, clientY);
    this.plane.constant = -z;
    const p = ray.intersectPlane(this.plane, this.hit);
    return p ? [p.x, p.y, z] : null;
  }

  // The live drone under (clientX, clientY): the nearest to the camera within PICK_RADIUS of
  // the ray, or -1.
  droneAt(clientX, clientY) {
    const frame = this.liveFrame;
    if (!frame || this.mode !== 'live') return -1;
    const ray = this.rayAt(clientX, clientY);
    const { layout, frameValues } = this.liveLayout;
    const p = new THREE.Vector3();
    let best = -1;
    let bestAlong = Infinity;
    for (let d = 0; d < readLiveHeader(frame).drones; ++d) {
      const s = readLiveDrone(frame, d, layout, frameValues, this.liveOut);
      if (s.lost) continue;
      p.set(s.position[0], s.position[1], s.position[2]);
      const along = p.clone().sub(ray.origin).dot(ray.direction);
      if (along > 0 && ray.distanceToPoint(p) <= PICK_RADIUS && along < bestAlong) {
        best = d;
        bestAlong = along;
      }
    }
    return best;
  }

  // Where on the page a world point is drawn (clientX, clientY): for the tests and the benchmark.
  screenPoint([x, y, z]) {
    const v = new THREE.Vector3(x, y, z).project(this.camera);
    const r = this.renderer.domElement.getBoundingClientRect();
    return [r.left + ((v.x + 1) / 2) * r.width, r.top + ((1 - v.y) / 2) * r.height];
  }

  // A rollout of the current policy ({drones, steps, lengths, frames, dt}). Plays at once
  // if nothing is playing (or the current flight is over), else when the current ends.
  showFlights(flight) {
    if (this.mode !== 'hover') {
      this.next = null;
      return;
    }
    if (!this.flight || this.clock.time >= duration(this.flight)) this.play(flight);
    else this.next = flight;
  }

  play(flight) {
    this.flight = flight;
    this.next = null;
    this.asked = false;
    this.clock.restart();
    this.setDroneCount(flight.drones);
    for (const trail of this.trails) trail.geometry.setDrawRange(0, 0);
  }

  // The figure-eight result: one drone, the reference curve; loops until the mode changes.
  showTracking(result) {
    this.setMode('figure-eight');
    if (this.referenceLine) {
      this.scene.remove(this.referenceLine);
      this.referenceLine.geometry.dispose();
    }
    const ref = result.reference;
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(Float32Array.from(ref), 3));
    this.referenceLine = new THREE.Line(
      geometry,
      new THREE.LineDashedMaterial({ color: 0x27ae60, dashSize: 0.04, gapSize: 0.025 }),
    );
    this.referenceLine.computeLineDistances();
    this.scene.add(this.referenceLine);
    this.trackingReference = ref;
    this.play({ ...result.flight, dt: result.dt, frameValues: result.frameValues });
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.renderer.domElement.style.width = '100%';
    this.renderer.domElement.style.height = '100%';
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  updateDrones(dtSim) {
    const f = this.flight;
    if (!f) return;
    const out = this.sampleOut;
    for (let d = 0; d < f.drones; ++d) {
      const s = sample(f, d, this.clock.time, out);
      if (!s.crashed && !s.done) this.fleet.spinProps(d, s.rpm, dtSim);
      this.fleet.setCrashed(d, s.crashed);
      this.fleet.setPose(d, s.position, s.quaternion);
      if (d < this.trails.length && this.trails[d].visible) this.updateTrail(d, s.frame);
    }
    this.fleet.commit();
    if (this.mode === 'figure-eight' && this.trackingReference) {
      const i = Math.min(Math.floor(this.clock.time / f.dt), f.steps) * 3;
      const r = this.trackingReference;
      this.referenceMarker.position.set(r[i], r[i + 1], r[i + 2]);
    }
  }

  updateTrail(d, frame) {
    const f = this.flight;
    const geometry = this.trails[d].geometry;
    const positions = geometry.attributes.position.array;
    const start = Math.max(0, frame - TRAIL_POINTS + 1);
    const frames = f.steps + 1;
    let n = 0;
    for (let t = start; t <= frame; ++t, ++n) {
      const k = (d * frames + t) * f.frameValues;
      positions[3 * n] = f.frames[k];
      positions[3 * n + 1] = f.frames[k + 1];
      positions[3 * n + 2] = f.frames[k + 2];
    }
    geometry.attributes.position.needsUpdate = true;
    geometry.setDrawRange(0, n);
  }

  animate(now) {
    if (!this.running) return;
    requestAnimationFrame(this.animate);
    if (!this.pacer.draws(now)) return;
    const real = (now - this.last) / 1000;
    this.last = now;
    this.frames += 1;
    this.frameTimes.push(now);
    while (this.frameTimes.length > 2 && now - this.frameTimes[0] > 1000) this.frameTimes.shift();

    const dtSim = this.clock.advance(real);
    if (this.flight) {
      const end = duration(this.flight);
      if (this.mode === 'hover') {
        // Ask for the next flight a second ahead, so it is there when this one ends.
        if (!this.asked && this.clock.time >= end - 1 && this.needNext) {
          this.asked = true;
          this.needNext();
        }
        if (this.clock.time >= end + 0.5 && this.next) this.play(this.next);
      } else if (this.clock.time >= end + 1) {
        this.play(this.flight); // the figure-eight loops
      }
    }
    if (this.mode === 'live') this.updateLive(dtSim);
    else this.updateDrones(dtSim);
    if (this.onFrame) this.onFrame(real);
    this.controls.update();
    this.renderer.render(this.scene, this.camera);
  }

  // Frames per second over the last second.
  fps() {
    const t = this.frameTimes;
    if (t.length < 2) return 0;
    return ((t.length - 1) * 1000) / (t[t.length - 1] - t[0]);
  }

  dispose() {
    this.running = false;
    if (this.resizeObserver) this.resizeObserver.disconnect();
    this.renderer.dispose();
  }
}
