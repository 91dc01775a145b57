// The scene: renderer (preserveDrawingBuffer for screenshots), camera (Z up) with OrbitControls and the two
// presets, lights, the base frame, a ground grid and the world cylinder.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

export class Scene {
  constructor(canvas, antialias = true) {
    this.canvas = canvas;
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(1);
    this.renderer.setClearColor(0x1b1d22);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.001, 100);
    this.camera.up.set(0, 0, 1);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.enableDamping = false;
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x303040, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(1, -2, 3);
    this.scene.add(sun);
    this.axes = new THREE.AxesHelper(0.15);
    this.scene.add(this.axes);
    this.grid = null;
    this.cylinder = null;
    this.box = new THREE.Box3(new THREE.Vector3(-0.1, -0.1, 0), new THREE.Vector3(0.1, 0.1, 0.1));
  }

  setBounds(box, length) {
    this.box.copy(box);
    if (this.box.isEmpty()) this.box.set(new THREE.Vector3(-length, -length, 0), new THREE.Vector3(length, length, length));
    this.axes.scale.setScalar(Math.max(length, 0.1) / 0.15 * 0.12);
    if (this.grid) this.scene.remove(this.grid);
    const size = Math.max(2 * length, 0.2);
    this.grid = new THREE.GridHelper(size, 10, 0x3a3f4a, 0x2c3038);
    this.grid.rotation.x = Math.PI / 2; // the XY plane (Z up)
    this.scene.add(this.grid);
  }

  // cylinder of radius r along axis through centre over [a0, a1] of the axis coordinate
  setCylinder(centre, axis, r, a0, a1) {
    if (this.cylinder) this.scene.remove(this.cylinder);
    const len = Math.max(a1 - a0, 2 * r);
    const geo = new THREE.CylinderGeometry(r, r, len, 48, 1, true);
    const mat = new THREE.MeshLambertMaterial({ color: 0x7788aa, transparent: true, opacity: 0.22, side: THREE.DoubleSide, depthWrite: false });
    const m = new THREE.Mesh(geo, mat);
    m.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), axis.clone().normalize());
    m.position.copy(centre).addScaledVector(axis, (a0 + a1) / 2);
    m.renderOrder = 2;
    this.cylinder = m;
    this.scene.add(m);
  }

  // 'xoz': looking along +Y (x right, z up); '3d': from the front-right, above
  preset(kind, box) {
    const b = box || this.box;
    const c = b.getCenter(new THREE.Vector3());
    const size = b.getSize(new THREE.Vector3());
    const r = Math.max(size.x, size.y, size.z, 0.05) * 0.5;
    const fov = (this.camera.fov * Math.PI) / 180;
    const aspect = this.camera.aspect || 1;
    const d = (r * (box ? 1.5 : 1.05)) / Math.tan(fov / 2) / Math.min(1, aspect) + 0.5 * r;
    const dir = kind === 'xoz' ? new THREE.Vector3(0, -1, 0) : new THREE.Vector3(0.9, -1.2, 0.7).normalize();
    this.camera.position.copy(c).addScaledVector(dir, d);
    this.camera.near = d / 100; this.camera.far = d * 10;
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(c);
    this.controls.update();
  }

  resize() {
    const w = this.canvas.clientWidth, h = this.canvas.clientHeight;
    if (w === 0 || h === 0) return false;
    const s = this.renderer.getSize(new THREE.Vector2());
    if (s.x === w && s.y === h) return false;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    return true;
  }

  render() { this.renderer.render(this.scene, this.camera); }

  project(v) {
    const p = v.clone().project(this.camera);
    return { x: ((p.x + 1) / 2) * this.canvas.clientWidth, y: ((1 - p.y) / 2) * this.canvas.clientHeight };
  }
}
