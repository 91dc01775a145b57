// A recorded chain run with world objects (docs/contact.md) under a rotated, translated base pose: a 3-D
// cantilever clamped nearly horizontally, pushed down by a tip load onto a table (a contact plane), next to a
// drawn-only sphere, the arm's contact radius per segment; overlaid, a distributed run under a rotated base pose.
// The page loads without console errors, both objects are in the scene, the vertebrae and the tube's rings are
// drawn along the runs' points (both plants' angles are in the base frame, meta.angles_frame, which the page turns by
// the base rotation: a chain writing world angles would be drawn off its joints), the vertebrae have the contact radius, the tip lands on its projected tip_x/y/z, the table's grasp force is in
// the HUD and its normal forces are drawn as arrows.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { tempDir, makeRun, PDE_SETS, serve, launch, openViewer, afterFrame } from './lib/harness.mjs';
import { readRun } from './lib/rundir.mjs';
import { checkTipAt } from './lib/checks.mjs';

const SCENARIO = `name: world_objects_view
description: "browser test: a chain on a table under a rotated base pose"
plant:
  kind: chain
  dimension: 3
  gravity: off
  vertebrae: 24
  segments: [0.5, 1.0]
  base_pose: {position: [0.1, -0.05, 0.2], rotation: [0.25, 1.65, 0.1]}
  chain:
    joint_springs: continuum
    EI: 1.5
    GJ: 1.5
    actuator: tip_couple
    joint_damping: 1.0
integrator: {dt: 1.0e-2}
loads:
  - {kind: point, force: [0, 0, -3.0]}
sensors:
  angle_network: {enabled: false}
  tip_curvature: {enabled: false}
controller: {kind: none, rate_hz: 100}
phases:
  - {name: settle, duration: 3.0}
output: {sample_every: 0.02, snapshots: [0], snapshot_every: 0.1}
world:
  objects:
    - {kind: plane, name: table, point: [0, 0, 0], normal: [0, 0, 1], friction: 0.5}
    - {kind: sphere, name: ball, point: [0.5, 0.45, 0.25], radius: 0.12, contact: false}
  contact: {arm_radius: [0.03, 0.02]}
`;

let dir, run, pdeDir, server, browser, page, errors;

before(async () => {
  const file = path.join(tempDir('world-scenario'), 'world.yaml');
  fs.writeFileSync(file, SCENARIO);
  dir = makeRun(file, [], 'world');
  run = readRun(dir);
  pdeDir = makeRun(null, [...PDE_SETS, 'plant.gravity=off', 'plant.base_pose.rotation=[0,0.5,0]',
    'plant.base_pose.position=[0.1,0,0.2]'], 'world-pde');
  server = await serve([dir, pdeDir]);
  ({ browser, page, errors } = await launch());
  await openViewer(page, server.url);
});

after(async () => {
  if (browser) await browser.close();
  if (server) await server.close();
});

const last = name => run.ts.rows[run.ts.rows.length - 1][run.ts.col(name)];

test('the objects are in the scene', async () => {
  const w = await page.evaluate(() => window.tentacle.world());
  assert.deepEqual(w.objects.map(o => [o.kind, o.name, o.contact, o.visible]),
    [['plane', 'table', true, true], ['sphere', 'ball', false, true]]);
  const [meta, pde] = await page.evaluate(() => window.tentacle.runs);
  assert.deepEqual(meta.base_pose.rotation, [0.25, 1.65, 0.1]);
  assert.equal(meta.angles_frame, 'base');
  assert.deepEqual(meta.world.arm_radius, [0.03, 0.02]);
  assert.deepEqual(pde.base_pose.rotation, [0, 0.5, 0]);
  assert.equal(pde.angles_frame, 'base');
  assert.deepEqual(errors, []);
});

test('the vertebrae are drawn in the frame of the positions and with the contact radius', async () => {
  for (const t of [0, 0.5, 1]) {
    await afterFrame(page, t => window.tentacle.setTime(t), t);
    const w = await page.evaluate(() => window.tentacle.world());
    // turned by the base rotation once too often (or, distributed, not at all) the frames would be 0.5-1.7 rad off
    assert.ok(w.misalign[0] < 1e-3, `t = ${t}: a vertebra is ${w.misalign[0]} rad off its points`);
    // the tube's rings: the mean tangent of two neighbouring rings against the chord between their points (the
    // positions are the angles' tangent integrated: second order in ds = 1/96 m)
    assert.ok(w.misalign[1] < 1e-3, `t = ${t}: a ring of the distributed run is ${w.misalign[1]} rad off its points`);
    assert.ok(Math.abs(w.radii[0] - 0.03) < 1e-7 && Math.abs(w.radii[20] - 0.02) < 1e-7, `radii ${w.radii}`); // float32
    if (process.env.TENTACLE_TEST_VERBOSE) console.log(`t = ${t}: misalign ${w.misalign}`);
  }
});

test('the tip lands on its projected tip_x/y/z under the rotated base pose', async () => {
  await afterFrame(page, () => window.tentacle.preset('3d'));
  for (const t of [0, 0.5, 3]) await checkTipAt(page, run, t);
  assert.deepEqual(errors, []);
});

test('the grasp force is in the HUD and the normal forces are arrows', async () => {
  const force = last('contact_table_force');
  assert.ok(force > 0.1, `the arm rests on the table (grasp force ${force} N)`);
  const tEnd = run.summary.t_end;
  await afterFrame(page, t => window.tentacle.setTime(t), tEnd);
  const w = await page.evaluate(() => window.tentacle.world());
  assert.equal(w.contact.length, 1);
  assert.equal(w.contact[0].name, 'table');
  assert.ok(Math.abs(w.contact[0].force - force) <= 1e-5 * Math.max(1, force), `HUD hook ${w.contact[0].force} vs ${force}`);
  let touching = 0;
  for (let v = 0; v < 24; ++v) if (last(`contact_table_fn${v}`) > 0) ++touching;
  assert.equal(w.arrows, touching, 'one arrow per vertebra with a normal force');
  const hud = await page.evaluate(() => document.getElementById('hud').textContent);
  assert.match(hud, new RegExp(`table  F = ${force.toFixed(3)} N`));
  // the plots show the grasp force by default
  const plots = await page.evaluate(() => [...document.querySelectorAll('#plot-area .u-legend')].map(e => e.textContent));
  assert.ok(plots.some(p => p.includes('contact_table_force')), `plots: ${plots.join(' | ')}`);
  assert.deepEqual(errors, []);
});
