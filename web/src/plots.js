// Plots of the runs' series (uPlot), one per column, every run a line of its colour, with a cursor line at
// the viewer's time. Default columns: the weighted-state error, the torque, the tip curvature, V, eta, each contact
// object's grasp force; the selector adds any other column of meta.series.
import uPlot from 'uplot';

export const DEFAULT_COLUMNS = ['wsv_err_theta', 'tau_theta', 'kappa_tip_theta', 'V', 'eta_theta'];
const MAX_POINTS = 1500;

function decimated(run, name) {
  const c = run.column.get(name);
  if (c === undefined || run.R === 0) return null;
  const stride = Math.max(1, Math.ceil(run.R / MAX_POINTS));
  const xs = [], ys = [];
  for (let r = 0; r < run.R; r += stride) {
    xs.push(run.seriesT[r]);
    const v = run.series[r * run.C + c];
    ys.push(Number.isFinite(v) ? v : null);
  }
  if ((run.R - 1) % stride !== 0) { // always the last row
    xs.push(run.seriesT[run.R - 1]);
    const v = run.series[(run.R - 1) * run.C + c];
    ys.push(Number.isFinite(v) ? v : null);
  }
  return [xs, ys];
}

class Plot {
  constructor(parent, name, runs, colours, width) {
    this.name = name; this.runs = runs; this.colours = colours;
    this.el = document.createElement('div');
    this.el.className = 'plot';
    parent.appendChild(this.el);
    const series = [{}];
    runs.forEach((r, i) => series.push({ label: runs.length > 1 ? `${name} (${r.meta.name})` : name, stroke: colours[i], width: 1, spanGaps: false }));
    this.u = new uPlot({
      width, height: 110,
      cursor: { drag: { x: false, y: false }, points: { show: false } },
      legend: { show: true, live: false },
      scales: { x: { time: false } },
      axes: [{ stroke: '#aaa', grid: { stroke: '#333' }, size: 24 }, { stroke: '#aaa', grid: { stroke: '#333' }, size: 46 }],
      series,
    }, this.data(), this.el);
    this.cursor = document.createElement('div');
    this.cursor.style.cssText = 'position:absolute;top:0;bottom:0;width:1px;background:#e8b54a;pointer-events:none';
    this.u.over.appendChild(this.cursor);
  }
  data() {
    const sets = this.runs.map(r => decimated(r, this.name) || [[], []]);
    if (sets.length === 1) return [sets[0][0], sets[0][1]];
    return uPlot.join(sets.map(s => [s[0], s[1]]));
  }
  refresh() { this.u.setData(this.data()); }
  setTime(t) {
    const x = this.u.valToPos(t, 'x');
    this.cursor.style.left = `${Number.isFinite(x) ? x : -10}px`;
  }
  destroy() { this.u.destroy(); this.el.remove(); }
}

export class Plots {
  constructor(area, select, runs, colours) {
    this.area = area; this.select = select; this.runs = runs; this.colours = colours;
    this.plots = [];
    this.extra = null;
    const have = new Set();
    for (const r of runs) for (const n of r.meta.series || []) have.add(n);
    this.columns = [...have];
    // and the grasp force of every contact object (contact_<o>_force, docs/contact.md)
    const defaults = [...DEFAULT_COLUMNS, ...this.columns.filter(n => /^contact_.+_force$/.test(n))];
    for (const n of defaults) if (have.has(n)) this.plots.push(new Plot(area, n, runs, colours, this.width()));
    select.innerHTML = '';
    const none = document.createElement('option'); none.value = ''; none.textContent = '(none)'; select.appendChild(none);
    for (const n of this.columns) {
      if (n === 't') continue;
      const o = document.createElement('option'); o.value = n; o.textContent = n; select.appendChild(o);
    }
    select.onchange = () => this.setExtra(select.value);
  }
  width() { return Math.max(200, Math.floor(this.area.clientWidth / 2) - 4); }
  setExtra(name) {
    if (this.extra) { this.extra.destroy(); this.extra = null; }
    if (name) this.extra = new Plot(this.area, name, this.runs, this.colours, this.width());
  }
  all() { return this.extra ? [...this.plots, this.extra] : this.plots; }
  refresh() { for (const p of this.all()) p.refresh(); }
  setTime(t) { for (const p of this.all()) p.setTime(t); }
  resize() { const w = this.width(); for (const p of this.all()) p.u.setSize({ width: w, height: 110 }); }
}
