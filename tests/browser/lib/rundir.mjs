// Reading a run directory in the tests (docs/outputs.md): timeseries.csv, shapes.csv, summary.json: what the
// tests expect the viewer to show.
import fs from 'node:fs';
import path from 'node:path';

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
