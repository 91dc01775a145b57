// Reading a run directory in the tests (docs/outputs.md): timeseries.csv, shapes.csv, summary.json, and the
// meta + TVF1 frames that the viewer's server makes of them (used by the dev server and the benchmark when
// `tentacle view` is not available, and by the tests' expectations).
import fs from 'node:fs';
import path from 'node:path';
import { encodeTVF1 } from '../../../web/src/tvf1.js';

export function readCsv(file) {
  const text = fs.readFileSync(file, 'utf8').trimEnd().split('\n');
  const header = text[0].split(',');
  const rows = text.slice(1).map(l => l.split(',').map(v => (v === '' ? NaN : Number(v))));
  return { header, rows, col: name => header.indexOf(name) };
}

export function readRun(dir) {
  const ts = readCsv(path.join(dir, 'timeseries.csv'));
  const sh = readCsv(path.join(dir, 'shapes.csv'));
  const summary = JSON.parse(fs.readFileSync(path.join(dir, 'summary.json'), 'utf8'));
  const snaps = [];
  const ci = n => sh.col(n);
  for (const r of sh.rows) {
    const t = r[ci('t')];
    if (!snaps.length || snaps[snaps.length - 1].t !== t) snaps.push({ t, rows: [] });
    snaps[snaps.length - 1].rows.push(r);
  }
  return { dir, ts, sh, summary, snaps };
}

// the tip (tip_x, tip_y, tip_z) at time t, linear between timeseries rows
export function tipAt(run, t) {
  const { rows, col } = run.ts;
  const it = col('t'), ix = col('tip_x'), iy = col('tip_y'), iz = col('tip_z');
  let i = 0;
  while (i + 1 < rows.length && rows[i + 1][it] <= t) ++i;
  const j = Math.min(i + 1, rows.length - 1);
  const w = j === i ? 0 : (t - rows[i][it]) / (rows[j][it] - rows[i][it]);
  return [ix, iy, iz].map(c => rows[i][c] + w * (rows[j][c] - rows[i][c]));
}

export function lastShape(run) {
  const s = run.snaps[run.snaps.length - 1];
  const ix = run.sh.col('x'), iy = run.sh.col('y'), iz = run.sh.col('z');
  return { t: s.t, positions: s.rows.flatMap(r => [r[ix], r[iy], r[iz]]) };
}

function yamlNumber(text, key, section) {
  const start = section ? text.indexOf(`${section}:`) : 0;
  if (start < 0) return null;
  const m = new RegExp(`\\b${key}:\\s*([-0-9.eE+]+)`).exec(text.slice(start));
  return m ? Number(m[1]) : null;
}

export function metaOf(run) {
  const sc = run.summary.scenario;
  const resolved = fs.readFileSync(path.join(run.dir, 'resolved.yaml'), 'utf8');
  const chain = run.summary.diagnostics.plant === 'chain';
  const P = run.snaps.length ? run.snaps[0].rows.length : 0;
  const films = [];
  if (chain) {
    const nv = P - 1, d = sc.length / nv;
    const fl = yamlNumber(resolved, 'length', '  film') || d;
    for (let k = 0; k < sc.segments.length; ++k) films.push({ segment: k + 1, s0: sc.segments[k] - fl, s1: sc.segments[k] });
  }
  const sensorsEnabled = !/angle_network:\s*\n\s*enabled:\s*false/.test(resolved);
  return {
    name: sc.name, plant: run.summary.diagnostics.plant, dimension: sc.dimension, length: sc.length, radius: sc.length / 60,
    segments: sc.segments,
    phases: sc.phases.map(p => ({ name: p.name, t_start: p.t_start, t_end: p.t_end, locked: p.locked, controller: p.controller, target_kappa: p.target_kappa })),
    t_end: run.summary.t_end, status: run.summary.status, message: run.summary.message,
    sensors: { positions: sensorsEnabled ? sc.sensor_positions || [] : [], width: yamlNumber(resolved, 'width', 'angle_network') || 0 },
    films, world: { cylinder: sc.cylinder_radius ? { radius: sc.cylinder_radius } : null },
    tendons: chain, pressures: chain, target: null,
    series: run.ts.header, frames: { count: run.snaps.length, points: P },
  };
}

export function framesOf(run) {
  const F = run.snaps.length, P = F ? run.snaps[0].rows.length : 0;
  const c = n => run.sh.col(n);
  const t = new Float64Array(F), pos = new Float32Array(F * P * 3), ang = new Float32Array(F * P * 2);
  run.snaps.forEach((s, f) => {
    t[f] = s.t;
    s.rows.forEach((r, i) => {
      pos.set([r[c('x')], r[c('y')], r[c('z')]], (f * P + i) * 3);
      ang.set([r[c('theta')], r[c('q')]], (f * P + i) * 2);
    });
  });
  const R = run.ts.rows.length, C = run.ts.header.length;
  const st = new Float64Array(R), se = new Float32Array(R * C);
  run.ts.rows.forEach((r, i) => { st[i] = r[0]; se.set(r, i * C); });
  return encodeTVF1({}, [
    { name: 't', dtype: 'f64', shape: [F], data: t },
    { name: 'positions', dtype: 'f32', shape: [F, P, 3], data: pos },
    { name: 'angles', dtype: 'f32', shape: [F, P, 2], data: ang },
    { name: 'series_t', dtype: 'f64', shape: [R], data: st },
    { name: 'series', dtype: 'f32', shape: [R, C], data: se },
  ]);
}
