// Fly it yourself: the live flight's controls on the page. A click on the grid (at the
// setpoint's height, set by the Height box or Q/E) moves the setpoint; arrows/WASD and a
// gamepad move it continuously; Home brings it back; a drag on a drone, or Gust and Spin,
// push one; the drones' frames from the worker are drawn by the scene; the flight log
// downloads as CSV. Everything the user does is answered in words (#live-note for what
// they asked, #push-result for a push; #live-status is the flight's own readout), never by
// a stuck page.
import { CSV_TYPE, saveFile } from './download.js';
import { flightLogCsv, flightLogFileName } from './flight-log.js';
import { formationError, readLiveDrone, readLiveHeader } from './live-frame.js';
import { errorText } from './protocol.js';
import { dragVelocity, pushText } from './push-report.js';
import { MANY_DRONES, MANY_SCALE } from './crazyflie-mesh.js';
import { Setpoint, gamepadsVelocity, isSteeringKey } from './setpoint.js';

const $ = (id) => document.getElementById(id);
const CLICK_PIXELS = 6; // a pointer that moved farther between down and up dragged the view
const SEND_MS = 30; // the setpoint goes to the worker at most this often while it moves
const GUST = { velocity: [0.8, 0.5, 0], spin: [0, 0, 0], seconds: 0.1 }; // m/s sideways
const SPIN = { velocity: [0, 0, 0], spin: [12, -8, 0], seconds: 0.05 }; // rad/s about body x and y

export class LiveView {
  // client: TrainerClient; scene: FlightScene; constants: the module's; hasRun(): whether a
  // run is there to fly; fail(text): the page's error line.
  constructor({ client, scene, hasRun, fail }) {
    this.client = client;
    this.scene = scene;
    this.hasRun = hasRun;
    this.fail = fail;
    this.constants = null;
    this.active = false;
    this.starting = null;
    this.setpoint = new Setpoint();
    this.frame = null;
    this.lastSent = 0;
    this.dirty = false;
    this.pushed = null; // the drone of the last push, whose outcome the page reports
    this.drag = null;
    this.frames = 0;
    this.caption = $('view-caption').textContent; // the rollouts'
    client.on('live-frame', (m) => this.onFrame(m.frame));
    scene.onFrame = (seconds) => this.tick(seconds);
    this.wire();
  }

  setConstants(constants) {
    this.constants = constants;
  }

  // Words for what the user asked (the readout below it keeps updating).
  status(text) {
    $('live-note').textContent = text;
  }

  // Starts (or starts anew) the live flight with the chosen count and spacing.
  async start() {
    if (!this.hasRun()) {
      this.status('Start training (or load a checkpoint) first: the drones fly its current policy.');
      return false;
    }
    const drones = Number($('drone-count').value);
    const spacing = Number($('live-spacing').value);
    const max = this.constants.live.max_drones;
    if (!Number.isInteger(drones) || drones < 1 || drones > max) {
      this.status(`Drones must be a whole number from 1 to ${max}.`);
      return false;
    }
    if (!(spacing >= 0 && spacing <= this.constants.live.max_spacing)) {
      this.status(`Spacing must be 0 to ${this.constants.live.max_spacing} m.`);
      return false;
    }
    if (this.starting) return this.starting;
    this.starting = (async () => {
      try {
        await this.client.request('live-start', { drones, spacing });
        this.active = true;
        this.scene.setMode('live');
        $('show-hover').hidden = false;
        this.pushed = null;
        $('push-result').textContent = '';
        this.sendSetpoint(true);
        this.status(`${drones} drone${drones > 1 ? 's' : ''} flying the current policy live`);
        const scale = drones > MANY_DRONES ? `${(2.5 * MANY_SCALE).toFixed(1)}× its size, props still` : '2.5× its size, props slowed 40×';
        $('view-caption').textContent = `Drones fly the current policy live, beside the training; the model is drawn ${scale}.`;
        return true;
      } catch (e) {
        this.status(`Could not fly live: ${errorText(e)}`);
        return false;
      } finally {
        this.starting = null;
      }
    })();
    return this.starting;
  }

  // Back to the rollouts (or the run is gone): the worker's flight ends.
  stop() {
    $('view-caption').textContent = this.caption;
    if (this.active) this.client.send('live-stop');
    this.active = false;
    this.frame = null;
    this.setpoint.releaseAll();
  }

  // The run was replaced or reset: the worker's flight went with it.
  forget() {
    $('view-caption').textContent = this.caption;
    this.active = false;
    this.frame = null;
    this.pushed = null;
    this.setpoint.releaseAll();
    this.status('');
    $('live-status').textContent = '';
    $('push-result').textContent = '';
  }

  async ensureActive() {
    return this.active || this.start();
  }

  onFrame(frame) {
    if (!this.active) return;
    this.frame = frame;
    this.frames += 1;
    this.scene.showLive(frame, this.constants.live, this.constants.frame_values);
    if (this.frames % 10 === 0) this.report();
  }

  // The distance readout and the push's outcome, a few times a second.
  report() {
    const { live, frame_values: fv } = this.constants;
    const e = formationError(this.frame, live, fv);
    const header = readLiveHeader(this.frame);
    const where = header.setpoint.map((v) => v.toFixed(2)).join(', ');
    const mean = Number.isFinite(e.mean) ? `${(e.mean * 100).toFixed(1)} cm` : '–';
    $('live-status').textContent = `${header.drones} drones to (${where}) m: mean distance to their places ${mean}${e.down ? `, ${e.down} down` : ''}`;
    if (this.pushed !== null && this.pushed < header.drones) {
      $('push-result').textContent = pushText(this.pushed, readLiveDrone(this.frame, this.pushed, live, fv).push);
    }
  }

  sendSetpoint(now = false) {
    this.dirty = true;
    const t = performance.now();
    if (!this.active || (!now && t - this.lastSent < SEND_MS)) return;
    this.lastSent = t;
    this.dirty = false;
    this.client.send('live-setpoint', { position: [...this.setpoint.position] });
    $('live-height').value = this.setpoint.position[2].toFixed(2);
  }

  // Every drawn frame: held keys and the gamepad move the setpoint.
  tick(seconds) {
    if (!this.active) return;
    let pad = [0, 0, 0];
    try {
      pad = gamepadsVelocity(navigator.getGamepads ? navigator.getGamepads() : []);
    } catch {
      pad = [0, 0, 0]; // a browser that refuses the Gamepad API still steers by keys
    }
    if (this.setpoint.advance(seconds, pad) || this.dirty) this.sendSetpoint();
  }

  async moveTo(point, words) {
    if (!(await this.ensureActive())) return;
    const r = this.setpoint.moveTo(point);
    this.sendSetpoint(true);
    if (r.clamped) this.status(`${words}: the setpoint stays inside the grid, at (${r.position.map((v) => v.toFixed(2)).join(', ')}) m`);
  }

  async push(drone, { velocity, spin, seconds }) {
    if (!(await this.ensureActive())) return;
    if (!this.frame) {
      $('push-result').textContent = 'The drones are starting: push again in a moment.';
      return;
    }
    const n = readLiveHeader(this.frame).drones;
    if (drone < 0) {
      // The buttons push a drone that is flying: the first one up.
      for (let d = 0; d < n && drone < 0; ++d) if (!readLiveDrone(this.frame, d, this.constants.live, this.constants.frame_values).lost) drone = d;
      if (drone < 0) {
        $('push-result').textContent = 'Every drone is down: wait a second for them to start again.';
        return;
      }
    }
    try {
      await this.client.request('live-push', { drone, velocity, spin, seconds });
      this.pushed = drone;
      $('push-result').textContent = `Drone ${drone + 1} pushed: recovering…`;
    } catch (e) {
      $('push-result').textContent = `Could not push: ${errorText(e)}`;
    }
  }

  async downloadLog() {
    if (!this.active) {
      this.status('No live flight to log: press Fly live first.');
      return null;
    }
    try {
      const r = await this.client.request('live-log');
      const name = flightLogFileName(r.seed, r.step);
      saveFile(name, flightLogCsv(r.values, r), CSV_TYPE);
      return name;
    } catch (e) {
      this.fail(`Could not write the flight log: ${errorText(e)}`);
      return null;
    }
  }

  wire() {
    $('live-start').addEventListener('click', () => this.start());
    $('live-home').addEventListener('click', async () => {
      if (!(await this.ensureActive())) return;
      this.setpoint.home();
      this.sendSetpoint(true);
    });
    $('live-gust').addEventListener('click', () => this.push(-1, GUST));
    $('live-spin').addEventListener('click', () => this.push(-1, SPIN));
    $('live-log').addEventListener('click', () => this.downloadLog());
    $('live-height').addEventListener('change', (e) => {
      const z = Number(e.target.value);
      if (e.target.value.trim() === '' || !Number.isFinite(z)) {
        this.status(`Height must be a number of metres (got "${e.target.value}")`);
        e.target.value = this.setpoint.position[2].toFixed(2);
        return;
      }
      const r = this.setpoint.setHeight(z);
      this.sendSetpoint(true);
      if (r.clamped) this.status(`Height: the setpoint stays within ${this.setpoint.bounds.z.join(' to ')} m`);
    });

    // Keys steer while the focus is not in a form field (where they edit it).
    const inField = (t) => t && /^(INPUT|SELECT|TEXTAREA)$/.test(t.tagName);
    window.addEventListener('keydown', (e) => {
      if (inField(e.target) || e.ctrlKey || e.metaKey || e.altKey || !isSteeringKey(e.code)) return;
      if (!this.hasRun()) return;
      e.preventDefault(); // arrows and Page Up/Down would scroll the page
      this.setpoint.press(e.code);
      this.ensureActive();
    });
    window.addEventListener('keyup', (e) => this.setpoint.release(e.code));
    window.addEventListener('blur', () => this.setpoint.releaseAll()); // a key released elsewhere

    // On the canvas: a click on the grid moves the setpoint; a drag that starts on a drone
    // pushes it; any other drag turns the view (OrbitControls).
    const canvas = this.scene.renderer.domElement;
    // In the capture phase, so a drag on a drone is taken before OrbitControls starts turning.
    canvas.addEventListener('pointerdown', (e) => {
      if (e.button !== 0) return;
      const drone = this.scene.droneAt(e.clientX, e.clientY);
      this.drag = { x: e.clientX, y: e.clientY, drone, from: null };
      if (drone >= 0) {
        const z = readLiveDrone(this.frame, drone, this.constants.live, this.constants.frame_values).position[2];
        this.drag.z = z;
        this.drag.from = this.scene.pointOnPlane(e.clientX, e.clientY, z);
        this.scene.controls.enabled = false;
      }
    }, { capture: true });
    canvas.addEventListener('pointerup', (e) => {
      const drag = this.drag;
      this.drag = null;
      this.scene.controls.enabled = true;
      if (!drag || e.button !== 0) return;
      const moved = Math.hypot(e.clientX - drag.x, e.clientY - drag.y);
      if (drag.drone >= 0) {
        const to = this.scene.pointOnPlane(e.clientX, e.clientY, drag.z);
        const v = drag.from && to ? dragVelocity(drag.from, to) : null;
        if (v) this.push(drag.drone, { velocity: v, spin: [0, 0, 0], seconds: 0.1 });
        else $('push-result').textContent = 'Drag a drone farther to push it (the drag is the push).';
        return;
      }
      if (moved > CLICK_PIXELS) return; // the view was turned
      const p = this.scene.pointOnPlane(e.clientX, e.clientY, this.setpoint.position[2]);
      if (!p) {
        this.status('Click on the grid to move the setpoint there.');
        return;
      }
      this.moveTo(p, 'Clicked outside the grid');
    });
  }
}
