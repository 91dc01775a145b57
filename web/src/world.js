// The run's world objects (meta.world.objects, the scenario's world.objects; docs/contact.md): planes as finite
// translucent patches with their normal, spheres, cylinders (finite: capsules, the contact model's rounded ends;
// infinite: 1.5 times the run's extent, centred on the run); objects with contact = false fainter. And the contact forces: per
// contact object its grasp force (timeseries contact_<o>_force) and per vertebra v an arrow of its normal force
// (contact_<o>_fn<v>) at the witness point the contact model uses (docs/contact.md: plane, the segment's lower end;
// sphere, the segment's point nearest the centre; cylinder, the closest points of segment and axis), on the
// object's surface along the object's normal. The runs give the forces, not the points: the points are the
// model's analytic witness points recomputed here from the drawn shape (exact at snapshots, interpolated between).
import * as THREE from 'three';
import { seriesValue } from './data.js';

const v3 = a => new THREE.Vector3(a[0], a[1], a[2]);

// closest point of segment [a, b] to point c: the parameter in [0, 1]
function segParam(a, b, c) {
  const d = b.clone().sub(a), l2 = d.lengthSq();
  return l2 > 0 ? Math.min(1, Math.max(0, c.clone().sub(a).dot(d) / l2)) : 0;
}

export class WorldView {
  // meta: the run's meta; box: the run's bounds (THREE.Box3); extent: a length scale of the view (m)
  constructor(meta, box, extent) {
    this.group = new THREE.Group();
    this.objects = [];
    const list = (meta.world && meta.world.objects) || [];
    const centre = box.getCenter(new THREE.Vector3());
    const span = Math.max(box.getSize(new THREE.Vector3()).length(), extent, 0.1);
    for (const o of list) {
      const contact = o.contact !== false;
      const mat = new THREE.MeshLambertMaterial({
        color: contact ? 0x8a9bbf : 0x6a7080, transparent: true, opacity: contact ? 0.4 : 0.14,
        side: THREE.DoubleSide, depthWrite: false,
      });
      let mesh = null;
      const p = v3(o.point || [0, 0, 0]);
      if (o.kind === 'plane') {
        const n = v3(o.normal || [0, 0, 1]).normalize();
        // a square patch 1.5 x the run's extent, centred where the run's centre projects onto the plane
        const size = 1.5 * span;
        const c = centre.clone().addScaledVector(n, -centre.clone().sub(p).dot(n));
        mesh = new THREE.Group();
        const patch = new THREE.Mesh(new THREE.PlaneGeometry(size, size), mat);
        patch.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1), n);
        mesh.add(patch);
        const edge = new THREE.LineSegments(new THREE.EdgesGeometry(patch.geometry),
          new THREE.LineBasicMaterial({ color: 0x9aa8c8, transparent: true, opacity: contact ? 0.6 : 0.25 }));
        edge.quaternion.copy(patch.quaternion);
        mesh.add(edge);
        mesh.add(new THREE.ArrowHelper(n, new THREE.Vector3(), 0.12 * span, contact ? 0xb0c0e0 : 0x707888, 0.03 * span, 0.015 * span));
        mesh.position.copy(c);
      } else if (o.kind === 'sphere') {
        mesh = new THREE.Mesh(new THREE.SphereGeometry(o.radius, 40, 24), mat);
        mesh.position.copy(p);
      } else if (o.kind === 'cylinder') {
        const axis = v3(o.axis || [0, 1, 0]).normalize();
        let geo, mid = p;
        if (o.length > 0) geo = new THREE.CapsuleGeometry(o.radius, o.length, 12, 40); // rounded ends, as in contact
        else { // infinite: over the run's extent along the axis, centred at the run's centre's projection
          const len = 1.5 * span;
          mid = p.clone().addScaledVector(axis, centre.clone().sub(p).dot(axis));
          geo = new THREE.CylinderGeometry(o.radius, o.radius, len, 48, 1, true);
        }
        mesh = new THREE.Mesh(geo, mat);
        mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), axis);
        mesh.position.copy(mid);
      }
      if (!mesh) continue;
      mesh.renderOrder = 3;
      mesh.userData = { kind: o.kind, name: o.name, contact };
      this.group.add(mesh);
      this.objects.push({ spec: o, mesh, contact });
    }
  }

  get count() { return this.objects.length; }
}

// The contact forces of one run: the grasp force per contact object and the arrows of the vertebrae's normal
// forces, where the run has the columns.
export class ContactView {
  constructor(run, radii) {
    this.run = run;
    this.radii = radii; // the arm's radius per backbone point (arm.js pointRadii)
    this.group = new THREE.Group();
    this.items = [];
    const objs = ((run.meta.world && run.meta.world.objects) || []).filter(o => o.contact !== false);
    const nv = Math.max(run.P - 1, 0);
    const positive = [];
    for (const o of objs) {
      const force = `contact_${o.name}_force`;
      if (!run.column.has(force)) continue;
      const fn = [];
      for (let v = 0; v < nv; ++v) fn.push(run.column.has(`contact_${o.name}_fn${v}`) ? `contact_${o.name}_fn${v}` : null);
      for (const name of fn) {
        if (!name) continue;
        const c = run.column.get(name);
        for (let r = 0; r < run.R; ++r) { const x = run.series[r * run.C + c]; if (x > 0) positive.push(x); }
      }
      const arrows = fn.map(() => {
        const a = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.1, 0xffd040);
        a.visible = false; a.renderOrder = 9;
        this.group.add(a);
        return a;
      });
      this.items.push({ o, force, length: `contact_${o.name}_length`, fn, arrows });
    }
    // the run's typical large normal force (the 90th percentile of the positive samples: impacts can be much
    // larger) is an arrow of a quarter of the arm's length; arrows are capped at half the arm's length
    positive.sort((x, y) => x - y);
    const f90 = positive.length ? positive[Math.floor(0.9 * (positive.length - 1))] : 0;
    this.arm = run.meta.length || 1;
    this.scale = f90 > 0 ? (0.25 * this.arm) / f90 : 0;
    this.visibleArrows = 0;
  }

  // the grasp force and contact length per object at time t: [{name, force, length}]
  values(t) {
    return this.items.map(it => ({ name: it.o.name, force: seriesValue(this.run, it.force, t), length: seriesValue(this.run, it.length, t) }));
  }

  // the arrows at time t for the shape pos (world frame)
  update(t, pos) {
    let shown = 0;
    const a = new THREE.Vector3(), b = new THREE.Vector3(), c = new THREE.Vector3(), n = new THREE.Vector3(), s = new THREE.Vector3();
    for (const it of this.items) {
      const o = it.o, p = v3(o.point), r = o.radius;
      it.fn.forEach((name, v) => {
        const arrow = it.arrows[v];
        const f = name ? seriesValue(this.run, name, t) : NaN;
        if (!(f > 0) || !(this.scale > 0) || 3 * v + 5 >= pos.length) { arrow.visible = false; return; }
        a.set(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]);
        b.set(pos[3 * v + 3], pos[3 * v + 4], pos[3 * v + 5]);
        if (o.kind === 'plane') {
          n.copy(v3(o.normal)).normalize();
          c.copy(a.clone().sub(p).dot(n) <= b.clone().sub(p).dot(n) ? a : b);
          s.copy(c).addScaledVector(n, -c.clone().sub(p).dot(n));
        } else if (o.kind === 'sphere') {
          c.copy(a).lerp(b, segParam(a, b, p));
          n.copy(c).sub(p).normalize();
          s.copy(p).addScaledVector(n, r);
        } else { // cylinder: closest points of the segment and the axis (a line, or a segment of o.length)
          const u = v3(o.axis).normalize();
          const axisPoint = x => { let k = x.clone().sub(p).dot(u); if (o.length > 0) k = Math.max(-o.length / 2, Math.min(o.length / 2, k)); return p.clone().addScaledVector(u, k); };
          let tt = 0.5; // alternate projections (converge for a segment not parallel to the axis)
          for (let i = 0; i < 20; ++i) tt = segParam(a, b, axisPoint(c.copy(a).lerp(b, tt)));
          c.copy(a).lerp(b, tt);
          const q = axisPoint(c);
          n.copy(c).sub(q).normalize();
          s.copy(q).addScaledVector(n, r);
        }
        if (!(n.lengthSq() > 0.5)) { arrow.visible = false; return; }
        const len = Math.min(f * this.scale, 0.5 * this.arm);
        arrow.position.copy(s);
        arrow.setDirection(n);
        arrow.setLength(Math.max(len, 1e-4), Math.min(0.3 * len, 0.03), Math.min(0.15 * len, 0.015));
        arrow.visible = true;
        shown += 1;
      });
    }
    this.visibleArrows = shown;
  }
}
