// The viewer's entry: loads the runs (export, server or live), builds the scene, the timeline, the HUD, the
// plots and the panel, and exposes the test hooks window.tentacle (docs/viewer.md, "Test hooks").
import * as THREE from 'three';
import GUI from 'lil-gui';
import 'uplot/dist/uPlot.min.css';
import './viewer.css';
import { Scene } from './scene.js';
import { ArmView, baseRotation, rotate } from './arm.js';
import { WorldView, ContactView } from './world.js';
import { Plots } from './plots.js';
import { decodeTVF1 } from './tvf1.js';
import { LiveControls } from './live_controls.js';
import { embeddedRuns, fetchRuns, sampleShape, seriesValue, phaseAt, makeLiveRun, appendLiveFrame } from './data.js';

const RUN_COLOURS = ['#3d9be9', '#f0883e', '#56c271', '#d05ce3', '#e8d44a', '#e05561'];
const $ = id => document.getElementById(id);

const hooks = {
  ready: false, frameCount: 0, time: 0, runs: [], liveFrames: 0, lastLiveFrame: null, messages: [], error: null,
  setTime: t => app && app.setTime(t), play: () => app && app.play(), pause: () => app && app.pause(),
  tipScreen: () => (app ? app.tipScreen() : null), camera: () => (app ? app.cameraInfo() : null),
  preset: (k, current) => app && app.preset(k, current),
  world: () => (app ? app.worldInfo() : null),
};
window.tentacle = hooks;
let app = null;

class App {
  constructor(runs, live) {
    this.runs = runs;
    this.live = live || null;
    this.views = [];
    this.time = 0;
    this.playing = false;
    this.speed = 1;
    this.dirty = true;
    this.lastWall = null;
    this.flags = { sensors: true, tipPath: true, target: true, cylinder: true, world: true, contacts: true, axes: true, grid: true, vertebrae: true, tendons: true, plots: true };
    // ?aa=0: no multisampling (faster on software WebGL)
    this.scene = new Scene($('scene'), new URLSearchParams(location.search).get('aa') !== '0');
    this.scene.controls.addEventListener('change', () => { this.dirty = true; });
    this.tEnd = 0;
    const mark = k => { if (hooks.timings) hooks.timings[k] = performance.now(); };
    mark('scene');
    runs.forEach(r => this.addView(r));
    mark('views');
    this.updateTEnd();
    this.fitScene();
    mark('fit');
    this.buildTimeline();
    this.buildPanel();
    mark('panel');
    this.plots = runs.length ? new Plots($('plot-area'), $('extra'), runs, runs.map((r, i) => RUN_COLOURS[i % RUN_COLOURS.length])) : null;
    this.legend();
    this.sparseHint();
    window.addEventListener('resize', () => { this.dirty = true; if (this.plots) this.plots.resize(); });
    document.addEventListener('keydown', e => {
      if (e.target && e.target.tagName === 'SELECT') return;
      if (e.key === ' ') { e.preventDefault(); this.isPlaying() ? this.pause() : this.play(); } else if (e.key === '.') this.step();
    });
    this.setTime(0);
    requestAnimationFrame(w => this.frame(w));
  }

  addView(run) {
    const i = this.views.length;
    const v = new ArmView(run, i, new THREE.Color(RUN_COLOURS[i % RUN_COLOURS.length]), this.flags);
    this.scene.scene.add(v.group);
    this.views.push(v);
    return v;
  }

  updateTEnd() {
    this.tEnd = 0;
    for (const r of this.runs) {
      const te = r.meta.t_end ?? (r.F ? r.t[r.F - 1] : 0);
      this.tEnd = Math.max(this.tEnd, te, r.F ? r.t[r.F - 1] : 0);
    }
  }

  fitScene() {
    const box = new THREE.Box3();
    let length = 0.1;
    for (const v of this.views) { v.bounds(box); length = Math.max(length, v.length); }
    box.expandByPoint(new THREE.Vector3(0, 0, 0));
    if (this.live) { // the arm's reach around its base (the shapes to come are unknown)
      const v = this.views[0], L = v ? v.length : (this.liveMeta && this.liveMeta.length) || 1;
      const b = v ? new THREE.Vector3(v.pos[0], v.pos[1], v.pos[2]) : new THREE.Vector3();
      const planar = ((this.liveMeta && this.liveMeta.dimension) || (v && v.run.meta.dimension)) === 2;
      box.set(b.clone().add(new THREE.Vector3(-L, planar ? 0 : -L, -L)), b.clone().add(new THREE.Vector3(L, planar ? 0 : L, L)));
      length = L;
    }
    this.scene.setBounds(box, length);
    this.buildCylinder();
    this.buildWorld(box, length);
    this.placeBaseFrame();
    this.scene.resize();
    const first = this.runs[0];
    const dim = first ? first.meta.dimension : this.liveMeta && this.liveMeta.dimension;
    this.scene.preset(dim === 3 ? '3d' : 'xoz');
  }

  buildCylinder() {
    const run = this.runs[0];
    const cyl = run && run.meta.world && run.meta.world.cylinder;
    if (!cyl || !(cyl.radius > 0) || run.F === 0) return;
    const r = cyl.radius, P = run.P;
    // the axis of the target coil (python/tentacle/plot/arm.py): leaves the base along t(0), bends to the normal
    const th = run.angles[0], q = run.angles[1], R = baseRotation(run.meta); // the angles' frame to the world
    const t0 = rotate(R, new THREE.Vector3(Math.cos(th) * Math.sin(q), Math.cos(q), Math.sin(th) * Math.sin(q)));
    const dth = rotate(R, new THREE.Vector3(-Math.sin(th) * Math.sin(q), 0, Math.cos(th) * Math.sin(q)));
    const dq = rotate(R, new THREE.Vector3(Math.cos(th) * Math.cos(q), -Math.sin(q), Math.sin(th) * Math.cos(q)));
    let k = null;
    for (const ph of [...(run.meta.phases || [])].reverse()) if (ph.controller === 'theorem2') {
      k = ph.target_kappa || (ph.target && ph.target.kappa_tip) || null;
      if (k) break;
    }
    if (!k && run.meta.target && Array.isArray(run.meta.target.kappa)) k = run.meta.target.kappa;
    if (!k) { // the final snapshot's curvature at the base
      const f = run.F - 1, ds = run.meta.length / Math.max(P - 1, 1);
      k = [(run.angles[(f * P + 1) * 2] - run.angles[f * P * 2]) / ds, (run.angles[(f * P + 1) * 2 + 1] - run.angles[f * P * 2 + 1]) / ds];
    }
    const ts = dth.multiplyScalar(k[0] || 0).add(dq.multiplyScalar(k[1] || 0));
    if (ts.length() < 1e-12) ts.set(-1, 0, 0);
    const n = ts.normalize();
    const axis = new THREE.Vector3().crossVectors(t0, n).normalize();
    const base = new THREE.Vector3(run.positions[0], run.positions[1], run.positions[2]);
    const centre = base.clone().addScaledVector(n, r);
    let a0 = Infinity, a1 = -Infinity;
    const p = new THREE.Vector3();
    for (let i = 0; i < run.F * P; ++i) {
      p.set(run.positions[3 * i], run.positions[3 * i + 1], run.positions[3 * i + 2]).sub(centre);
      const a = p.dot(axis); a0 = Math.min(a0, a); a1 = Math.max(a1, a);
    }
    this.scene.setCylinder(centre, axis, r, a0 - r, a1 + r);
  }

  // the first run's world objects (meta.world.objects) and its contact forces (world.js)
  buildWorld(box, length) {
    if (this.world) this.scene.scene.remove(this.world.group);
    if (this.contacts) this.scene.scene.remove(this.contacts.group);
    this.world = null; this.contacts = null;
    const run = this.runs[0];
    const meta = run ? run.meta : this.liveMeta;
    if (!meta) return;
    this.world = new WorldView(meta, box, length);
    this.scene.scene.add(this.world.group);
    const v = this.views[0];
    if (run && v && !run.live) {
      this.contacts = new ContactView(run, v.radii);
      this.scene.scene.add(this.contacts.group);
    }
    if (this.applyFlags) this.applyFlags();
  }

  // the base frame's axes at the clamp, turned by plant.base_pose (meta.base_pose)
  placeBaseFrame() {
    const run = this.runs[0];
    const bp = (run ? run.meta : this.liveMeta || {}).base_pose;
    const p = (bp && bp.position) || [0, 0, 0], r = (bp && bp.rotation) || [0, 0, 0];
    const a = Math.hypot(r[0], r[1], r[2]);
    this.scene.axes.position.set(p[0], p[1], p[2]);
    if (a > 0) this.scene.axes.quaternion.setFromAxisAngle(new THREE.Vector3(r[0] / a, r[1] / a, r[2] / a), a);
    else this.scene.axes.quaternion.identity();
  }

  worldInfo() {
    const v = this.views[0];
    return {
      objects: this.world ? this.world.objects.map(o => ({ kind: o.spec.kind, name: o.spec.name, contact: o.contact, visible: o.mesh.visible && this.world.group.visible })) : [],
      arrows: this.contacts ? this.contacts.visibleArrows : 0,
      contact: this.contacts ? this.contacts.values(this.time) : [],
      vertebraMisalign: v ? v.vertebraMisalign() : null,
      misalign: this.views.map(x => x.vertebraMisalign()),
      radii: v ? Array.from(v.radii) : [],
    };
  }

  buildTimeline() {
    const slider = $('slider');
    slider.oninput = () => { this.pause(); this.setTime((slider.value / 1000) * this.tEnd); };
    $('play').onclick = () => (this.isPlaying() ? this.pause() : this.play());
    $('step').onclick = () => this.step();
    $('speed').onchange = () => this.setSpeed(Number($('speed').value));
    $('preset-xoz').onclick = () => this.preset('xoz');
    $('preset-3d').onclick = () => this.preset('3d');
    $('shot').onclick = () => this.screenshot();
    this.markers();
  }

  markers() {
    const box = $('markers');
    box.innerHTML = '';
    const run = this.runs[0];
    if (!run || !(this.tEnd > 0)) return;
    let last = -1, row = 0;
    for (const ph of run.meta.phases || []) {
      const d = document.createElement('div');
      const at = (100 * ph.t_start) / this.tEnd;
      d.style.left = `${at}%`;
      d.title = `${ph.name} (t = ${ph.t_start} s)`;
      const s = document.createElement('span'); s.textContent = ph.name; d.appendChild(s);
      row = last >= 0 && at - last < 8 ? 1 - row : 0; // close markers: labels above and below
      if (row) s.style.top = '14px';
      last = at;
      box.appendChild(d);
    }
  }

  buildPanel() {
    const gui = new GUI({ title: 'show', container: $('view') });
    Object.assign(gui.domElement.style, { position: 'absolute', right: '0', top: '0', left: 'auto' });
    gui.close();
    const f = this.flags;
    const apply = () => {
      for (const v of this.views) v.setFlags(f);
      if (this.scene.cylinder) this.scene.cylinder.visible = f.cylinder;
      if (this.world) this.world.group.visible = f.world;
      if (this.contacts) this.contacts.group.visible = f.contacts;
      this.scene.axes.visible = f.axes;
      if (this.scene.grid) this.scene.grid.visible = f.grid;
      $('plots').style.display = f.plots ? '' : 'none';
      this.dirty = true;
    };
    for (const [k, label] of [['sensors', 'sensor spans, films'], ['tipPath', 'tip path'], ['target', 'target ghost'], ['cylinder', 'world cylinder'], ['world', 'world objects'], ['contacts', 'contact forces'],
      ['axes', 'base frame'], ['grid', 'grid'], ['vertebrae', 'vertebrae'], ['tendons', 'tendons'], ['plots', 'plots']]) gui.add(f, k).name(label).onChange(apply);
    this.applyFlags = apply;
    apply();
  }

  legend() {
    const el = $('legend');
    el.innerHTML = '';
    if (this.runs.length < 2) return;
    this.runs.forEach((r, i) => {
      const s = document.createElement('span');
      s.innerHTML = `<i style="background:${RUN_COLOURS[i % RUN_COLOURS.length]}"></i>`;
      s.appendChild(document.createTextNode(`${r.meta.name} (${r.meta.plant})`));
      el.appendChild(s);
    });
  }

  sparseHint() {
    const run = this.runs[0];
    if (!run || run.live || run.F < 2) return;
    const dt = (run.t[run.F - 1] - run.t[0]) / (run.F - 1);
    if (dt > 0.05) $('hint').textContent = `sparse snapshots (every ${dt.toFixed(2)} s on average): playback interpolates; output.snapshot_every: 0.0166 for smooth motion`;
  }

  // a camera preset ('xoz' or '3d') framing the whole run, or with current = true the shapes drawn now
  preset(k, current) {
    let box = null;
    if (current) {
      box = new THREE.Box3();
      const p = new THREE.Vector3();
      for (const v of this.views) for (let i = 0; i < v.P; ++i) box.expandByPoint(p.set(v.pos[3 * i], v.pos[3 * i + 1], v.pos[3 * i + 2]));
      box.expandByScalar(this.views.length ? this.views[0].radius * 2 : 0.01);
    }
    this.scene.preset(k, box);
    this.dirty = true;
  }

  play() {
    if (this.live) { this.sendLive({ type: 'resume' }); this.livePaused = false; this.updateButtons(); return; }
    if (this.time >= this.tEnd) this.time = 0;
    this.playing = true; this.lastWall = null; this.updateButtons(); this.dirty = true;
  }
  pause() {
    if (this.live) { this.sendLive({ type: 'pause' }); this.livePaused = true; this.updateButtons(); return; }
    this.playing = false; this.updateButtons();
  }
  step() {
    if (this.live) { this.sendLive({ type: 'step', n: 1 }); return; }
    this.pause();
    const run = this.runs[0];
    // the next snapshot (or series row when snapshots are sparse)
    let next = this.tEnd;
    if (run) {
      for (let i = 0; i < run.F; ++i) if (run.t[i] > this.time + 1e-9) { next = run.t[i]; break; }
      const dtRow = run.R > 1 ? run.seriesT[1] - run.seriesT[0] : 0;
      if (dtRow > 0) next = Math.min(next, this.time + Math.max(dtRow, 1 / 60));
    }
    this.setTime(next);
  }
  setSpeed(x) {
    this.speed = x;
    if (this.live) this.sendLive({ type: 'speed', value: x });
  }
  isPlaying() { return this.live ? !this.livePaused && !this.liveEnded : this.playing; }
  updateButtons() {
    const on = this.isPlaying();
    $('play').innerHTML = on ? '&#10074;&#10074;' : '&#9654;';
  }

  setTime(t) {
    this.time = Math.min(Math.max(Number(t) || 0, 0), this.tEnd);
    hooks.time = this.time;
    this.updateShapes();
    this.dirty = true;
  }

  updateShapes() {
    for (const v of this.views) {
      if (!v.run.live) {
        if (!sampleShape(v.run, this.time, v.pos, v.ang)) continue;
      }
      v.setPhase(phaseAt(v.run.meta, this.time));
      v.updateShape();
    }
    if (this.contacts && this.views[0]) this.contacts.update(this.time, this.views[0].pos);
  }

  hud() {
    const run = this.runs[0];
    if (!run) return;
    const ph = (run.meta.phases || [])[phaseAt(run.meta, this.time)];
    let status = run.meta.status || '';
    let rtf = `${this.speed}x playback`;
    if (this.live) {
      const c = run.current || {};
      status = `${c.status || 'running'}${c.paused ? ' (paused)' : ''}${this.liveEnded ? ' (ended)' : ''}`;
      rtf = Number.isFinite(c.rtf) ? `${c.rtf.toFixed(2)}` : '-';
    }
    const lines = [
      `${run.meta.name}  (${run.meta.plant}, ${run.meta.dimension}-D)`,
      `t      ${this.time.toFixed(3)} / ${this.tEnd.toFixed(3)} s`,
      `phase  ${ph ? ph.name : '-'}${ph && ph.locked && ph.locked.length ? `  locked [${ph.locked.join(', ')}]` : ''}`,
      `status ${status}`,
      ...(ph && ph.target && ph.target.controller === 'theorem2' && ph.target.kappa_tip
        ? [`target kappa_tip = [${ph.target.kappa_tip.map(v => v.toFixed(3)).join(', ')}] rad/m${ph.target.film_segment ? ` (film ${ph.target.film_segment})` : ''}`] : []),
      `rtf    ${rtf}`,
    ];
    if (run.meta.pressures) { // the brakes' pressures (chain), from the series at this time
      const p = [];
      for (let k = 0; run.column.has(`pressure${k}`); ++k) p.push(seriesValue(run, `pressure${k}`, this.time));
      if (p.length) lines.push(`p      [${p.map(v => (Number.isFinite(v) ? (v / 1000).toFixed(1) : '-')).join(', ')}] kPa`);
    }
    if (this.contacts) for (const c of this.contacts.values(this.time)) // the grasp force per contact object
      lines.push(`${c.name}  F = ${Number.isFinite(c.force) ? c.force.toFixed(3) : '-'} N, contact ${Number.isFinite(c.length) ? c.length.toFixed(3) : '-'} m`);
    $('hud').textContent = lines.join('\n');
    $('tlabel').textContent = `${this.time.toFixed(3)} s`;
    $('slider').value = this.tEnd > 0 ? Math.round((1000 * this.time) / this.tEnd) : 0;
  }

  frame(wall) {
    requestAnimationFrame(w => this.frame(w));
    if (this.playing && !this.live) {
      if (this.lastWall !== null) {
        const t = this.time + ((wall - this.lastWall) / 1000) * this.speed;
        if (t >= this.tEnd) { this.setTime(this.tEnd); this.playing = false; this.updateButtons(); } else this.setTime(t);
      }
      this.lastWall = wall;
    }
    const resized = this.scene.resize();
    if (resized && this.plots) this.plots.resize();
    if (!this.dirty && !resized && !this.playing) return;
    this.dirty = false;
    this.hud();
    if (this.plots) this.plots.setTime(this.time);
    this.scene.render();
    hooks.frameCount += 1;
    if (hooks.frameCount === 1 && hooks.timings) hooks.timings.firstFrame = performance.now();
  }

  tipScreen() {
    const v = this.views[0];
    if (!v) return null;
    return this.scene.project(v.tip.position);
  }

  cameraInfo() {
    const c = this.scene.camera;
    c.updateMatrixWorld();
    return {
      projectionMatrix: Array.from(c.projectionMatrix.elements), matrixWorldInverse: Array.from(c.matrixWorldInverse.elements),
      width: this.scene.canvas.clientWidth, height: this.scene.canvas.clientHeight,
    };
  }

  screenshot() {
    this.scene.render();
    const a = document.createElement('a');
    a.href = this.scene.canvas.toDataURL('image/png');
    a.download = `${(this.runs[0] && this.runs[0].meta.name) || 'tentacle'}-t${this.time.toFixed(3)}.png`;
    a.click();
  }

  // ---- live mode
  sendLive(msg) { if (this.ws && this.ws.readyState === 1) this.ws.send(JSON.stringify(msg)); }

  onLiveFrame(header, arrays) {
    let run = this.runs[0];
    if (!run) { run = makeLiveRun(this.liveMeta || {}); this.runs.push(run); }
    appendLiveFrame(run, header, arrays);
    let v = this.views[0];
    if (!v || v.P !== run.P) {
      if (v) this.scene.scene.remove(v.group);
      this.views = [];
      v = this.addView(run);
      v.setFlags(this.flags);
      this.fitScene();
      this.markers();
    }
    v.pos.set(run.positions); v.ang.set(run.angles);
    v.appendPath();
    this.tEnd = Math.max(run.meta.duration || 0, run.meta.t_end || 0, header.t);
    this.livePaused = !!header.paused;
    this.updateButtons();
    this.setTime(header.t);
    hooks.liveFrames += 1;
    hooks.lastLiveFrame = { t: header.t, step: header.step, paused: !!header.paused, status: header.status, positions: Array.from(run.positions) };
    if (!this.plots && run.R > 1) this.plots = new Plots($('plot-area'), $('extra'), this.runs, [RUN_COLOURS[0]]);
    const now = performance.now();
    if (this.plots && (!this.lastPlot || now - this.lastPlot > 500)) { this.plots.refresh(); this.lastPlot = now; }
  }

  connectLive(url) {
    const ws = new WebSocket(url);
    ws.binaryType = 'arraybuffer';
    this.ws = ws;
    ws.onmessage = ev => {
      if (typeof ev.data === 'string') {
        const m = JSON.parse(ev.data);
        if (m.type === 'hello') {
          this.liveMeta = m.meta; if (this.runs[0]) this.runs[0].meta = m.meta; hooks.runs = [m.meta];
          if (!this.liveControls) this.liveControls = new LiveControls(this, m.meta, $('view'));
        }
        else if (m.type === 'end') { this.liveEnded = true; this.dirty = true; if (this.runs[0] && this.runs[0].current) this.runs[0].current.status = m.status; if (this.plots) this.plots.refresh(); }
        else if (m.type === 'error') { console.warn(`tentacle live: ${m.message}`); $('hint').textContent = `refused: ${m.message}`; }
        hooks.lastMessage = m;
        hooks.messages.push(m);
        return;
      }
      const { header, arrays } = decodeTVF1(ev.data);
      if (header.type === 'frame') this.onLiveFrame(header, arrays);
    };
    ws.onclose = () => { this.liveEnded = true; this.dirty = true; };
  }
}

function fail(err) {
  hooks.error = String(err && err.message ? err.message : err);
  const hud = $('hud');
  if (hud) hud.textContent = `tentacle viewer: ${hooks.error}`;
  console.error(err);
}

async function start() {
  try {
    let runs = embeddedRuns();
    let live = null;
    hooks.timings = { start: performance.now() };
    let liveMeta = null;
    if (!runs) {
      ({ runs, liveMeta } = await fetchRuns());
      const token = new URLSearchParams(location.search).get('token');
      if (liveMeta) {
        const proto = location.protocol === 'https:' ? 'wss:' : 'ws:';
        live = `${proto}//${location.host}/api/live?token=${encodeURIComponent(token || '')}`;
      }
    }
    hooks.timings.loaded = performance.now();
    app = new App(runs, live);
    if (liveMeta) app.liveMeta = liveMeta;
    hooks.timings.built = performance.now();
    hooks.runs = liveMeta ? [liveMeta] : runs.map(r => r.meta);
    if (live) app.connectLive(live);
    hooks.live = !!live;
    hooks.ready = true;
  } catch (e) { fail(e); }
}

if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start); else start();
