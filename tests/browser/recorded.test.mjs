// A recorded PDE run in the viewer (`tentacle view RUN_DIR --port 0`): the page loads without console
// errors, WebGL is up, the drawn tip lands on the run's own tip at three times, the slider sets the time,
// play advances it, single step moves to the next snapshot.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { makeRun, PDE_SETS, serve, launch, openViewer, afterFrame } from './lib/harness.mjs';
import { readRun } from './lib/rundir.mjs';
import { checkTipAt } from './lib/checks.mjs';
import { decodePng, magentaCentroid } from './lib/png.mjs';
import fs from 'node:fs';

let dir, run, server, browser, page, errors;

before(async () => {
  dir = makeRun(null, PDE_SETS, 'recorded');
  run = readRun(dir);
  server = await serve([dir]);
  ({ browser, page, errors } = await launch());
  await openViewer(page, server.url);
});

after(async () => {
  if (browser) await browser.close();
  if (server) await server.close();
});

test('the page loads with no console errors and WebGL up', async () => {
  const info = await page.evaluate(() => {
    const c = document.getElementById('scene');
    const gl = c.getContext('webgl2') || c.getContext('webgl');
    return { gl: !!gl && !gl.isContextLost(), runs: window.tentacle.runs.length, name: window.tentacle.runs[0].name, frames: window.tentacle.frameCount };
  });
  assert.ok(info.gl, 'a WebGL context');
  assert.equal(info.runs, 1);
  assert.equal(info.name, run.summary.scenario.name);
  assert.ok(info.frames >= 1, 'a frame was rendered');
  assert.deepEqual(errors, []);
});

test('the drawn tip is where the run says, at three times', async () => {
  for (const t of [0.1, 0.5, 0.92]) await checkTipAt(page, run, t);
  assert.deepEqual(errors, []);
});

test('the slider sets the time', async () => {
  const tEnd = run.summary.t_end;
  await afterFrame(page, () => {
    const s = document.getElementById('slider');
    s.value = '250';
    s.dispatchEvent(new Event('input', { bubbles: true }));
  });
  const t = await page.evaluate(() => window.tentacle.time);
  assert.ok(Math.abs(t - 0.25 * tEnd) < 1e-9, `slider at 25 %: t = ${t}`);
  await checkTipAt(page, run, t);
  // and the label follows
  const label = await page.evaluate(() => document.getElementById('tlabel').textContent);
  assert.equal(label, `${t.toFixed(3)} s`);
});

test('play advances the time, pause stops it, step goes to the next snapshot', async () => {
  await afterFrame(page, () => window.tentacle.setTime(0));
  await page.evaluate(() => window.tentacle.play());
  const f0 = await page.evaluate(() => window.tentacle.frameCount);
  await page.waitForFunction(f0 => window.tentacle.frameCount >= f0 + 5 && window.tentacle.time > 0, f0, { timeout: 60000 });
  await page.evaluate(() => window.tentacle.pause());
  const t1 = await page.evaluate(() => window.tentacle.time);
  assert.ok(t1 > 0, 'playing moved the time');
  // paused: frames rendered after this (forced by a camera preset) keep the time
  await afterFrame(page, () => window.tentacle.preset('xoz'));
  assert.equal(await page.evaluate(() => window.tentacle.time), t1);
  // step from a snapshot time to the next row/snapshot: forward by at most one snapshot interval (0.02 s)
  await afterFrame(page, () => window.tentacle.setTime(0.5));
  await afterFrame(page, () => document.getElementById('step').click());
  const t2 = await page.evaluate(() => window.tentacle.time);
  assert.ok(t2 > 0.5 && t2 <= 0.52 + 1e-9, `step from 0.5 went to ${t2}`);
  assert.deepEqual(errors, []);
});

test('the screenshot button saves the 3-D view as a PNG', async () => {
  await afterFrame(page, () => window.tentacle.setTime(0.5));
  const [download] = await Promise.all([page.waitForEvent('download', { timeout: 60000 }), page.click('#shot')]);
  assert.equal(download.suggestedFilename(), `${run.summary.scenario.name}-t0.500.png`);
  const file = await download.path();
  const img = decodePng(fs.readFileSync(file));
  const cam = await page.evaluate(() => window.tentacle.camera());
  assert.deepEqual([img.width, img.height], [cam.width, cam.height]);
  const tip = magentaCentroid(img);
  const hook = await page.evaluate(() => window.tentacle.tipScreen());
  assert.ok(tip && Math.hypot(tip.x - hook.x, tip.y - hook.y) <= 2, 'the saved image shows the tip where it is drawn');
  assert.deepEqual(errors, []);
});
