// Live physics commands from the page (`tentacle run --view`, Theorem 2 on the tip curvature sensor): a new target
// typed into the live panel and sent moves the run's tip curvature to it, and commands.csv logs it at the step the
// ack names; dragging the tip pushes it (a push with a non-zero force while dragging, zero on release), logged too.
// Waits on acks and frame counters, never on wall time.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { tempDir, startPrintingUrl, stop, launch, openViewer } from './lib/harness.mjs';
import { readRun } from './lib/rundir.mjs';

let dir, proc, browser, page, errors;
const sets = ['controller.kind=theorem2', 'controller.kappa_tip=[3.0, 0.0]', 'controller.k1=[0.5, 0.5]',
  'controller.k2=[0.05, 0.05]', 'phases[0].duration=3', 'output.snapshots=[0]'];

before(async () => {
  dir = path.join(tempDir('live-commands'), 'run');
  const args = ['run', '--out', dir, '--quiet', '--view', '--view-port', '0', '--paused', '--speed', '2'];
  for (const s of sets) args.push('--set', s);
  const s = await startPrintingUrl(args);
  proc = s.proc;
  ({ browser, page, errors } = await launch());
  await openViewer(page, s.url);
});

after(async () => {
  if (browser) await browser.close();
  if (proc) await stop(proc);
});

const waitFor = (fn, arg) => page.waitForFunction(fn, arg, { timeout: 120000 });
const acks = command => page.evaluate(c => window.tentacle.messages.filter(m => m.type === 'ack' && m.command === c), command);

test('live: a target sent from the panel moves the tip curvature; a tip drag pushes; both logged', async () => {
  await waitFor(() => window.tentacle.liveFrames >= 1 && window.tentacle.lastLiveFrame.paused);
  await page.click('#live-controls > .lil-title'); // the panel opens (collapsed at first)
  await page.waitForSelector('#live-target-theta input');
  // a tip drag while paused at t = 0: a push with a force, then zero on release
  const tip = await page.evaluate(() => window.tentacle.tipScreen());
  const box = await page.locator('#scene').boundingBox();
  await page.mouse.move(box.x + tip.x, box.y + tip.y);
  await page.mouse.down();
  await page.mouse.move(box.x + tip.x + 30, box.y + tip.y, { steps: 3 });
  await waitFor(() => window.tentacle.messages.some(m => m.type === 'ack' && m.command === 'push' && m.value.some(v => v !== 0)));
  await page.mouse.up();
  await waitFor(() => window.tentacle.messages.some(m => m.type === 'ack' && m.command === 'push' && m.value.every(v => v === 0)));
  // run, then send the new target once the run is under way
  await page.click('#play');
  await waitFor(() => window.tentacle.lastLiveFrame.t > 0.5 && !window.tentacle.lastLiveFrame.paused);
  await page.fill('#live-target-theta input', '1');
  await page.locator('#live-target-theta input').press('Enter');
  await page.click('#live-send-target button');
  await waitFor(() => window.tentacle.messages.some(m => m.type === 'ack' && m.command === 'target'));
  const [ack] = await acks('target');
  assert.deepEqual(ack.value, [1, 0]);
  assert.ok(ack.step > 0, `the target took effect at step ${ack.step}`);
  await waitFor(() => window.tentacle.messages.some(m => m.type === 'end'));

  // the run: at the target's step near the old target, at the end near the new one
  const run = readRun(dir);
  const it = run.ts.col('t'), ik = run.ts.col('kappa_tip_theta');
  const at = run.ts.rows.filter(r => r[it] <= ack.t + 1e-12).pop();
  const last = run.ts.rows[run.ts.rows.length - 1];
  assert.ok(Math.abs(at[ik] - 3) < 0.3, `kappa_tip at the command ${at[ik]}, the old target 3`);
  assert.ok(Math.abs(last[ik] - 1) < 0.05, `kappa_tip at the end ${last[ik]}, the new target 1`);

  // commands.csv: the pushes at step 0, resume, the target at the ack's step
  const lines = fs.readFileSync(path.join(dir, 'commands.csv'), 'utf8').trim().split('\n').slice(1).map(l => l.split(','));
  const target = lines.filter(l => l[2] === 'target');
  assert.equal(target.length, 1);
  assert.equal(Number(target[0][0]), ack.step);
  assert.equal(target[0][3], '1 0');
  const pushes = lines.filter(l => l[2] === 'push');
  assert.ok(pushes.length >= 2, `${pushes.length} pushes logged`);
  assert.ok(pushes.every(l => l[0] === '0'), 'the pushes happened while paused at step 0');
  assert.equal(pushes[pushes.length - 1][3], '0 0 0');
  assert.deepEqual(errors, []);
});
