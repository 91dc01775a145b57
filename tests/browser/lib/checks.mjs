// Checks shared by the recorded-run tests: the rendered tip against the run's own tip position.
import assert from 'node:assert/strict';
import { afterFrame, canvasShot, project } from './harness.mjs';
import { decodePng, magentaCentroid } from './png.mjs';
import { tipAt } from './rundir.mjs';

export const TIP_TOLERANCE_PX = 2; // measured: 0.1-0.6 px; 2 cm off at the tip is 3 px at 640x400

// at time t: the magenta tip's centroid in a screenshot is within TIP_TOLERANCE_PX of the projection of the
// run's tip_x/y/z (timeseries.csv) through the page's camera; returns the centroid
export async function checkTipAt(page, run, t, shotFile) {
  await afterFrame(page, t => window.tentacle.setTime(t), t);
  const time = await page.evaluate(() => window.tentacle.time);
  assert.ok(Math.abs(time - t) < 1e-9, `setTime(${t}) left the time at ${time}`);
  const cam = await page.evaluate(() => window.tentacle.camera());
  const expected = project(cam, tipAt(run, t));
  const img = decodePng(await canvasShot(page, shotFile));
  assert.equal(img.width, cam.width, 'the screenshot is as wide as the canvas');
  const got = magentaCentroid(img);
  assert.ok(got, `no magenta tip in the screenshot at t = ${t}`);
  const d = Math.hypot(got.x - expected.x, got.y - expected.y);
  assert.ok(d <= TIP_TOLERANCE_PX,
    `t = ${t}: the drawn tip (${got.x.toFixed(1)}, ${got.y.toFixed(1)}) is ${d.toFixed(2)} px from the projected tip_x/y/z (${expected.x.toFixed(1)}, ${expected.y.toFixed(1)})`);
  if (process.env.TENTACLE_TEST_VERBOSE) console.log(`t = ${t}: tip ${d.toFixed(2)} px off (${got.n} px)`);
  const hook = await page.evaluate(() => window.tentacle.tipScreen());
  assert.ok(Math.hypot(hook.x - expected.x, hook.y - expected.y) <= TIP_TOLERANCE_PX, 'tipScreen() agrees');
  return got;
}
