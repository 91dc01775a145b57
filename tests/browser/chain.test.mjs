// A recorded chain run (the paper's experiment, shortened to 0.9 s) in the viewer: no console errors, the
// vertebrae drawn, the three phases marked on the timeline with their locked segments in the HUD, the drawn
// tip on the run's own tip at three times (one per phase).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { makeRun, CHAIN_SCENARIO, CHAIN_SETS, serve, launch, openViewer, afterFrame } from './lib/harness.mjs';
import { readRun } from './lib/rundir.mjs';
import { checkTipAt } from './lib/checks.mjs';

let dir, run, server, browser, page, errors;

before(async () => {
  dir = makeRun(CHAIN_SCENARIO, CHAIN_SETS, 'chain');
  run = readRun(dir);
  server = await serve([dir]);
  ({ browser, page, errors } = await launch());
  await openViewer(page, server.url);
});

after(async () => {
  if (browser) await browser.close();
  if (server) await server.close();
});

test('the chain loads with its phases', async () => {
  const info = await page.evaluate(() => ({
    plant: window.tentacle.runs[0].plant,
    markers: [...document.querySelectorAll('#markers span')].map(s => s.textContent),
  }));
  assert.equal(info.plant, 'chain');
  assert.deepEqual(info.markers, ['step1', 'lock', 'step2']);
  await afterFrame(page, () => window.tentacle.setTime(0.45));
  const hud = await page.evaluate(() => document.getElementById('hud').textContent);
  assert.match(hud, /phase\s+lock\s+locked \[1, 2\]/);
  assert.deepEqual(errors, []);
});

test('the drawn tip is where the run says, in each phase', async () => {
  for (const t of [0.2, 0.44, 0.86]) await checkTipAt(page, run, t);
  assert.deepEqual(errors, []);
});
