// Where the runs come from: an exported page (<script id="tentacle-data">), the server's /api/runs, or the
// live WebSocket. A run: {meta, t (snapshot times), positions [F*P*3], angles [F*P*2], seriesT, series [R*C],
// P, C, F, R, live}. Sampling interpolates linearly between snapshots (and between series rows).
import { decodeTVF1, base64ToBytes } from './tvf1.js';

export function makeRun(meta, tvf) {
  const a = tvf.arrays;
  const need = ['t', 'positions', 'angles'];
  for (const n of need) if (!a[n]) throw new Error(`frames of run ${meta.name}: no array "${n}"`);
  const F = a.t.shape[0];
  const P = a.positions.shape[1] || 0;
  const series = a.series ? a.series.data : new Float32Array(0);
  const seriesT = a.series_t ? a.series_t.data : new Float64Array(0);
  const C = a.series ? (a.series.shape[1] || 0) : 0;
  return {
    meta, F, P, C, R: seriesT.length, live: false,
    t: a.t.data, positions: a.positions.data, angles: a.angles.data, seriesT, series,
    column: columnIndex(meta.series || []),
  };
}

export function columnIndex(names) {
  const m = new Map();
  names.forEach((n, i) => m.set(n, i));
  return m;
}

// index i with t[i] <= x < t[i+1] (clamped), and the weight of i+1
export function bracket(t, n, x) {
  if (n <= 1 || x <= t[0]) return [0, 0];
  if (x >= t[n - 1]) return [n - 1, 0];
  let lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (t[mid] <= x) lo = mid; else hi = mid;
  }
  const w = (x - t[lo]) / (t[hi] - t[lo] || 1);
  return [lo, w];
}

// the shape at time x into outPos [P*3], outAng [P*2] (no allocation)
export function sampleShape(run, x, outPos, outAng) {
  const { P } = run;
  if (run.F === 0) return false;
  const [i, w] = bracket(run.t, run.F, x);
  const j = Math.min(i + 1, run.F - 1);
  const p = run.positions, g = run.angles;
  const a0 = i * P * 3, a1 = j * P * 3;
  for (let k = 0; k < P * 3; ++k) outPos[k] = p[a0 + k] + w * (p[a1 + k] - p[a0 + k]);
  const b0 = i * P * 2, b1 = j * P * 2;
  for (let k = 0; k < P * 2; ++k) outAng[k] = g[b0 + k] + w * (g[b1 + k] - g[b0 + k]);
  return true;
}

export function seriesValue(run, name, x) {
  const c = run.column.get(name);
  if (c === undefined || run.R === 0) return NaN;
  const [i, w] = bracket(run.seriesT, run.R, x);
  const j = Math.min(i + 1, run.R - 1);
  const v0 = run.series[i * run.C + c], v1 = run.series[j * run.C + c];
  return w === 0 ? v0 : v0 + w * (v1 - v0);
}

export function phaseAt(meta, x) {
  const ph = meta.phases || [];
  for (let i = ph.length - 1; i >= 0; --i) if (x >= ph[i].t_start - 1e-12) return i;
  return 0;
}

function tokenQuery() {
  const tok = new URLSearchParams(location.search).get('token');
  return tok ? `?token=${encodeURIComponent(tok)}` : '';
}

async function getJSON(url) {
  const r = await fetch(url);
  if (!r.ok) throw new Error(`GET ${url.replace(/token=[^&]*/, 'token=...')}: HTTP ${r.status}`);
  return r.json();
}

// Export mode: the page carries its runs inline
export function embeddedRuns() {
  const el = document.getElementById('tentacle-data');
  if (!el) return null;
  const doc = JSON.parse(el.textContent);
  return (doc.runs || []).map(r => makeRun(r.meta, decodeTVF1(base64ToBytes(r.frames_b64))));
}

// Served mode: /api/runs, then each run's meta and frames. A live entry ({live: true}, `tentacle run --view`)
// has a meta but no recorded frames: {runs: [], liveMeta}.
export async function fetchRuns() {
  const q = tokenQuery();
  const list = await getJSON(`api/runs${q}`);
  let liveMeta = null;
  // every run's meta and frames at once (the server answers them in parallel)
  const loaded = await Promise.all(list.map(async entry => {
    if (entry.live) { liveMeta = await getJSON(`api/runs/${entry.id}/meta${q}`); return null; }
    const [meta, buf] = await Promise.all([
      getJSON(`api/runs/${entry.id}/meta${q}`),
      fetch(`api/runs/${entry.id}/frames${q}`).then(r => {
        if (!r.ok) throw new Error(`GET frames of run ${entry.id}: HTTP ${r.status}`);
        return r.arrayBuffer();
      }),
    ]);
    return makeRun(meta, decodeTVF1(buf));
  }));
  const runs = loaded.filter(r => r !== null);
  return { runs, liveMeta };
}

// Live mode: a run that grows as frames arrive. capacity grows by doubling (amortised, not per frame).
export function makeLiveRun(meta) {
  const P = (meta.frames && meta.frames.points) || 0;
  const C = (meta.series || []).length;
  return {
    meta, F: 0, P, C, R: 0, live: true,
    t: new Float64Array(0), positions: new Float32Array(P * 3), angles: new Float32Array(P * 2),
    seriesT: new Float64Array(64), series: new Float32Array(64 * C), column: columnIndex(meta.series || []),
    current: null,
  };
}

export function appendLiveFrame(run, header, arrays) {
  const pos = arrays.positions.data, ang = arrays.angles ? arrays.angles.data : null;
  const P = arrays.positions.shape[0];
  if (P !== run.P || run.positions.length !== P * 3) {
    run.P = P; run.positions = new Float32Array(P * 3); run.angles = new Float32Array(P * 2);
  }
  run.positions.set(pos);
  if (ang) run.angles.set(ang);
  run.t = Float64Array.of(header.t); run.F = 1;
  if (arrays.row) {
    const row = arrays.row.data;
    if (run.C !== row.length) { run.C = row.length; run.R = 0; run.series = new Float32Array(64 * run.C); run.seriesT = new Float64Array(64); }
    if (run.R === run.seriesT.length) {
      const t2 = new Float64Array(run.R * 2); t2.set(run.seriesT); run.seriesT = t2;
      const s2 = new Float32Array(run.R * 2 * run.C); s2.set(run.series); run.series = s2;
    }
    run.seriesT[run.R] = header.t;
    run.series.set(row, run.R * run.C);
    run.R += 1;
  }
  run.current = header;
}
