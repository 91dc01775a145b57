// The page's sampling of a run (web/src/data.js): snapshots interpolated linearly and clamped at the ends,
// series values by name, the phase at a time, live frames appended with growing storage.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { bracket, makeRun, sampleShape, seriesValue, phaseAt, makeLiveRun, appendLiveFrame } from '../../web/src/data.js';

const arr = (data, shape) => ({ data, shape });
// two snapshots (t = 0, 1) of P = 2 points; series rows at t = 0, 0.5, 1 with columns t, a
function run() {
  const meta = { name: 'x', series: ['t', 'a'], phases: [{ name: 'p0', t_start: 0 }, { name: 'p1', t_start: 0.6 }] };
  return makeRun(meta, { arrays: {
    t: arr(Float64Array.of(0, 1), [2]),
    positions: arr(Float32Array.of(0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0), [2, 2, 3]),
    angles: arr(Float32Array.of(1, 2, 1, 2, 3, 4, 3, 4), [2, 2, 2]),
    series_t: arr(Float64Array.of(0, 0.5, 1), [3]),
    series: arr(Float32Array.of(0, 10, 0.5, NaN, 1, 30), [3, 2]),
  } });
}

test('bracket finds the interval and the weight, clamped', () => {
  const t = Float64Array.of(0, 1, 3);
  assert.deepEqual(bracket(t, 3, -1), [0, 0]);
  assert.deepEqual(bracket(t, 3, 0.25), [0, 0.25]);
  assert.deepEqual(bracket(t, 3, 2), [1, 0.5]);
  assert.deepEqual(bracket(t, 3, 5), [2, 0]);
  assert.deepEqual(bracket(t, 1, 5), [0, 0]);
});

test('shapes interpolate between snapshots', () => {
  const r = run();
  const pos = new Float32Array(6), ang = new Float32Array(4);
  assert.ok(sampleShape(r, 0.25, pos, ang));
  assert.deepEqual(Array.from(pos), [0, 0, 0, 0.25, 0, 0.75]);
  assert.deepEqual(Array.from(ang), [1.5, 2.5, 1.5, 2.5]);
  sampleShape(r, 7, pos, ang);
  assert.deepEqual(Array.from(pos), [0, 0, 0, 1, 0, 0]);
});

test('series values by name, NaN where a cell is empty or the column is unknown', () => {
  const r = run();
  assert.equal(seriesValue(r, 'a', 0), 10);
  assert.equal(seriesValue(r, 'a', 1), 30);
  assert.ok(Number.isNaN(seriesValue(r, 'a', 0.75)));
  assert.ok(Number.isNaN(seriesValue(r, 'nope', 0.5)));
  assert.equal(seriesValue(r, 't', 0.25), 0.25);
});

test('the phase at a time', () => {
  const { meta } = run();
  assert.equal(phaseAt(meta, 0), 0);
  assert.equal(phaseAt(meta, 0.59), 0);
  assert.equal(phaseAt(meta, 0.6), 1);
  assert.equal(phaseAt(meta, 9), 1);
});

test('live frames: the newest shape, the rows kept (storage grows)', () => {
  const r = makeLiveRun({ series: ['t', 'a'], frames: { points: 2 } });
  for (let i = 0; i < 100; ++i)
    appendLiveFrame(r, { t: i / 10 }, {
      positions: arr(Float32Array.of(i, 0, 0, i, 0, 1), [2, 3]), angles: arr(Float32Array.of(0, 0, 0, 0), [2, 2]),
      row: arr(Float32Array.of(i / 10, 2 * i), [2]),
    });
  assert.equal(r.R, 100);
  assert.deepEqual(Array.from(r.positions), [99, 0, 0, 99, 0, 1]);
  assert.equal(seriesValue(r, 'a', 5), 100);
  assert.equal(seriesValue(r, 'a', 9.9), 198);
});
