// The viewer's costs in headless Chromium on SwiftShader (software WebGL; docs/viewer.md, "Benchmarks"):
// playback frames per second for the PDE at N = 96 and the chain at N = 200 vertebrae, both 8 s runs with
// a snapshot every 1/60 s, and the page load of the 8 s PDE run on loopback (navigation to the first rendered
// frame), and live mode's cost: the default scenario (Sequence 1, 4 s) run `--view --as-fast` with a page
// connected (simulated seconds per wall second from the page's resume to the end message) against the same run
// without the viewer (summary.json's wall_seconds). Prints two tables.
//   bash scripts/build-web.sh && node bench/viewer_benchmark.mjs [--seconds S] [--size WxH] [--repeat N]
// env TENTACLE_CLI (default build/tentacle), TENTACLE_WEB_DIR (default build/web). Served by `tentacle view`.
import os from 'node:os';
import fs from 'node:fs';
import path from 'node:path';
import { makeRun, serve, launch, openViewer, tempDir, startPrintingUrl, stop } from '../tests/browser/lib/harness.mjs';
import { readRun } from '../tests/browser/lib/rundir.mjs';

const opt = { seconds: 5, size: '640x400', repeat: 3 };
for (let i = 2; i < process.argv.length; i += 2) opt[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
const [W, H] = opt.size.split('x').map(Number);
const snap = 1 / 60;

const cases = [
  { name: 'PDE, N = 96 (seq1, 8 s)', scenario: null,
    sets: ['plant.nodes=96', 'phases[0].duration=8', 'output.snapshots=[0]', `output.snapshot_every=${snap}`] },
  { name: 'chain, N = 200 (experiment, 8.25 s)', scenario: 'scenarios/paper/experiment.yaml',
    sets: ['plant.vertebrae=200', 'plant.nodes=200', 'plant.chain.joint_stiffness=300', 'output.snapshots=[0]', `output.snapshot_every=${snap}`] },
];

const median = a => [...a].sort((x, y) => x - y)[Math.floor(a.length / 2)];
const rows = [];
for (const c of cases) {
  const dir = makeRun(c.scenario, c.sets, 'bench');
  const run = readRun(dir);
  const server = await serve([dir]);
  const { browser, page, errors } = await launch();
  await page.setViewportSize({ width: W, height: H });
  const loads = [], fps = [], fpsNoAa = [];
  const playback = async () => { // frames rendered over opt.seconds of wall time while playing at 1x
    await page.evaluate(() => { window.tentacle.setTime(0); window.tentacle.play(); });
    const f0 = await page.evaluate(() => [window.tentacle.frameCount, performance.now()]);
    await new Promise(res => setTimeout(res, Number(opt.seconds) * 1000));
    const f1 = await page.evaluate(() => [window.tentacle.frameCount, performance.now()]);
    await page.evaluate(() => window.tentacle.pause());
    return ((f1[0] - f0[0]) * 1000) / (f1[1] - f0[1]);
  };
  for (let r = 0; r < Number(opt.repeat); ++r) {
    const t0 = Date.now();
    await openViewer(page, server.url);
    await page.waitForFunction(() => window.tentacle.frameCount >= 1);
    loads.push(Date.now() - t0);
    fps.push(await playback());
    await openViewer(page, `${server.url}&aa=0`);
    fpsNoAa.push(await playback());
  }
  rows.push({ name: c.name, frames: run.snaps.length, points: run.snaps[0].rows.length, fps: median(fps), fpsNoAa: median(fpsNoAa), load: median(loads), errors: errors.length });
  await browser.close();
  await server.close();
}
console.log(`viewer benchmark: ${W}x${H}, SwiftShader, ${os.cpus().length} cores, load average ${os.loadavg()[0].toFixed(2)}, median of ${opt.repeat}`);
console.log('| run | snapshots | points | playback fps | fps without antialiasing (?aa=0) | page load (ms) |');
console.log('|---|---|---|---|---|---|');
for (const r of rows) console.log(`| ${r.name} | ${r.frames} | ${r.points} | ${r.fps.toFixed(1)} | ${r.fpsNoAa.toFixed(1)} | ${r.load} |${r.errors ? ` (${r.errors} page errors)` : ''}`);

// live mode's cost on the simulation's speed
const liveRows = [];
for (let r = 0; r < Number(opt.repeat); ++r) {
  const plain = makeRun(null, [], 'bench-plain');
  const plainRtf = 4 / JSON.parse(fs.readFileSync(path.join(plain, 'summary.json'), 'utf8')).wall_seconds;
  const dir = path.join(tempDir('bench-live'), 'run');
  const s = await startPrintingUrl(['run', '--out', dir, '--quiet', '--view', '--view-port', '0', '--as-fast', '--paused']);
  const { browser, page } = await launch();
  await page.setViewportSize({ width: W, height: H });
  await openViewer(page, s.url);
  await page.waitForFunction(() => window.tentacle.liveFrames >= 1);
  const wall = await page.evaluate(() => new Promise(resolve => {
    const t0 = performance.now();
    const n0 = window.tentacle.messages.length;
    window.tentacle.play();
    const poll = () => (window.tentacle.messages.slice(n0).some(m => m.type === 'end') ? resolve(performance.now() - t0) : setTimeout(poll, 5));
    poll();
  }));
  const frames = await page.evaluate(() => window.tentacle.liveFrames);
  liveRows.push({ plainRtf, liveRtf: 4 / (wall / 1000), frames });
  await browser.close();
  await stop(s.proc);
}
console.log('');
console.log('| Sequence 1, 4 s, as fast as it goes | real-time factor |');
console.log('|---|---|');
console.log(`| tentacle run | ${median(liveRows.map(r => r.plainRtf)).toFixed(1)} |`);
console.log(`| tentacle run --view --as-fast, one page connected (${median(liveRows.map(r => r.frames))} frames drawn) | ${median(liveRows.map(r => r.liveRtf)).toFixed(1)} |`);
