// Fly it yourself (issue 29) in Debian's Chromium, headless: after the page's default run
// (it trains until it flies), the drones fly the policy live; a click on the grid, a key,
// a gamepad move the setpoint; a push is reported; 64 drones draw; the flight log is the
// CSV of `rotorlab track --log`; bad inputs are answered in words.
import fs from 'node:fs';
import path from 'node:path';

import { FLIGHT_LOG_COLUMNS, parseFlightLog } from '../../../web/src/flight-log.js';
import { pageSession } from './page-session.mjs';

let b;
let page;
let dir;

const button = (name) => page.getByRole('button', { name, exact: true });
const setpoint = () => page.evaluate(() => [...window.__rotorlab.live.setpoint.position]);
// What the worker last flew: the setpoint it was given, the centre on its way, and the mean
// distance of the flying drones to their places (live-frame.js).
const flown = () =>
  page.evaluate(() => {
    const { live } = window.__rotorlab;
    const f = live.frame;
    if (!f) return null;
    const c = live.constants;
    let sum = 0;
    let flying = 0;
    for (let d = 0; d < f[7]; ++d) {
      const k = c.live.header_values + d * c.live.drone_values + c.frame_values;
      if (f[k + 3]) continue;
      sum += f[k + 4];
      flying += 1;
    }
    return { time: f[0], setpoint: [f[1], f[2], f[3]], centre: [f[4], f[5], f[6]], drones: f[7], flying, mean: sum / flying };
  });

// Clicks the grid at the world point p (drawn there by the scene's camera).
async function clickWorld(p) {
  const [x, y] = await page.evaluate((q) => window.__rotorlab.scene.screenPoint(q), p);
  await page.mouse.click(x, y);
}

// Until the worker flies `target` and the drones are within `metres` of their places, or
// `ms` pass: the time it took (ms), or null.
async function settleTime(target, metres, ms) {
  const t0 = Date.now();
  const seen = []; // the mean distance every 50 ms, for a failure's story
  for (;;) {
    const f = await flown();
    const there = f && f.setpoint.every((v, i) => Math.abs(v - target[i]) < 1e-3) && f.centre.every((v, i) => Math.abs(v - target[i]) < 1e-3);
    if (f) seen.push(`${(f.mean * 100).toFixed(1)}${there ? '' : '*'}${f.flying < f.drones ? '!' : ''}`);
    if (there && f.flying === f.drones && f.mean < metres) return Date.now() - t0;
    if (Date.now() - t0 > ms) {
      console.log(`not within ${metres * 100} cm in ${ms} ms (cm every 50 ms; * on the way, ! a drone down): ${seen.join(' ')}`);
      return null;
    }
    await page.waitForTimeout(50);
  }
}

const session = pageSession('rotorlab-live-e2e-');
beforeAll(() => ({ browser: b, page, dir } = session));

describe('fly it yourself', () => {
  test('before any run, Fly live says what to do first', async () => {
    await button('Fly live').click();
    expect(await page.textContent('#live-note')).toMatch('Start training (or load a checkpoint) first');
  });

  test('after the default run, a click on the grid moves the setpoint and the drones reach it within 3 s', async () => {
    await button('Start training').click();
    await page.waitForFunction(() => window.__rotorlab.page.state === 'finished', null, { timeout: 300000, polling: 500 });
    expect(await page.textContent('#status')).toMatch(/^Flies:/);
    // The readiness suite flies next in the worker, in long pieces; the live flight is
    // timed once it is done.
    await page.waitForFunction(() => Boolean(window.__rotorlab.page.readiness), null, { timeout: 300000, polling: 500 });

    // Spacing 0: every drone flies to the setpoint itself.
    await page.fill('#live-spacing', '0');
    await button('Fly live').click();
    await page.waitForFunction(() => window.__rotorlab.live.active && window.__rotorlab.live.frame, null, { timeout: 10000 });
    expect(await page.evaluate(() => window.__rotorlab.scene.mode)).toBe('live');
    // Hovering at the origin first, as a user sees them before clicking: a just-trained
    // policy drifts a few centimetres in its first seconds (its own bias, which the integral
    // action takes seconds to take back). Then the clock for the click starts.
    await page.waitForFunction(() => window.__rotorlab.live.frame && window.__rotorlab.live.frame[0] >= 10, null, { timeout: 30000, polling: 100 });
    expect(await settleTime([0, 0, 0], 0.03, 30000)).not.toBeNull();

    const clicked = Date.now();
    await clickWorld([0.3, 0.2, 0]);
    const target = await setpoint();
    expect(target[0]).toBeCloseTo(0.3, 1);
    expect(target[1]).toBeCloseTo(0.2, 1);
    expect(target[2]).toBe(0);
    const settled = await settleTime(target, 0.05, 3000 - (Date.now() - clicked));
    const ms = Date.now() - clicked;
    console.log(`six drones within 5 cm of a clicked setpoint ${Math.hypot(...target).toFixed(2)} m away: ${settled === null ? 'not' : ''} ${ms} ms after the click`);
    expect(settled).not.toBeNull();
    expect(await page.textContent('#live-status')).toMatch(/6 drones to \(.*\) m: mean distance to their places \d+\.\d cm/);
  });

  test('a key held moves the setpoint, and Home brings it back', async () => {
    await page.evaluate(() => document.activeElement && document.activeElement.blur());
    const before = await setpoint();
    await page.keyboard.down('ArrowRight');
    await page.waitForTimeout(400);
    await page.keyboard.up('ArrowRight');
    await page.waitForTimeout(100);
    const after = await setpoint();
    expect(after[0] - before[0]).toBeGreaterThan(0.05); // 0.5 m/s for 0.4 s
    expect(after[1]).toBeCloseTo(before[1], 6);
    await page.waitForFunction((x) => Math.abs(window.__rotorlab.live.frame[1] - x) < 1e-3, after[0], { timeout: 2000 });
    await page.keyboard.down('KeyE');
    await page.waitForTimeout(200);
    await page.keyboard.up('KeyE');
    expect((await setpoint())[2]).toBeGreaterThan(0.03);
    await button('Home').click();
    expect(await setpoint()).toEqual([0, 0, 0]);
    expect(await settleTime([0, 0, 0], 0.05, 5000)).not.toBeNull();
  });

  test('a synthetic gamepad moves the setpoint', async () => {
    await page.evaluate(() => {
      // Left stick pushed up: +y in the world.
      navigator.getGamepads = () => [null, { id: 'test pad', connected: true, axes: [0, -1, 0, 0], buttons: [] }];
    });
    await page.waitForTimeout(400);
    await page.evaluate(() => {
      navigator.getGamepads = () => [];
    });
    const p = await setpoint();
    expect(p[1]).toBeGreaterThan(0.1); // 0.8 m/s for 0.4 s
    expect(p[0]).toBeCloseTo(0, 6);
    await page.waitForFunction((y) => Math.abs(window.__rotorlab.live.frame[2] - y) < 1e-3, p[1], { timeout: 2000 });
    await button('Home').click();
  });

  test('a gust is applied and the page reports the recovery with the peak error; a drag pushes a drone too', async () => {
    expect(await settleTime([0, 0, 0], 0.05, 5000)).not.toBeNull();
    await button('Gust').click();
    await page.waitForFunction(() => /recovered|fell|did not settle/.test(document.getElementById('push-result').textContent), null, { timeout: 15000 });
    const text = await page.textContent('#push-result');
    console.log(`gust: ${text}`);
    expect(text).toMatch(/^Drone 1 recovered in \d+\.\d s, peak error \d+\.\d cm$/);

    // A drag from drone 1 across the floor pushes it that way.
    expect(await settleTime([0, 0, 0], 0.05, 5000)).not.toBeNull();
    const at = await page.evaluate(() => {
      const { live, scene } = window.__rotorlab;
      const k = live.constants.live.header_values;
      const p = [live.frame[k], live.frame[k + 1], live.frame[k + 2]];
      return { from: scene.screenPoint(p), to: scene.screenPoint([p[0] - 0.15, p[1], p[2]]) };
    });
    await page.evaluate(() => {
      document.getElementById('push-result').textContent = ''; // the gust's words gone: what follows is the drag's
    });
    await page.mouse.move(at.from[0], at.from[1]);
    await page.mouse.down();
    await page.mouse.move(at.to[0], at.to[1], { steps: 4 });
    await page.mouse.up();
    await page.waitForFunction(() => /^Drone \d+ (pushed|recovered|fell)/.test(document.getElementById('push-result').textContent), null, { timeout: 5000 });
    await page.waitForFunction(() => /recovered|fell|did not settle/.test(document.getElementById('push-result').textContent), null, { timeout: 15000 });
    console.log(`drag: ${await page.textContent('#push-result')}`);
    expect(await page.textContent('#push-result')).toMatch(/peak error \d+\.\d cm/);
  });

  test('64 drones fly live and draw at 30 frames/s or more', async () => {
    const rates = () =>
      page.evaluate(async () => {
        const { scene, live } = window.__rotorlab;
        const f0 = scene.frames;
        const n0 = live.frames;
        const t0 = performance.now();
        await new Promise((r) => setTimeout(r, 3000));
        const s = (performance.now() - t0) / 1000;
        return { drawn: (scene.frames - f0) / s, flown: (live.frames - n0) / s };
      });
    const six = await rates(); // for the story: the same page with the default count
    await page.fill('#live-spacing', '0.15');
    await page.selectOption('#drone-count', '64');
    // The worker flies 64 first; the scene builds its fleet at the next frame it draws.
    await page.waitForFunction(
      () => window.__rotorlab.live.frame && window.__rotorlab.live.frame[7] === 64 && window.__rotorlab.scene.fleet.count === 64,
      null,
      { timeout: 10000 },
    );
    await page.waitForTimeout(1500);
    const fps = await rates();
    console.log(
      `64 drones: ${fps.drawn.toFixed(1)} frames/s drawn, ${fps.flown.toFixed(1)} live frames/s from the worker; ` +
        `6 drones before: ${six.drawn.toFixed(1)} and ${six.flown.toFixed(1)} (load ${fs.readFileSync('/proc/loadavg', 'utf8').split(' ')[0]})`,
    );
    expect(fps.drawn).toBeGreaterThanOrEqual(30);
    expect(fps.flown).toBeGreaterThanOrEqual(20);
    // They hold their formation: every one up, near its place.
    expect(await settleTime([0, 0, 0], 0.05, 5000)).not.toBeNull();
  });

  test('the flight log downloads as the CSV of rotorlab track --log', async () => {
    const [download] = await Promise.all([page.waitForEvent('download'), button('Download flight log').click()]);
    expect(download.suggestedFilename()).toMatch(/^rotorlab_flight_seed1_\d+k\.csv$/);
    const file = path.join(dir, download.suggestedFilename());
    await download.saveAs(file);
    const { columns, rows } = parseFlightLog(fs.readFileSync(file, 'utf8'));
    expect(columns).toEqual([...FLIGHT_LOG_COLUMNS]);
    expect(columns.join(',')).toBe('seed,t,x,y,z,qw,qx,qy,qz,rpm1,rpm2,rpm3,rpm4,x_ref,y_ref,z_ref');
    const seeds = [...new Set(rows.map((r) => r[0]))];
    expect(seeds).toEqual(Array.from({ length: 64 }, (_, i) => i + 1));
    const perDrone = rows.length / 64;
    expect(Number.isInteger(perDrone)).toBe(true);
    expect(perDrone).toBeGreaterThan(300); // several seconds at 100 Hz (at most the last 10 s)
    expect(perDrone).toBeLessThanOrEqual(1000);
    // Time runs in 10 ms steps within a flight; quaternions are unit; the reference is the place.
    const first = rows.slice(0, perDrone);
    for (let k = 1; k < first.length; ++k) expect(first[k][1] - first[k - 1][1]).toBeCloseTo(0.01, 2);
    for (const r of rows.slice(0, 200)) expect(Math.hypot(r[5], r[6], r[7], r[8])).toBeCloseTo(1, 3);
    const last = rows[perDrone - 1];
    expect(Math.hypot(last[2] - last[13], last[3] - last[14], last[4] - last[15])).toBeLessThan(0.1);
  });

  test('bad inputs are answered in words and the page keeps flying', async () => {
    await page.fill('#live-height', ''); // what a number box holds once its text is not a number
    await page.dispatchEvent('#live-height', 'change');
    expect(await page.textContent('#live-note')).toMatch('Height must be a number of metres (got "")');
    await page.fill('#live-height', '3');
    await page.dispatchEvent('#live-height', 'change');
    expect(await page.textContent('#live-note')).toMatch('the setpoint stays within -0.5 to 0.5 m');
    expect((await setpoint())[2]).toBe(0.5);
    // A click far outside the grid is brought in and said so.
    await clickWorld([0, 1.4, 0.5]);
    await page.waitForFunction(() => /inside the grid/.test(document.getElementById('live-note').textContent), null, { timeout: 2000 });
    expect((await setpoint())[1]).toBe(1.2);
    // Past the page's own checks, the worker and the core answer too.
    const refused = await page.evaluate(async () => {
      const c = window.__rotorlab.client;
      const words = [];
      for (const push of [
        { drone: 99, velocity: [1, 0, 0], spin: [0, 0, 0], seconds: 0.1 },
        { drone: 0, velocity: [50, 0, 0], spin: [0, 0, 0], seconds: 0.1 },
        { drone: 0, velocity: [1, 0], spin: [0, 0, 0], seconds: 0.1 },
      ]) words.push(await c.request('live-push', push).then(() => 'accepted', (e) => e.message));
      words.push(await c.request('live-start', { drones: 65, spacing: 0.1 }).then(() => 'accepted', (e) => e.message));
      return words;
    });
    expect(refused[0]).toMatch('there is no drone 99');
    expect(refused[1]).toMatch('a push adds at most 5');
    expect(refused[2]).toMatch('a velocity and a spin of three finite numbers');
    expect(refused[3]).toMatch('Drones must be a whole number from 1 to 64');
    await page.evaluate(() => window.__rotorlab.client.send('live-setpoint', { position: [0, Number.NaN, 0] }));
    await page.waitForFunction(() => /setpoint must be three finite numbers/.test(document.getElementById('error').textContent), null, { timeout: 5000 });
    // Still flying: Home is flown.
    await button('Home').click();
    await page.fill('#live-height', '0');
    await page.dispatchEvent('#live-height', 'change');
    expect(await settleTime([0, 0, 0], 0.05, 5000)).not.toBeNull();
  });

  test('back to the rollouts, and a new run ends the live flight cleanly', async () => {
    await button('Back to hover flights').click();
    expect(await page.evaluate(() => window.__rotorlab.scene.mode)).toBe('hover');
    expect(await page.evaluate(() => window.__rotorlab.live.active)).toBe(false);
    await button('Fly live').click();
    await page.waitForFunction(() => window.__rotorlab.live.active, null, { timeout: 10000 });
    await button('Reset').click();
    await page.waitForFunction(() => window.__rotorlab.page.state === 'idle', null, { timeout: 10000 });
    expect(await page.evaluate(() => window.__rotorlab.live.active)).toBe(false);
    await page.keyboard.press('ArrowUp'); // no run: nothing to steer, nothing breaks
    expect(b.logs.filter((l) => l.startsWith('pageerror'))).toEqual([]);
  });
});
