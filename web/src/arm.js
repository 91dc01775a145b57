// One run's arm in the scene: a tube along the backbone (one BufferGeometry, its attributes rewritten in
// place every frame), or the chain's vertebrae (an InstancedMesh), segment colours, locked segments greyed,
// the angle sensors' weight spans and the films as translucent bands, the tip sphere, the tip path.
// The frame of a point comes from its angles (include/tentacle/kinematics/backbone.hpp):
//   t = (cos th sin q, cos q, sin th sin q), e_th = (-sin th, 0, cos th), e_q = (cos th cos q, -sin q, sin th cos q),
// in the frame of the run's angles; R (baseRotation) turns them into the world frame of the positions.
import * as THREE from 'three';
import { sampleShape as sampleAt } from './data.js';

const RADIAL = 12;

// The rotation that turns the frames of the run's angles into the world frame of its positions, a row-major 3x3
// array: world_R_base of meta.base_pose (a rotation vector, rad) when the angles are in the base frame
// (meta.angles_frame "base": both plants, docs/loads.md#frames), the identity when they are world angles already
// ("world") or without a pose.
export function baseRotation(meta) {
  const frame = (meta && meta.angles_frame) || 'base';
  const r = (frame === 'base' && meta && meta.base_pose && meta.base_pose.rotation) || [0, 0, 0];
  const a = Math.hypot(r[0], r[1], r[2]);
  if (!(a > 0)) return [1, 0, 0, 0, 1, 0, 0, 0, 1];
  const m = new THREE.Matrix4().makeRotationAxis(new THREE.Vector3(r[0] / a, r[1] / a, r[2] / a), a).elements;
  return [m[0], m[4], m[8], m[1], m[5], m[9], m[2], m[6], m[10]];
}

// R v, in place on a THREE.Vector3
export function rotate(R, v) {
  return v.set(R[0] * v.x + R[1] * v.y + R[2] * v.z, R[3] * v.x + R[4] * v.y + R[5] * v.z, R[6] * v.x + R[7] * v.y + R[8] * v.z);
}

// the contact radius per backbone point: world.arm_radius[segment] when given (docs/contact.md), else `fallback`
export function pointRadii(meta, segIndex, fallback) {
  const ar = meta.world && Array.isArray(meta.world.arm_radius) && meta.world.arm_radius.length ? meta.world.arm_radius : null;
  return Float32Array.from(segIndex, k => (ar && ar[k] > 0 ? ar[k] : fallback));
}

function segmentOf(segments, s) {
  for (let k = 0; k < segments.length; ++k) if (s <= segments[k] + 1e-9) return k;
  return segments.length - 1;
}

// a tube over the points [i0, i1] of the backbone, updated in place; radius: a number or one per point; R the
// base rotation (baseRotation)
class Tube {
  constructor(i0, i1, radius, material, colors, R) {
    this.i0 = i0; this.i1 = i1; this.radius = radius; this.R = R || [1, 0, 0, 0, 1, 0, 0, 0, 1];
    const n = i1 - i0 + 1;
    const g = new THREE.BufferGeometry();
    this.pos = new Float32Array(n * RADIAL * 3);
    this.nrm = new Float32Array(n * RADIAL * 3);
    g.setAttribute('position', new THREE.BufferAttribute(this.pos, 3).setUsage(THREE.DynamicDrawUsage));
    g.setAttribute('normal', new THREE.BufferAttribute(this.nrm, 3).setUsage(THREE.DynamicDrawUsage));
    if (colors) {
      this.col = new Float32Array(n * RADIAL * 3);
      g.setAttribute('color', new THREE.BufferAttribute(this.col, 3));
    }
    const idx = [];
    for (let i = 0; i + 1 < n; ++i)
      for (let j = 0; j < RADIAL; ++j) {
        const a = i * RADIAL + j, b = i * RADIAL + (j + 1) % RADIAL, c = a + RADIAL, d = b + RADIAL;
        idx.push(a, c, b, b, c, d);
      }
    g.setIndex(idx);
    this.geometry = g;
    this.mesh = new THREE.Mesh(g, material);
    this.mesh.frustumCulled = false;
  }
  update(P3, A2) {
    const { pos, nrm, R } = this;
    const each = typeof this.radius !== 'number';
    let v = 0;
    for (let i = this.i0; i <= this.i1; ++i) {
      const radius = each ? this.radius[i] : this.radius;
      const th = A2[2 * i], q = A2[2 * i + 1];
      const ct = Math.cos(th), st = Math.sin(th), cq = Math.cos(q), sq = Math.sin(q);
      const ax0 = -st, az0 = ct;                       // e_theta (base frame; its y is 0)
      const bx0 = ct * cq, by0 = -sq, bz0 = st * cq;   // e_q
      const ax = R[0] * ax0 + R[2] * az0, ay = R[3] * ax0 + R[5] * az0, az = R[6] * ax0 + R[8] * az0;
      const bx = R[0] * bx0 + R[1] * by0 + R[2] * bz0, by = R[3] * bx0 + R[4] * by0 + R[5] * bz0, bz = R[6] * bx0 + R[7] * by0 + R[8] * bz0;
      const px = P3[3 * i], py = P3[3 * i + 1], pz = P3[3 * i + 2];
      for (let j = 0; j < RADIAL; ++j) {
        const phi = (2 * Math.PI * j) / RADIAL, c = Math.cos(phi), s = Math.sin(phi);
        const nx = c * ax + s * bx, ny = c * ay + s * by, nz = c * az + s * bz;
        nrm[v] = nx; nrm[v + 1] = ny; nrm[v + 2] = nz;
        pos[v] = px + radius * nx; pos[v + 1] = py + radius * ny; pos[v + 2] = pz + radius * nz;
        v += 3;
      }
    }
    this.geometry.attributes.position.needsUpdate = true;
    this.geometry.attributes.normal.needsUpdate = true;
  }
}

export class ArmView {
  // run: the run (data.js); index: its place in the overlay; colour: its THREE.Color
  constructor(run, index, colour, flags) {
    this.run = run; this.index = index; this.colour = colour;
    const meta = run.meta;
    this.group = new THREE.Group();
    this.P = run.P;
    this.pos = new Float32Array(run.P * 3);
    this.ang = new Float32Array(run.P * 2);
    this.length = meta.length || 1;
    this.segments = meta.segments && meta.segments.length ? meta.segments : [this.length];
    this.chain = meta.plant === 'chain';
    this.R = baseRotation(meta);
    this.s = new Float32Array(run.P);
    for (let i = 0; i < run.P; ++i) this.s[i] = run.P > 1 ? (this.length * i) / (run.P - 1) : 0;
    this.segIndex = Array.from(this.s, s => segmentOf(this.segments, s));
    // the drawn radius per point: the contact model's arm radius where the run gives one, so what is seen
    // touching an object is what the simulation touches; else meta.radius (chain: vertebra radius; length / 60)
    const r0 = meta.radius || this.length / 60;
    // a vertebra's segment is its midpoint's (compile.cpp: segment_of)
    const mid = Array.from(this.s, (s, i) => segmentOf(this.segments, i + 1 < run.P ? (s + this.s[i + 1]) / 2 : s));
    this.radii = pointRadii(meta, this.chain ? mid : this.segIndex, r0);
    this.radius = this.radii.length ? Math.max(...this.radii) : r0;
    this.phase = -1;
    this._build(flags);
  }

  segmentColour(k, locked) {
    const hsl = {}; this.colour.getHSL(hsl);
    const c = new THREE.Color().setHSL(hsl.h, locked ? 0.05 : hsl.s, k % 2 === 0 ? 0.55 : 0.38);
    return c;
  }

  _build() {
    const run = this.run, meta = run.meta;
    const P = run.P;
    if (this.chain && P > 1) {
      const nv = P - 1;
      const d = this.length / nv;
      const geo = new THREE.CylinderGeometry(1, 1, d * 0.8, 16);
      geo.rotateX(Math.PI / 2); // along +Z, then oriented per vertebra, scaled to its radius in x, y
      this.vertebrae = new THREE.InstancedMesh(geo, new THREE.MeshLambertMaterial(), nv);
      this.vertebrae.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
      this.vertebrae.frustumCulled = false;
      for (let j = 0; j < nv; ++j) this.vertebrae.setColorAt(j, this.segmentColour(this.segIndex[j], false));
      this.group.add(this.vertebrae);
      this._m = new THREE.Matrix4(); this._q = new THREE.Quaternion(); this._v = new THREE.Vector3();
      this._sc = new THREE.Vector3(1, 1, 1); this._z = new THREE.Vector3(0, 0, 1); this._t = new THREE.Vector3();
      // a thin backbone inside
      this.tube = new Tube(0, P - 1, Math.min(...this.radii) * 0.25, new THREE.MeshLambertMaterial({ color: 0x888888 }), false, this.R);
    } else if (P > 1) {
      this.tube = new Tube(0, P - 1, this.radii, new THREE.MeshLambertMaterial({ vertexColors: true }), true, this.R);
    }
    if (this.tube) this.group.add(this.tube.mesh);
    // angle sensors: weight spans [xi - w/2, xi + w/2] as translucent bands
    this.bands = [];
    const sens = meta.sensors || {};
    const w = sens.width || 0;
    const bandMat = new THREE.MeshBasicMaterial({ color: 0x4ad0e8, transparent: true, opacity: 0.35, depthWrite: false });
    for (const xi of sens.positions || []) this._addBand(xi - w / 2, xi + w / 2, this.radius * 1.5, bandMat);
    const filmMat = new THREE.MeshBasicMaterial({ color: 0xffa040, transparent: true, opacity: 0.45, depthWrite: false });
    for (const f of meta.films || []) this._addBand(f.s0, f.s1, this.radius * 1.35, filmMat);
    // the tip: a magenta sphere on top of everything for the first run (the tests find it), the run colour else
    const tipMat = new THREE.MeshBasicMaterial({ color: this.index === 0 ? 0xff00ff : this.colour, depthTest: false });
    this.tip = new THREE.Mesh(new THREE.SphereGeometry(Math.min(this.radius * 1.3, this.length / 50), 16, 12), tipMat);
    this.tip.renderOrder = 10;
    this.group.add(this.tip);
    // the tip path: the whole run's (recorded), or what has come so far (live)
    const n = run.live ? 4096 : Math.max(run.F, 1);
    this.pathPos = new Float32Array(n * 3);
    this.pathGeo = new THREE.BufferGeometry();
    this.pathGeo.setAttribute('position', new THREE.BufferAttribute(this.pathPos, 3).setUsage(THREE.DynamicDrawUsage));
    this.path = new THREE.Line(this.pathGeo, new THREE.LineBasicMaterial({ color: this.colour, transparent: true, opacity: 0.7 }));
    this.path.frustumCulled = false;
    this.pathCount = 0;
    if (!run.live) {
      // from the series' tip columns when present (denser), else the snapshots' last point
      const cx = run.column.get('tip_x'), cy = run.column.get('tip_y'), cz = run.column.get('tip_z');
      if (cx !== undefined && run.R > 0) {
        const stride = Math.max(1, Math.floor(run.R / 2000));
        const m = Math.ceil(run.R / stride);
        this.pathPos = new Float32Array(m * 3);
        let k = 0;
        for (let r = 0; r < run.R; r += stride) {
          this.pathPos[k++] = run.series[r * run.C + cx]; this.pathPos[k++] = run.series[r * run.C + cy]; this.pathPos[k++] = run.series[r * run.C + cz];
        }
        this.pathGeo.setAttribute('position', new THREE.BufferAttribute(this.pathPos, 3));
        this.pathCount = m;
      } else {
        for (let f = 0; f < run.F; ++f) for (let c = 0; c < 3; ++c) this.pathPos[3 * f + c] = run.positions[(f * P + P - 1) * 3 + c];
        this.pathCount = run.F;
      }
      this.pathGeo.setDrawRange(0, this.pathCount);
    } else this.pathGeo.setDrawRange(0, 0);
    this.group.add(this.path);
    // the antagonistic tendons (chain with a tendon actuator): two lines at +-1.15 radius along e_theta
    this.tendons = [];
    if (meta.tendons && P > 1) {
      for (const side of [1, -1]) {
        const buf = new Float32Array(P * 3);
        const geo = new THREE.BufferGeometry();
        geo.setAttribute('position', new THREE.BufferAttribute(buf, 3).setUsage(THREE.DynamicDrawUsage));
        const line = new THREE.Line(geo, new THREE.LineBasicMaterial({ color: 0xd8d8a0 }));
        line.frustumCulled = false;
        this.tendons.push({ side, buf, geo, line });
        this.group.add(line);
      }
    }
    this.target = this._buildTarget(meta);
    if (this.target) this.group.add(this.target);
  }

  _addBand(s0, s1, radius, mat) {
    const P = this.run.P;
    let i0 = -1, i1 = -1;
    for (let i = 0; i < P; ++i) if (this.s[i] >= s0 - 1e-9 && this.s[i] <= s1 + 1e-9) { if (i0 < 0) i0 = i; i1 = i; }
    if (i0 < 0) return;
    if (i1 === i0) { if (i1 + 1 < P) i1 += 1; else if (i0 > 0) i0 -= 1; else return; }
    const t = new Tube(i0, i1, radius, mat, false, this.R);
    t.mesh.renderOrder = 5;
    this.bands.push(t);
    this.group.add(t.mesh);
  }

  // The target shapes as ghosts, one per Theorem 1 phase (meta.phases[i].target, the scenario's
  // TargetShapeSpec): the desired angles omega^lit(s) integrated from the base, t = (cos th sin q, cos q,
  // sin th sin q). constant_curvature: omega_0 + kappa (s - s_a) above s_a (the end of the locked segments
  // next to the base), omega_0 the base angles (relative: the shape's angles at s_a when the phase starts);
  // vertebrae: theta_i at s_i = i l / n, linear, the base angles at s = 0; table: theta, q at s, linear.
  // Below s_a the arm's shape at the phase start. Theorem 2 phases have no target shape (a tip curvature).
  _buildTarget(meta) {
    const run = this.run, P = run.P;
    if (run.live || run.F === 0 || P < 2) return null;
    const phases = meta.phases || [];
    const g = new THREE.Group();
    this.targetsByPhase = phases.map(() => null);
    const mat = new THREE.MeshBasicMaterial({ color: 0xffffff, transparent: true, opacity: 0.16, depthWrite: false });
    const pos = new Float32Array(P * 3), ang = new Float32Array(P * 2);
    phases.forEach((ph, k) => {
      const tg = ph.target;
      if (!tg || tg.controller !== 'theorem1' || !tg.kind) return;
      sampleAt(run, ph.t_start, pos, ang);
      const locked = new Set(ph.locked || []);
      let sa = 0;
      for (let j = 0; j < this.segments.length && locked.has(j + 1); ++j) sa = this.segments[j];
      const ia = this.s.findIndex(x => x >= sa - 1e-9);
      const base = [ang[0], ang[1]];
      const lerp = (xs, ys, x, y0) => {
        if (!ys || !ys.length) return y0;
        if (x <= xs[0]) return ys[0];
        for (let i = 1; i < xs.length; ++i) if (x <= xs[i]) return ys[i - 1] + ((x - xs[i - 1]) / (xs[i] - xs[i - 1])) * (ys[i] - ys[i - 1]);
        return ys[ys.length - 1];
      };
      const desired = (x) => {
        if (tg.kind === 'constant_curvature') {
          const w0 = tg.relative ? [ang[2 * ia], ang[2 * ia + 1]] : base;
          const kap = tg.kappa || [0, 0];
          return [w0[0] + kap[0] * (x - sa), w0[1] + (kap[1] || 0) * (x - sa)];
        }
        if (tg.kind === 'vertebrae') {
          const n = (tg.theta || []).length;
          const xs = [0], th = [base[0]], q = [base[1]];
          for (let i = 1; i <= n; ++i) { xs.push((i * this.length) / n); th.push(tg.theta[i - 1]); q.push(tg.q && tg.q.length ? tg.q[i - 1] : Math.PI / 2); }
          return [lerp(xs, th, x, base[0]), lerp(xs, q, x, base[1])];
        }
        if (tg.kind === 'table') return [lerp(tg.s, tg.theta, x, base[0]), tg.q && tg.q.length ? lerp(tg.s, tg.q, x, base[1]) : Math.PI / 2];
        return null;
      };
      if (!desired(0)) return;
      const pts = [];
      for (let i = 0; i <= ia; ++i) pts.push(new THREE.Vector3(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]));
      let r = pts[pts.length - 1].clone();
      for (let i = ia + 1; i < P; ++i) { // midpoint rule on the desired angles
        const ds = this.s[i] - this.s[i - 1];
        const [th, q] = desired((this.s[i] + this.s[i - 1]) / 2);
        r = r.clone().add(rotate(this.R, new THREE.Vector3(Math.cos(th) * Math.sin(q), Math.cos(q), Math.sin(th) * Math.sin(q))).multiplyScalar(ds));
        pts.push(r);
      }
      const geo = new THREE.TubeGeometry(new THREE.CatmullRomCurve3(pts), Math.max(16, P), this.radius * 1.8, 10, false);
      const m = new THREE.Mesh(geo, mat);
      m.visible = false;
      g.add(m);
      this.targetsByPhase[k] = m;
    });
    return g.children.length ? g : null;
  }

  setFlags(flags) {
    for (const b of this.bands) b.mesh.visible = flags.sensors;
    this.path.visible = flags.tipPath;
    if (this.target) this.target.visible = flags.target;
    if (this.vertebrae) this.vertebrae.visible = flags.vertebrae;
    for (const td of this.tendons) td.line.visible = flags.tendons;
  }

  setPhase(ph) {
    if (ph === this.phase) return;
    this.phase = ph;
    const phases = this.run.meta.phases || [];
    const locked = new Set((phases[ph] && phases[ph].locked) || []); // 1-based segment indices
    const n = this.P;
    if (this.tube && this.tube.col) {
      const col = this.tube.col;
      for (let i = 0; i < n; ++i) {
        const k = this.segIndex[i];
        const c = this.segmentColour(k, locked.has(k + 1));
        for (let j = 0; j < RADIAL; ++j) { const v = (i * RADIAL + j) * 3; col[v] = c.r; col[v + 1] = c.g; col[v + 2] = c.b; }
      }
      this.tube.geometry.attributes.color.needsUpdate = true;
    }
    if (this.vertebrae) {
      for (let j = 0; j < n - 1; ++j) { const k = this.segIndex[j]; this.vertebrae.setColorAt(j, this.segmentColour(k, locked.has(k + 1))); }
      this.vertebrae.instanceColor.needsUpdate = true;
    }
    if (this.targetsByPhase) this.targetsByPhase.forEach((m, i) => { if (m) m.visible = i === ph; });
  }

  // draw the shape in pos/ang (filled by the caller)
  updateShape() {
    const P = this.P, pos = this.pos, ang = this.ang;
    if (P === 0) return;
    if (this.tube) this.tube.update(pos, ang);
    for (const b of this.bands) b.update(pos, ang);
    if (this.vertebrae) {
      for (let j = 0; j < P - 1; ++j) {
        const th = ang[2 * j], q = ang[2 * j + 1];
        rotate(this.R, this._t.set(Math.cos(th) * Math.sin(q), Math.cos(q), Math.sin(th) * Math.sin(q)));
        this._q.setFromUnitVectors(this._z, this._t);
        this._sc.set(this.radii[j], this.radii[j], 1);
        this._v.set((pos[3 * j] + pos[3 * j + 3]) / 2, (pos[3 * j + 1] + pos[3 * j + 4]) / 2, (pos[3 * j + 2] + pos[3 * j + 5]) / 2);
        this._m.compose(this._v, this._q, this._sc);
        this.vertebrae.setMatrixAt(j, this._m);
      }
      this.vertebrae.instanceMatrix.needsUpdate = true;
    }
    for (const td of this.tendons) {
      const R = this.R;
      for (let i = 0; i < P; ++i) {
        const off = td.side * this.radii[i] * 1.15;
        const ex = -Math.sin(ang[2 * i]), ez = Math.cos(ang[2 * i]); // e_theta's x, z in the base frame
        td.buf[3 * i] = pos[3 * i] + off * (R[0] * ex + R[2] * ez);
        td.buf[3 * i + 1] = pos[3 * i + 1] + off * (R[3] * ex + R[5] * ez);
        td.buf[3 * i + 2] = pos[3 * i + 2] + off * (R[6] * ex + R[8] * ez);
      }
      td.geo.attributes.position.needsUpdate = true;
    }
    this.tip.position.set(pos[3 * P - 3], pos[3 * P - 2], pos[3 * P - 1]);
  }

  // live: append the tip to the path (grows by doubling)
  appendPath() {
    const P = this.P;
    if (this.pathCount * 3 + 3 > this.pathPos.length) {
      const b = new Float32Array(this.pathPos.length * 2); b.set(this.pathPos); this.pathPos = b;
      this.pathGeo.setAttribute('position', new THREE.BufferAttribute(this.pathPos, 3).setUsage(THREE.DynamicDrawUsage));
    }
    this.pathPos.set(this.pos.subarray(3 * P - 3, 3 * P), this.pathCount * 3);
    this.pathCount += 1;
    this.pathGeo.attributes.position.needsUpdate = true;
    this.pathGeo.setDrawRange(0, this.pathCount);
  }

  // the largest angle (rad) between a drawn vertebra's axis and the run's own points (p_{j+1} - p_j): 0 when the
  // vertebrae are drawn in the frame of the positions (a test hook: the base pose)
  vertebraMisalign() {
    if (!this.vertebrae) return this.tubeMisalign();
    let worst = 0;
    const m = new THREE.Matrix4(), q = new THREE.Quaternion(), p = new THREE.Vector3(), sc = new THREE.Vector3();
    const a = new THREE.Vector3(), d = new THREE.Vector3();
    for (let j = 0; j + 1 < this.P; ++j) {
      this.vertebrae.getMatrixAt(j, m); m.decompose(p, q, sc);
      a.set(0, 0, 1).applyQuaternion(q);
      d.set(this.pos[3 * j + 3] - this.pos[3 * j], this.pos[3 * j + 4] - this.pos[3 * j + 1], this.pos[3 * j + 5] - this.pos[3 * j + 2]).normalize();
      worst = Math.max(worst, a.angleTo(d));
    }
    return worst;
  }

  // the tube's: the largest angle (rad) between the mean of two neighbouring rings' axes (e_theta x e_q as drawn)
  // and the chord p_{i+1} - p_i (second order in the spacing)
  tubeMisalign() {
    if (!this.tube || this.tube.i1 - this.tube.i0 < 1) return null;
    let worst = 0;
    const n = this.tube.nrm, e1 = new THREE.Vector3(), e2 = new THREE.Vector3(), d = new THREE.Vector3();
    const axis = (i, out) => { // phi = 0: e_theta; phi = pi/2: e_q
      const v = i * RADIAL * 3, w = v + (RADIAL / 4) * 3;
      e1.set(n[v], n[v + 1], n[v + 2]); e2.set(n[w], n[w + 1], n[w + 2]);
      return out.crossVectors(e1, e2).normalize();
    };
    const a = new THREE.Vector3(), b = new THREE.Vector3();
    for (let i = 0; i + 1 < this.P; ++i) {
      axis(i, a).add(axis(i + 1, b)).normalize();
      d.set(this.pos[3 * i + 3] - this.pos[3 * i], this.pos[3 * i + 4] - this.pos[3 * i + 1], this.pos[3 * i + 5] - this.pos[3 * i + 2]).normalize();
      worst = Math.max(worst, Math.acos(Math.min(1, Math.abs(a.dot(d)))));
    }
    return worst;
  }

  bounds(box) {
    const run = this.run;
    const p = run.positions;
    const v = new THREE.Vector3();
    for (let k = 0; k + 2 < p.length; k += 3) box.expandByPoint(v.set(p[k], p[k + 1], p[k + 2]));
  }
}
