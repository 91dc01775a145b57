// Live mode (`tentacle run SCENARIO --view --paused --speed 1`): the page connects to the WebSocket and draws
// the frames as they come; resume starts the run, pause takes effect (the frames stop at the step the ack
// names; one step then moves exactly one step), everything is logged in commands.csv, and the last frame equals
// the run's last shape (shapes.csv's final snapshot).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { tempDir, startPrintingUrl, stop, launch, openViewer, PDE_SETS } from './lib/harness.mjs';
import { readRun, lastShape, readCsv } from './lib/rundir.mjs';

let dir, proc, browser, page, errors;
const sets = PDE_SETS.map(s => (s.startsWith('phases[0].duration') ? 'phases[0].duration=2' : s));

before(async () => {
  dir = path.join(tempDir('live'), 'run');
  const args = ['run', '--out', dir, '--quiet', '--view', '--view-port', '0', '--paused', '--speed', '1'];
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
const messages = type => page.evaluate(type => window.tentacle.messages.filter(m => m.type === type), type);

test('live: frames arrive, pause and step take effect, the last frame is the run\'s last shape', async () => {
  // paused at t = 0: the first frame
  await waitFor(() => window.tentacle.liveFrames >= 1 && window.tentacle.lastLiveFrame.paused);
  assert.equal(await page.evaluate(() => window.tentacle.lastLiveFrame.step), 0);
  assert.equal(await page.evaluate(() => window.tentacle.live), true);
  // resume (the play button), then pause (the same button) once frames show the run moving
  await page.click('#play');
  await waitFor(() => window.tentacle.lastLiveFrame.step > 0 && !window.tentacle.lastLiveFrame.paused);
  await page.click('#play');
  await waitFor(() => window.tentacle.messages.some(m => m.type === 'ack' && m.command === 'pause'));
  const [pauseAck] = await messages('ack').then(a => a.filter(m => m.command === 'pause'));
  // the frame published on the pause: at the ack's step, paused
  await waitFor(s => window.tentacle.lastLiveFrame.paused && window.tentacle.lastLiveFrame.step === s, pauseAck.step);
  const pausedT = await page.evaluate(() => window.tentacle.lastLiveFrame.t);
  assert.ok(pausedT < 2, `paused at t = ${pausedT}, before the end`);
  // one step while paused: exactly one step further, still paused
  await page.click('#step');
  await waitFor(s => window.tentacle.lastLiveFrame.step === s + 1 && window.tentacle.lastLiveFrame.paused, pauseAck.step);
  const f = await page.evaluate(() => window.tentacle.liveFrames);
  // resume to the end
  await page.click('#play');
  await waitFor(() => window.tentacle.messages.some(m => m.type === 'end'));
  await waitFor(f => window.tentacle.liveFrames > f && window.tentacle.lastLiveFrame.t >= 2 - 1e-9, f);
  const [end] = await messages('end');
  assert.equal(end.status, 'ok');

  // the run directory is published before the end message: compare with it
  const run = readRun(dir);
  const want = lastShape(run);
  const got = await page.evaluate(() => window.tentacle.lastLiveFrame);
  assert.ok(Math.abs(got.t - want.t) < 1e-9, `last frame at t = ${got.t}, last snapshot at ${want.t}`);
  assert.equal(got.positions.length, want.positions.length);
  const worst = Math.max(...got.positions.map((v, i) => Math.abs(v - want.positions[i])));
  assert.ok(worst < 1e-6, `the last frame differs from shapes.csv's last snapshot by ${worst} m`);

  // commands.csv: resume, pause (at the ack's step), step 1, resume
  const log = readCsv(path.join(dir, 'commands.csv'));
  assert.deepEqual(log.header, ['step', 't', 'command', 'value']);
  const lines = fs.readFileSync(path.join(dir, 'commands.csv'), 'utf8').trim().split('\n').slice(1).map(l => l.split(','));
  assert.deepEqual(lines.map(l => l[2]), ['resume', 'pause', 'step', 'resume']);
  assert.equal(Number(lines[1][0]), pauseAck.step);
  assert.equal(Number(lines[2][3]), 1);
  assert.deepEqual(errors, []);
});
