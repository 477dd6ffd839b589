// The 3D player: a skeleton (bones as lines, joints as dots) drawn with three.js from
// world positions, frame by frame, and an optional trail of one joint.
import * as THREE from 'three';

// Positions of `nodes` nodes for frames first, first + step, ... (a Float32Array, frame-major x, y, z).
export class Track {
  constructor(data, nodes, first, step, level, bytes) {
    Object.assign(this, { data, nodes, first, step, level, bytes });
    this.count = data.length / (nodes * 3);
  }
  // The sample shown at full-rate frame f: the latest one at or before it.
  sampleAt(f) {
    const k = Math.floor((f - this.first) / this.step);
    return Math.min(Math.max(k, 0), this.count - 1);
  }
  frameOf(k) { return this.first + k * this.step; }
  node(k, n) { const i = (k * this.nodes + n) * 3; return this.data.subarray(i, i + 3); }
}

export class Player {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setClearColor(0xf4f4f4);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1e6);
    this.bones = new THREE.LineSegments(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: 0x264d99 }));
    this.joints = new THREE.Points(new THREE.BufferGeometry(), new THREE.PointsMaterial({ color: 0xcc3319, size: 6, sizeAttenuation: false }));
    this.trail = new THREE.Line(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: 0x2a9d3a }));
    this.scene.add(this.bones, this.joints, this.trail);
    this.frame = 0;
    this.trailNode = -1;
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }
  resize() {
    const w = Math.max(this.container.clientWidth, 1), h = Math.max(this.container.clientHeight, 1);
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.render();
  }
  // A new clip: its parents (node -> parent index, -1 for a root) and a first track.
  load(parents, track) {
    this.parents = parents;
    const pairs = [];
    parents.forEach((p, n) => { if (p >= 0) pairs.push(p, n); });
    this.pairs = pairs;
    this.bones.geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(pairs.length * 3), 3));
    this.joints.geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(parents.length * 3), 3));
    this.track = track;
    this.frame = 0;
    this.frameCamera();
    this.setTrail(this.trailNode);
  }
  // A better track of the same clip (the full clip after the preview).
  refine(track) { this.track = track; this.setTrail(this.trailNode); this.show(this.frame); }
  frameCamera() {
    const box = new THREE.Box3();
    for (let n = 0; n < this.track.nodes; ++n) box.expandByPoint(new THREE.Vector3(...this.track.node(0, n)));
    const c = box.getCenter(new THREE.Vector3()), size = box.getSize(new THREE.Vector3());
    this.height = size.y || 1;
    const d = Math.max(size.x, size.y, size.z, 1e-6) * 2.6;
    this.camera.position.set(c.x + d * 0.6, c.y + d * 0.25, c.z + d * 0.8);
    this.camera.near = d / 1000; this.camera.far = d * 100;
    this.camera.updateProjectionMatrix();
    this.camera.lookAt(c);
  }
  setTrail(node) {
    this.trailNode = node;
    const t = this.track;
    if (node < 0 || !t) { this.trail.visible = false; this.render(); return; }
    const pts = new Float32Array(t.count * 3);
    for (let k = 0; k < t.count; ++k) pts.set(t.node(k, node), k * 3);
    this.trail.geometry.setAttribute('position', new THREE.BufferAttribute(pts, 3));
    this.trail.visible = true;
    this.render();
  }
  // Draws full-rate frame f from the current track.
  show(f) {
    this.frame = f;
    const t = this.track, k = t.sampleAt(f);
    const jp = this.joints.geometry.attributes.position, bp = this.bones.geometry.attributes.position;
    for (let n = 0; n < t.nodes; ++n) jp.array.set(t.node(k, n), n * 3);
    this.pairs.forEach((n, i) => bp.array.set(t.node(k, n), i * 3));
    jp.needsUpdate = bp.needsUpdate = true;
    this.shownSample = k;
    this.render();
  }
  // The joint positions drawn now (node-major x, y, z), for tests and tools.
  drawnJoints() { return Array.from(this.joints.geometry.attributes.position.array); }
  render() { this.renderer.render(this.scene, this.camera); }
}
