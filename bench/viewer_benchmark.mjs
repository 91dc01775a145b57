// The viewer's costs in headless Chromium on SwiftShader (software WebGL; docs/viewer.md, "Benchmarks"):
// playback frames per second for the PDE at N = 96 and the chain at N = 200 vertebrae, both 8 s runs with
// a snapshot every 1/60 s, and the page load of the 8 s PDE run on loopback (navigation to the first rendered
// frame). Prints a table.
//   bash scripts/build-web.sh && node bench/viewer_benchmark.mjs [--seconds S] [--size WxH] [--repeat N]
// env TENTACLE_CLI (default build/tentacle), TENTACLE_WEB_DIR (default build/web). Served by `tentacle view`.
import os from 'node:os';
import { makeRun, serve, launch, openViewer } from '../tests/browser/lib/harness.mjs';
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
  const loads = [], fps = [];
  for (let r = 0; r < Number(opt.repeat); ++r) {
    const t0 = Date.now();
    await openViewer(page, server.url);
    await page.waitForFunction(() => window.tentacle.frameCount >= 1);
    loads.push(Date.now() - t0);
    // playback: count rendered frames over opt.seconds of wall time while playing at 1x
    await page.evaluate(() => { window.tentacle.setTime(0); window.tentacle.play(); });
    const f0 = await page.evaluate(() => [window.tentacle.frameCount, performance.now()]);
    await new Promise(res => setTimeout(res, Number(opt.seconds) * 1000));
    const f1 = await page.evaluate(() => [window.tentacle.frameCount, performance.now()]);
    await page.evaluate(() => window.tentacle.pause());
    fps.push(((f1[0] - f0[0]) * 1000) / (f1[1] - f0[1]));
  }
  rows.push({ name: c.name, frames: run.snaps.length, points: run.snaps[0].rows.length, fps: median(fps), load: median(loads), errors: errors.length });
  await browser.close();
  await server.close();
}
console.log(`viewer benchmark: ${W}x${H}, SwiftShader, ${os.cpus().length} cores, load average ${os.loadavg()[0].toFixed(2)}, median of ${opt.repeat}`);
console.log('| run | snapshots | points | playback fps | page load (ms) |');
console.log('|---|---|---|---|---|');
for (const r of rows) console.log(`| ${r.name} | ${r.frames} | ${r.points} | ${r.fps.toFixed(1)} | ${r.load} |${r.errors ? ` (${r.errors} page errors)` : ''}`);
