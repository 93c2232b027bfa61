// The page in Debian's Chromium (headless, playwright-core): what a person does with it.
// Short fixed-length runs (a few thousand steps) keep the suite fast; one default run
// trains until it flies (the page's main job), and the full benchmark is
// tests/bench/browser_train.mjs.
import fs from 'node:fs';
import path from 'node:path';

import { spawnSync } from 'node:child_process';

import { loadPage } from '../browser.mjs';
import { compileAndRunHeader } from '../helpers.mjs';
import { pageSession } from './page-session.mjs';

let b;
let page;
let dir;

const state = () => page.evaluate(() => ({ ...window.__rotorlab.page, status: document.getElementById('status').textContent }));
const button = (name) => page.getByRole('button', { name, exact: true });

// A fixed-length run: exactly `steps` steps, not stopping once it flies.
async function setRun(steps, evalInterval) {
  await page.fill('#setting-seed', '1');
  await page.fill('#setting-total-steps', String(steps));
  await page.fill('#setting-eval-interval', String(evalInterval));
  await page.uncheck('#setting-until-flying');
}

const session = pageSession('rotorlab-e2e-');
beforeAll(() => ({ browser: b, page, dir } = session));

describe('browser trainer page', () => {
  test('is served cross-origin isolated and offers real buttons', async () => {
    expect(await page.evaluate(() => crossOriginIsolated)).toBe(true);
    expect(await page.evaluate(() => window.__rotorlab.page.threads)).toBe(true); // the pthreads module
    // with relaxed SIMD's multiply-add, which this Chromium runs
    expect(await page.evaluate(() => window.__rotorlab.page.module)).toBe('rotorlab-threads-relaxed');
    for (const name of ['Start training', 'Pause', 'Reset', 'Download policy header', 'Save checkpoint', 'Load checkpoint', 'Fly figure-eight']) {
      expect(await button(name).count()).toBe(1);
    }
    expect(await button('Start training').isEnabled()).toBe(true);
    expect(await page.textContent('#status')).toMatch('Ready');
  });

  test('trains: steps advance, a drone is drawn, the curve gets points, pause and resume work', async () => {
    await setRun(20000, 2500);
    await button('Start training').click();
    await page.waitForFunction(() => window.__rotorlab.page.step > 0, null, { timeout: 20000 });
    expect((await state()).status).toMatch('Training');

    // Pause once the critics train (before the warm-up's 5k steps nothing learns and the
    // steps fly by; after it they take a few seconds): the steps stop.
    await page.waitForFunction(() => window.__rotorlab.page.step >= 15500, null, { timeout: 30000 });
    await button('Pause').click();
    await page.waitForFunction(() => window.__rotorlab.page.state === 'paused', null, { timeout: 10000 });
    expect(await page.textContent('#status')).toMatch('Paused');
    const paused = (await state()).step;
    await page.waitForTimeout(700);
    expect((await state()).step).toBe(paused);
    expect(await button('Resume').count()).toBe(1);

    // The 3D view draws: the canvas is not one flat colour, and drones are in it.
    await page.waitForFunction(() => window.__rotorlab.scene.flight !== null, null, { timeout: 20000 });
    await page.waitForTimeout(300);
    const shot = await page.locator('#scene canvas').screenshot({ path: path.join(dir, 'scene.png') });
    expect(shot.length).toBeGreaterThan(5000);
    // Decoded by the browser itself: distinct colours, and dark pixels (the drones' frames).
    const pixels = await page.evaluate(async (b64) => {
      const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
      const bitmap = await createImageBitmap(new Blob([bytes], { type: 'image/png' }));
      const probe = new OffscreenCanvas(bitmap.width, bitmap.height);
      const ctx = probe.getContext('2d');
      ctx.drawImage(bitmap, 0, 0);
      const d = ctx.getImageData(0, 0, bitmap.width, bitmap.height).data;
      const colours = new Set();
      let dark = 0;
      for (let i = 0; i < d.length; i += 4) {
        colours.add(`${d[i] >> 4},${d[i + 1] >> 4},${d[i + 2] >> 4}`);
        if (d[i] + d[i + 1] + d[i + 2] < 200) dark += 1;
      }
      return { colours: colours.size, dark };
    }, shot.toString('base64'));
    expect(pixels.colours).toBeGreaterThan(8);
    expect(pixels.dark).toBeGreaterThan(0); // the drones' dark frames
    expect(await page.evaluate(() => window.__rotorlab.scene.flight.drones)).toBe(6);

    // Resume: the steps go on.
    await button('Resume').click();
    await page.waitForFunction((s) => window.__rotorlab.page.step > s, paused, { timeout: 60000 });

    // Learning curve points arrive with the evaluations.
    await page.waitForFunction(() => window.__rotorlab.curves.points() >= 2, null, { timeout: 60000 });
    expect(await page.textContent('#stat-eval')).toMatch(/length \d+ \/ 500/);
    await page.waitForFunction(() => window.__rotorlab.page.state === 'finished', null, { timeout: 120000 });
    expect(await page.textContent('#status')).toMatch('Training finished');
    expect(await page.evaluate(() => window.__rotorlab.curves.points())).toBe(8);
    expect(await page.textContent('#stat-steps')).toBe('20,000 / 20,000');
  });

  test('downloads the policy header, which compiles with gcc -std=c99 -Wall -Wextra -Werror', async () => {
    const [download] = await Promise.all([page.waitForEvent('download'), button('Download policy header').click()]);
    expect(download.suggestedFilename()).toBe('rotorlab_policy_crazyflie_seed1_20k.h');
    const file = path.join(dir, download.suggestedFilename());
    await download.saveAs(file);
    const text = fs.readFileSync(file, 'utf8');
    expect(text).toContain('#define ROTORLAB_POLICY_STEPS 20000LL');
    const r = compileAndRunHeader(text, dir);
    expect(r.output).toContain('self-test passed');
    expect(r.status).toBe(0);
  });

  test('flies the figure-eight after training and shows the RMSE', async () => {
    await button('Fly figure-eight').click();
    await page.waitForFunction(() => /RMSE|Lost/.test(document.getElementById('tracking-result').textContent), null, { timeout: 20000 });
    // 20k steps do not make a pilot: it may lose the curve; the page says so, or shows the RMSE.
    expect(await page.textContent('#tracking-result')).toMatch(/RMSE \d+\.\d cm|Lost the figure-eight after \d+\.\d s/);
    expect(await page.evaluate(() => window.__rotorlab.scene.mode)).toBe('figure-eight');
    await button('Back to hover flights').click();
    expect(await page.evaluate(() => window.__rotorlab.scene.mode)).toBe('hover');
  });

  test('saves a checkpoint and loads it back', async () => {
    const [download] = await Promise.all([page.waitForEvent('download'), button('Save checkpoint').click()]);
    expect(download.suggestedFilename()).toBe('rotorlab_seed1_20k.ckpt');
    const file = path.join(dir, 'saved.ckpt');
    await download.saveAs(file);
    await page.setInputFiles('#checkpoint-file', file);
    await page.waitForFunction(() => /Loaded saved\.ckpt/.test(document.getElementById('status').textContent), null, { timeout: 20000 });
    expect(await page.textContent('#status')).toMatch('a finished run of 20,000 steps');
    expect(await page.isHidden('#error')).toBe(true);
  });

  test('a bad checkpoint file gives an error on the page, and the page stays usable', async () => {
    const junk = path.join(dir, 'junk.ckpt');
    fs.writeFileSync(junk, 'this is not a checkpoint at all');
    await page.setInputFiles('#checkpoint-file', junk);
    await page.waitForSelector('#error:not([hidden])', { timeout: 20000 });
    const text = await page.textContent('#error');
    expect(text).toMatch('Could not load the checkpoint');
    expect(text).toMatch('not a rotorlab checkpoint');

    // A truncated real checkpoint says so too.
    const saved = fs.readFileSync(path.join(dir, 'saved.ckpt'));
    fs.writeFileSync(junk, saved.subarray(0, saved.length >> 1));
    await page.setInputFiles('#checkpoint-file', junk);
    await page.waitForFunction(() => /truncated/.test(document.getElementById('error').textContent), null, { timeout: 20000 });

    // Still usable: the loaded run is intact and a new run starts.
    expect(await button('Download policy header').isEnabled()).toBe(true);
    await setRun(2000, 1000);
    await button('Start training').click();
    await page.waitForFunction(() => window.__rotorlab.page.state === 'finished', null, { timeout: 60000 });
    expect(await page.isHidden('#error')).toBe(true);
  });

  test('bad settings are refused in words, on the page and from the worker', async () => {
    await page.fill('#setting-seed', '2.5');
    await button('Start training').click();
    expect(await page.textContent('#error')).toMatch('Bad settings: Seed must be a whole number (got "2.5")');
    await page.fill('#setting-seed', '1');

    // A configuration the core refuses (sent past the form's own checks).
    await page.evaluate(() => window.__rotorlab.client.send('start', { config: { seed: 1, td3: { batch_size: 0 } } }));
    await page.waitForFunction(() => /td3\.batch_size/.test(document.getElementById('error').textContent), null, { timeout: 20000 });
    expect(await page.textContent('#error')).toMatch('Bad settings: config field "td3.batch_size"');

    await button('Reset').click();
    await page.waitForFunction(() => window.__rotorlab.page.state === 'idle', null, { timeout: 10000 });
    expect(await button('Start training').isEnabled()).toBe(true);
    expect(await page.isHidden('#error')).toBe(true);
  });

  test('offers the tracking recipe with its own stop rule, trains from it, and says which recipe tracks which speed', async () => {
    await page.selectOption('#setting-recipe', 'tracking');
    expect(await page.inputValue('#setting-total-steps')).toBe('1000000');
    expect(await page.isChecked('#setting-until-flying')).toBe(false);
    expect(await page.textContent('#recipe-about')).toMatch('fixed 1M steps');
    expect(await page.textContent('#tracking-recipes')).toMatch(/tracking recipe[\s\S]*3\.5 s[\s\S]*keeping control/);
    await page.fill('#setting-seed', '1');
    await page.fill('#setting-total-steps', '2000');
    await page.fill('#setting-eval-interval', '1000');
    await button('Start training').click();
    await page.waitForFunction(() => window.__rotorlab.page.state === 'finished', null, { timeout: 60000 });
    // The finished run is listed under the recipe it trained with (read back from its config).
    expect(await page.textContent('#runs .run-items li:first-child')).toMatch('The tracking recipe');
    await page.selectOption('#setting-recipe', 'rotorlab'); // back to the page's own rule
    expect(await page.inputValue('#setting-total-steps')).toBe('300000');
    expect(await page.isChecked('#setting-until-flying')).toBe(true);
    await button('Reset').click();
    await page.waitForFunction(() => window.__rotorlab.page.state === 'idle', null, { timeout: 10000 });
  });

  test('trains the Brushless preset end to end, drawn at its size, and downloads a header naming it', async () => {
    await button('Reset').click();
    await page.waitForFunction(() => window.__rotorlab.page.state === 'idle', null, { timeout: 10000 });
    await page.selectOption('#setting-airframe', 'crazyflie_brushless');
    expect(await page.textContent('#airframe-facts')).toMatch('43.4 g');
    expect(await page.textContent('#airframe-facts')).toMatch('7327–21662 RPM, hover 15897');
    // Drawn 2.5 times its size, like the Crazyflie 2.x: its 50 mm arm is 1.26 times that one's.
    expect(await page.evaluate(() => window.__rotorlab.scene.fleet.scale)).toBeCloseTo(2.5 * (0.05 / Math.hypot(0.028, 0.028)), 3);
    await setRun(3000, 1500);
    await button('Start training').click();
    await page.waitForFunction(() => window.__rotorlab.page.state === 'finished', null, { timeout: 90000 });
    expect(await page.isHidden('#error')).toBe(true);
    const [download] = await Promise.all([page.waitForEvent('download'), button('Download policy header').click()]);
    expect(download.suggestedFilename()).toBe('rotorlab_policy_crazyflie_brushless_seed1_3k.h');
    const file = path.join(dir, download.suggestedFilename());
    await download.saveAs(file);
    const text = fs.readFileSync(file, 'utf8');
    expect(text).toContain('#define ROTORLAB_POLICY_AIRFRAME "crazyflie_brushless"');
    expect(text).toContain('#define ROTORLAB_POLICY_RPM_MIN 7327.0f');
    const r = compileAndRunHeader(text, dir);
    expect(r.output).toContain('self-test passed');
  });

  test('trains SAC end to end, and its header compiles, passes its self-test and flies in rotorlab eval', async () => {
    await button('Reset').click();
    await page.waitForFunction(() => window.__rotorlab.page.state === 'idle', null, { timeout: 10000 });
    await page.selectOption('#setting-airframe', 'crazyflie');
    await page.selectOption('#setting-algorithm', 'sac');
    expect(await page.textContent('#algorithm-about')).toMatch('soft actor-critic');
    await setRun(3000, 1500);
    await button('Start training').click();
    await page.waitForFunction(() => window.__rotorlab.page.state === 'finished', null, { timeout: 90000 });
    expect(await page.isHidden('#error')).toBe(true);
    expect(await page.evaluate(() => window.__rotorlab.page.recipeLabel)).toMatch('SAC');
    const [download] = await Promise.all([page.waitForEvent('download'), button('Download policy header').click()]);
    const file = path.join(dir, `sac_${download.suggestedFilename()}`);
    await download.saveAs(file);
    const text = fs.readFileSync(file, 'utf8');
    expect(text).toContain('#define ROTORLAB_POLICY_FAST_TANH 0'); // SAC's tanh in every layer
    expect(text).toContain(' * Training run: sac, seed 1, 3000 steps');
    expect(compileAndRunHeader(text, dir).output).toContain('self-test passed');
    const rotorlab = path.join(path.dirname(new URL(import.meta.url).pathname), '../../../build/rotorlab');
    const r = spawnSync(rotorlab, ['eval', '--header', file, '--json', '--episodes', '16'], { encoding: 'utf8' });
    expect(r.status).toBe(0);
    expect(JSON.parse(r.stdout).episodes).toBe(16);
    await page.selectOption('#setting-algorithm', 'td3');
  });

  test('an airframe file is checked by the core: a bad field is refused in words, a good one offered', async () => {
    const presets = await page.evaluate(() => window.__rotorlab.page.constants.model_presets);
    const bad = path.join(dir, 'heavy.json');
    fs.writeFileSync(bad, JSON.stringify({ ...presets.crazyflie, name: 'heavy', mass: -0.05 }));
    await page.setInputFiles('#airframe-file', bad);
    await page.waitForSelector('#error:not([hidden])', { timeout: 20000 });
    expect(await page.textContent('#error')).toMatch('The airframe file was refused: model field "mass": must be positive, got -0.05');
    const junk = path.join(dir, 'junk.json');
    fs.writeFileSync(junk, '{"mass": ');
    await page.setInputFiles('#airframe-file', junk);
    await page.waitForFunction(() => /junk\.json is not JSON/.test(document.getElementById('error').textContent), null, { timeout: 20000 });

    const good = path.join(dir, 'big.json');
    const big = { ...presets.crazyflie, name: 'big', mass: 0.054, rotors: presets.crazyflie.rotors.map((r) => ({ ...r, position: r.position.map((x) => 2 * x) })) };
    fs.writeFileSync(good, JSON.stringify(big));
    await page.setInputFiles('#airframe-file', good);
    await page.waitForFunction(() => document.getElementById('setting-airframe').value === 'custom', null, { timeout: 20000 });
    expect(await page.textContent('#setting-airframe')).toMatch('big (from a file)');
    expect(await page.textContent('#airframe-facts')).toMatch('54.0 g');
    expect(await page.evaluate(() => window.__rotorlab.scene.fleet.scale)).toBeCloseTo(5, 3);
    await page.selectOption('#setting-airframe', 'crazyflie');
    expect(await page.evaluate(() => window.__rotorlab.scene.fleet.scale)).toBeCloseTo(2.5, 3);
  });

  test('the default run trains until it flies, says when, and the header it downloads flies in rotorlab eval', async () => {
    await loadPage(b);
    expect(await page.isChecked('#setting-until-flying')).toBe(true);
    await button('Start training').click();
    await page.waitForFunction(() => window.__rotorlab.page.state === 'finished', null, { timeout: 240000, polling: 500 });
    const s = await state();
    expect(s.status).toMatch(/^Flies: it passed the flight check at step [\d,]+ after \d+\.\d s .*training stopped there$/);
    expect(s.step).toBeLessThan(300000);
    expect(s.checks[s.checks.length - 1].flies).toBe(true);
    expect(await page.textContent('#stat-check')).toMatch(/: flies \(episode length/);
    // The readiness suite flies in the worker once the run has ended: every row filled within 30 s.
    await page.waitForFunction(() => window.__rotorlab.page.readiness !== null && window.__rotorlab.page.readiness !== undefined, null, {
      timeout: 30000,
      polling: 250,
    });
    const report = await page.evaluate(() => window.__rotorlab.page.readiness);
    const rows = await page.$$eval('#readiness-table tbody tr', (trs) => trs.map((tr) => [...tr.cells].map((td) => td.textContent)));
    expect(rows).toHaveLength(report.conditions.length + report.figure_eight.length);
    expect(report.conditions.length).toBe(15);
    for (const row of rows.slice(0, report.conditions.length)) for (const cell of row) expect(cell).not.toBe('');
    expect(await page.textContent('#readiness-verdict')).toMatch(/^(Ready|NOT ready): \d+ of 15 conditions pass/);
    const [download] = await Promise.all([page.waitForEvent('download'), button('Download policy header').click()]);
    const file = path.join(dir, download.suggestedFilename());
    await download.saveAs(file);
    expect(download.suggestedFilename()).toBe(`rotorlab_policy_crazyflie_seed1_${Math.round(s.step / 1000)}k.h`);
    // The header's comment carries the same numbers as the page's table.
    const header = fs.readFileSync(file, 'utf8');
    for (const c of report.conditions) {
      const line = header.split('\n').find((l) => l.startsWith(` * | ${c.name} | `));
      expect(line).toBeDefined();
      expect(line).toContain(`| ${(100 * c.hover_survival).toFixed(1)} % |`);
      if (c.hover_position_error_xy_m !== null) expect(line).toContain(`| ${c.hover_position_error_xy_m.toFixed(3)} |`);
      expect(line).toMatch(c.passes ? / yes \|$/ : / NO \|$/);
    }
    expect(header).toMatch(/\n \* (ready|NOT ready): \d+ of 15 conditions pass/);
    // The file that would go onto the drone, flown by the native core: the same verdict.
    const rotorlab = path.join(path.dirname(new URL(import.meta.url).pathname), '../../../build/rotorlab');
    const r = spawnSync(rotorlab, ['eval', '--header', file, '--json'], { encoding: 'utf8' });
    expect(r.status).toBe(0);
    expect(JSON.parse(r.stdout).flies).toBe(true);
  });

  test('a readiness file of your own is flown, and a bad one is refused in words with the table kept', async () => {
    // The default run above has ended with the shipped suite's table.
    const shipped = await page.evaluate(() => window.__rotorlab.page.readiness.conditions.length);
    const bad = path.join(dir, 'mine_bad.json');
    fs.writeFileSync(bad, JSON.stringify({ conditions: [{ name: 'heavy', scale: { '/model/mass': 'lots' } }] }));
    await page.setInputFiles('#readiness-file', bad);
    await page.waitForFunction(() => /The readiness file was refused/.test(document.getElementById('error').textContent), null, { timeout: 20000 });
    expect(await page.textContent('#error')).toMatch(
      'The readiness file was refused: readiness field "conditions[0].scale./model/mass": a factor must be a positive number, got "lots"',
    );
    expect(await page.$$eval('#readiness-table tbody tr', (trs) => trs.length)).toBeGreaterThanOrEqual(shipped);
    const good = path.join(dir, 'mine.json');
    fs.writeFileSync(good, JSON.stringify({ conditions: [{ name: 'a bit heavy', scale: { '/model/mass': 1.05 } }] }));
    await page.setInputFiles('#readiness-file', good);
    await page.waitForFunction(() => window.__rotorlab.page.readiness?.conditions.length === 1, null, { timeout: 30000 });
    expect(await page.$$eval('#readiness-table tbody tr', (trs) => trs.map((tr) => tr.cells[0].textContent))).toEqual(['a bit heavy']);
    expect(await page.textContent('#readiness-verdict')).toMatch(/of 1 conditions pass/);
  });

  // Loads the page with `query`, checks which module it chose, trains 2000 steps to the end;
  // returns the evaluations.
  const trainsWithModule = async (query, module) => {
    await loadPage(b, query);
    expect(await page.evaluate(() => window.__rotorlab.page.module)).toBe(module);
    expect(await page.evaluate(() => window.__rotorlab.page.threads)).toBe(module !== 'rotorlab');
    await setRun(2000, 1000);
    await button('Start training').click();
    await page.waitForFunction(() => window.__rotorlab.page.state === 'finished', null, { timeout: 60000 });
    expect(await page.evaluate(() => window.__rotorlab.curves.points())).toBe(2);
    expect(await page.isHidden('#error')).toBe(true);
    return page.evaluate(() => window.__rotorlab.page.evaluations);
  };

  test('falls back to the single-threaded module (?threads=0, or a page without isolation)', async () => {
    await trainsWithModule('threads=0', 'rotorlab');
  });

  test('runs the pthreads module without relaxed SIMD (?simd=128, what browsers without it get)', async () => {
    await trainsWithModule('simd=128', 'rotorlab-threads');
  });

  test("the relaxed module's kernels give the SIMD128 module's evaluations, rounding apart", async () => {
    // 2000 steps are before the first update (critic warm-up 5k): both evaluate the same
    // initial actor, so what differs is the forward products' fused against unfused rounding.
    const relaxed = await trainsWithModule('threads=1', 'rotorlab-threads-relaxed');
    const plain = await trainsWithModule('simd=128', 'rotorlab-threads');
    expect(relaxed.length).toBe(2);
    relaxed.forEach((r, i) => {
      expect(r.lengthMean).toBe(plain[i].lengthMean);
      expect(Math.abs(r.returnMean - plain[i].returnMean)).toBeLessThan(1e-4 * Math.abs(plain[i].returnMean));
    });
  });
});
