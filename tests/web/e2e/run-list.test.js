// Comparing runs in the page (issue 29), in Debian's Chromium (headless, playwright-core):
// two short fixed-length runs are listed, their curves overlaid on the charts, one flown
// again and one downloaded again, and nothing done meanwhile loses either.
import fs from 'node:fs';
import path from 'node:path';

import { pageSession } from './page-session.mjs';

let page;
let dir;
const firstHeader = {}; // run number -> {name, text} of the header that run downloaded first
const figureEight = {}; // run number -> its policy's figure eight (flown while it was the session)

const button = (name) => page.getByRole('button', { name, exact: true });
const listed = () => page.$$eval('#runs .run-items li', (lis) => lis.map((li) => ({ run: Number(li.dataset.run), text: li.textContent })));

// A fixed-length run of `steps` steps with `seed`, to its end and its readiness suite's.
async function trainRun(seed, steps, runs) {
  await page.fill('#setting-seed', String(seed));
  await page.fill('#setting-total-steps', String(steps));
  await page.fill('#setting-eval-interval', String(steps / 2));
  await page.uncheck('#setting-until-flying');
  await button('Start training').click();
  await page.waitForFunction(
    (n) => window.__rotorlab.runs.size === n && window.__rotorlab.page.readinessRun === null,
    runs,
    { timeout: 120000 },
  );
}

async function download(click, file) {
  const [d] = await Promise.all([page.waitForEvent('download'), click()]);
  const saved = path.join(dir, file);
  await d.saveAs(saved);
  return { name: d.suggestedFilename(), text: fs.readFileSync(saved, 'utf8') };
}

// The session's policy on the figure eight: deterministic (seed 1), so a fingerprint of it.
const flyFigureEight = () =>
  page.evaluate(async () => {
    const r = await window.__rotorlab.client.request('figure-eight', { period: 5.5, scale: 1, cycles: 1 });
    let sum = 0;
    for (const v of r.flight.frames) sum += v;
    return { steps: r.steps, rmse: r.rmse, crashed: r.crashed, sum };
  });

const session = pageSession('rotorlab-runs-e2e-');
beforeAll(() => ({ page, dir } = session));

describe('compare runs', () => {
  test('two finished runs are listed, newest first, with settings, time to flying and final evaluation', async () => {
    expect(await page.textContent('#runs .run-note')).toMatch('Finished runs are listed here');
    for (const [seed, run] of [
      [1, 1],
      [2, 2],
    ]) {
      await trainRun(seed, 3000, run);
      firstHeader[run] = await download(() => button('Download policy header').click(), `first_${run}.h`);
      figureEight[run] = await flyFigureEight();
    }
    expect(firstHeader[1].name).toBe('rotorlab_policy_crazyflie_seed1_3k.h');
    expect(firstHeader[2].name).toBe('rotorlab_policy_crazyflie_seed2_3k.h');
    // The readiness suite had flown: the header it downloaded carries its verdict.
    expect(firstHeader[1].text).toMatch(/\n \* (ready|NOT ready): \d+ of 15 conditions pass/);
    expect(figureEight[1]).not.toEqual(figureEight[2]); // two policies

    const items = await listed();
    expect(items.map((i) => i.run)).toEqual([2, 1]);
    expect(items[1].text).toMatch("Run 1: rotorlab's recipe, TD3, crazyflie, seed 1");
    expect(items[0].text).toMatch('Run 2: ');
    expect(items[0].text).toMatch('seed 2');
    for (const { text } of items) {
      expect(text).toMatch(/3,000 steps in \d+\.\d s; (did not fly|flew at step [\d,]+ after \d+\.\d s); final evaluation at step 3,000: length \d+ \/ 500, return -?\d+/);
    }
    expect(await page.isHidden('#error')).toBe(true);
  });

  test("their curves are overlaid on both charts, each run's own points", async () => {
    const series = () => page.evaluate(() => [window.__rotorlab.curves.length.series.length, window.__rotorlab.curves.ret.series.length]);
    expect(await series()).toEqual([4, 4]); // step, mean and the band: the live run alone
    await page.getByRole('checkbox', { name: 'Overlay run 1' }).check();
    await page.getByRole('checkbox', { name: 'Overlay run 2' }).check();
    expect(await series()).toEqual([6, 6]);
    const drawn = await page.evaluate(() => {
      const u = window.__rotorlab.curves.length;
      const r = window.__rotorlab.curves.ret;
      return { labels: u.series.slice(4).map((s) => s.label), x: u.data[0], length: u.data.slice(4), ret: r.data.slice(4) };
    });
    expect(drawn.labels).toEqual(['run 1: TD3, crazyflie, seed 1', 'run 2: TD3, crazyflie, seed 2']);
    const runs = await page.evaluate(() => window.__rotorlab.runs.runs.map((r) => r.evaluations));
    expect(runs.map((e) => e.length)).toEqual([2, 2]);
    runs.forEach((evaluations, k) => {
      for (const e of evaluations) {
        const i = drawn.x.indexOf(e.step);
        expect(i).toBeGreaterThanOrEqual(0);
        expect(drawn.length[k][i]).toBe(e.lengthMean);
        expect(drawn.ret[k][i]).toBe(e.returnMean);
      }
    });
    await page.getByRole('checkbox', { name: 'Overlay run 1' }).uncheck();
    expect(await series()).toEqual([5, 5]);
    expect(await page.evaluate(() => window.__rotorlab.curves.length.series[4].label)).toBe('run 2: TD3, crazyflie, seed 2');
  });

  test('run 1 is flown again: its policy is the session, its curve and settings are back', async () => {
    await button('Re-fly run 1').click();
    await page.waitForFunction(() => /Re-flying run 1/.test(document.getElementById('status').textContent), null, { timeout: 20000 });
    expect(await page.isHidden('#error')).toBe(true);
    expect(await page.inputValue('#setting-seed')).toBe('1');
    expect(await page.evaluate(() => window.__rotorlab.curves.points())).toBe(2);
    expect(await page.evaluate(() => window.__rotorlab.page.state)).toBe('finished');
    expect(await flyFigureEight()).toEqual(figureEight[1]);
    // Flown again, not finished again: the list holds the same two runs.
    expect((await listed()).map((i) => i.run)).toEqual([2, 1]);
  });

  test('re-flying while a run trains is refused in words; a new run, a bad checkpoint and Reset keep the list', async () => {
    await page.fill('#setting-total-steps', '20000');
    await button('Start training').click();
    await page.waitForFunction(() => window.__rotorlab.page.state === 'running', null, { timeout: 20000 });
    await button('Re-fly run 2').click();
    expect(await page.textContent('#error')).toBe(
      'Run 2 was not re-flown: a run is training and re-flying would replace it; let it finish or press Reset first',
    );
    expect(await page.evaluate(() => window.__rotorlab.page.state)).toBe('running');
    await button('Pause').click();
    await page.waitForFunction(() => window.__rotorlab.page.state === 'paused', null, { timeout: 20000 });
    const junk = path.join(dir, 'junk.ckpt');
    fs.writeFileSync(junk, 'not a checkpoint');
    await page.setInputFiles('#checkpoint-file', junk);
    await page.waitForFunction(() => /Could not load the checkpoint/.test(document.getElementById('error').textContent), null, { timeout: 20000 });
    await button('Reset').click();
    await page.waitForFunction(() => window.__rotorlab.page.state === 'idle', null, { timeout: 20000 });
    expect((await listed()).map((i) => i.run)).toEqual([2, 1]);
    // The overlay chosen before is still drawn.
    expect(await page.evaluate(() => window.__rotorlab.curves.length.series.length)).toBe(5);
    // After Reset a listed run flies again.
    await button('Re-fly run 2').click();
    await page.waitForFunction(() => /Re-flying run 2/.test(document.getElementById('status').textContent), null, { timeout: 20000 });
    expect(await flyFigureEight()).toEqual(figureEight[2]);
  });

  test("run 1 is downloaded again: the header text it downloaded first, readiness notes and all", async () => {
    const again = await download(() => button('Download the header of run 1').click(), 'again_1.h');
    expect(again.name).toBe(firstHeader[1].name);
    expect(again.text).toBe(firstHeader[1].text);
    expect(await page.isHidden('#error')).toBe(true);
  });

  test('a damaged entry is refused in words, and the session and the other runs stay', async () => {
    await page.evaluate(() => {
      window.__rotorlab.runs.get(1).checkpoint = new TextEncoder().encode('ROTORLAB-CHECKPOINT\n but cut short');
    });
    await button('Re-fly run 1').click();
    await page.waitForFunction(() => /Could not re-fly run 1/.test(document.getElementById('error').textContent), null, { timeout: 20000 });
    expect(await page.textContent('#error')).toMatch('Could not re-fly run 1: Could not load the checkpoint');
    expect(await page.textContent('#status')).toMatch('Re-flying run 2'); // the session it had
    expect(await flyFigureEight()).toEqual(figureEight[2]);
    expect((await listed()).map((i) => i.run)).toEqual([2, 1]);
  });
});
