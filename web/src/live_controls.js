// The live run's physics controls (docs/viewer.md, "Live commands"): a panel (lil-gui) with the current phase's
// target curvature and a lock toggle per segment, and the tip push by dragging the tip. Each sends one command over
// the WebSocket (docs/viewer_protocol.md); the run acknowledges it with the step it took effect at, or answers
// with an error (shown in the HUD's hint line and the console).
//
// Tip push: press the pointer on the tip (within PICK_PX of its projection) and drag: the force is
//   F = gain * (the pointer's point on the view plane through the tip at the press - the tip at the press),
// world frame, N, gain in N/m (default DEFAULT_GAIN, set in the panel); sent at most every SEND_MS while it
// changes; releasing the pointer sends a zero force (the push ends). While dragging, the orbit controls are off.
import * as THREE from 'three';
import GUI from 'lil-gui';

export const DEFAULT_GAIN = 1.0; // N per m of drag
const PICK_PX = 24;
const SEND_MS = 50;

export class LiveControls {
  constructor(app, meta, container) {
    this.app = app;
    this.meta = meta;
    const gui = new GUI({ title: 'live commands', container });
    // bottom left: the HUD holds the top left, the show panel the top right (a live run has no legend)
    Object.assign(gui.domElement.style, { position: 'absolute', left: '0', bottom: '0', top: 'auto', right: 'auto' });
    gui.domElement.id = 'live-controls';
    gui.close(); // collapsed at first (its title bar opens it): the view stays clear
    this.gui = gui;
    const ph = (meta.phases && meta.phases[0]) || {};
    const target = ph.target || {};
    const k0 = target.kappa_tip || target.kappa || [0, 0];
    this.state = { kappaTheta: k0[0] || 0, kappaQ: k0[1] || 0, gain: DEFAULT_GAIN, send: () => this.sendTarget() };
    const name = (c, id) => { c.domElement.id = id; return c; };
    name(gui.add(this.state, 'kappaTheta').name('target κ_θ (rad/m)').step(0.01), 'live-target-theta');
    if (meta.dimension === 3) name(gui.add(this.state, 'kappaQ').name('target κ_q (rad/m)').step(0.01), 'live-target-q');
    name(gui.add(this.state, 'send').name('send target'), 'live-send-target');
    const segs = (meta.segments || []).length;
    const locked = new Set(ph.locked || []);
    for (let k = 1; k <= segs; ++k) {
      this.state[`lock${k}`] = locked.has(k);
      name(gui.add(this.state, `lock${k}`).name(`lock segment ${k}`), `live-lock-${k}`)
        .onChange(v => this.app.sendLive({ type: v ? 'lock' : 'unlock', segment: k }));
    }
    name(gui.add(this.state, 'gain', 0, 100).name('tip push gain (N/m)'), 'live-push-gain');
    this.dragging = false;
    this.lastSent = 0;
    this.pending = null;
    const canvas = app.scene.canvas;
    canvas.addEventListener('pointerdown', e => this.down(e), { capture: true });
    canvas.addEventListener('pointermove', e => this.move(e));
    canvas.addEventListener('pointerup', e => this.up(e));
    canvas.addEventListener('pointercancel', e => this.up(e));
  }

  sendTarget() {
    const k = [Number(this.state.kappaTheta), Number(this.state.kappaQ)];
    this.app.sendLive({ type: 'target', value: this.meta.dimension === 3 ? k : [k[0]] });
  }

  // the pointer's point on the plane through p facing the camera
  onPlane(e, p) {
    const cam = this.app.scene.camera, r = this.app.scene.canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1, 1 - ((e.clientY - r.top) / r.height) * 2);
    const ray = new THREE.Raycaster();
    ray.setFromCamera(ndc, cam);
    const n = new THREE.Vector3();
    cam.getWorldDirection(n);
    const plane = new THREE.Plane().setFromNormalAndCoplanarPoint(n, p);
    const out = new THREE.Vector3();
    return ray.ray.intersectPlane(plane, out) ? out : null;
  }

  down(e) {
    const v = this.app.views[0];
    if (!v || this.app.liveEnded || e.button !== 0) return;
    const s = this.app.tipScreen(), r = this.app.scene.canvas.getBoundingClientRect();
    if (!s || Math.hypot(e.clientX - r.left - s.x, e.clientY - r.top - s.y) > PICK_PX) return;
    e.stopImmediatePropagation(); // a push, not an orbit
    e.preventDefault();
    v.tip.updateMatrixWorld();
    this.anchor = v.tip.getWorldPosition(new THREE.Vector3());
    this.dragging = true;
    this.app.scene.controls.enabled = false;
    this.app.scene.canvas.setPointerCapture(e.pointerId);
  }

  move(e) {
    if (!this.dragging) return;
    const p = this.onPlane(e, this.anchor);
    if (!p) return;
    const f = p.sub(this.anchor).multiplyScalar(Number(this.state.gain));
    this.push([f.x, f.y, f.z]);
  }

  up(e) {
    if (!this.dragging) return;
    this.dragging = false;
    this.app.scene.controls.enabled = true;
    try { this.app.scene.canvas.releasePointerCapture(e.pointerId); } catch (_) { /* already released */ }
    clearTimeout(this.timer);
    this.pending = null;
    this.app.sendLive({ type: 'push', value: [0, 0, 0] });
  }

  // at most one push every SEND_MS, the newest force last
  push(f) {
    const now = performance.now();
    if (now - this.lastSent >= SEND_MS) {
      this.lastSent = now;
      this.app.sendLive({ type: 'push', value: f });
      return;
    }
    this.pending = f;
    clearTimeout(this.timer);
    this.timer = setTimeout(() => { if (this.pending && this.dragging) { const g = this.pending; this.pending = null; this.push(g); } },
      SEND_MS - (now - this.lastSent));
  }
}
