// The 3D player: a skeleton (bones as lines, joints as dots) drawn with three.js from
// world positions, frame by frame, an optional trail of one joint, and in the
// side-by-side mode a second skeleton (another stream of the clip) beside the first.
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

// One drawn skeleton: bones (line segments between each node and its parent) and joints (dots).
class Figure {
  constructor(scene, boneColor, jointColor) {
    this.bones = new THREE.LineSegments(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: boneColor }));
    this.joints = new THREE.Points(new THREE.BufferGeometry(), new THREE.PointsMaterial({ color: jointColor, size: 6, sizeAttenuation: false }));
    scene.add(this.bones, this.joints);
  }
  load(parents) {
    const pairs = [];
    parents.forEach((p, n) => { if (p >= 0) pairs.push(p, n); });
    this.pairs = pairs;
    this.bones.geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(pairs.length * 3), 3));
    this.joints.geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(parents.length * 3), 3));
  }
  // Draws sample k of `track`, moved by `offset` (x, y, z).
  draw(track, k, offset) {
    const jp = this.joints.geometry.attributes.position, bp = this.bones.geometry.attributes.position;
    const put = (arr, at, n) => { const v = track.node(k, n); for (let c = 0; c < 3; ++c) arr[at + c] = v[c] + offset[c]; };
    for (let n = 0; n < track.nodes; ++n) put(jp.array, n * 3, n);
    this.pairs.forEach((n, i) => put(bp.array, i * 3, n));
    jp.needsUpdate = bp.needsUpdate = true;
  }
  set visible(v) { this.bones.visible = this.joints.visible = v; }
  drawn() { return Array.from(this.joints.geometry.attributes.position.array); }
}

export class Player {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setClearColor(0xf4f4f4);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1e6);
    this.figure = new Figure(this.scene, 0x264d99, 0xcc3319);
    this.second = new Figure(this.scene, 0x8a8a8a, 0xe08a00);  // the side-by-side stream
    this.second.visible = false;
    this.compareTrack = null;
    this.offset = [0, 0, 0];
    this.trail = new THREE.Line(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: 0x2a9d3a }));
    this.scene.add(this.trail);
    this.frame = 0;
    this.trailNode = -1;
    this.pending = null;  // the animation frame that will render, and the callbacks waiting for it
    this.rendered = [];
    // The shaders compiled now, while the page loads, not on a clip's first draw (SwiftShader
    // takes tens of milliseconds for them).
    this.renderer.compile(this.scene, this.camera);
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
    this.figure.load(parents);
    this.track = track;
    this.frame = 0;
    this.setCompare(null);
    this.setTrail(this.trailNode);
  }
  // The side-by-side stream (its parents and full-rate track), drawn beside the clip, or
  // none (null). The offset along x is 1.5 x the larger of the clip's width and depth at frame 0.
  setCompare(parents, track) {
    this.compareTrack = parents ? track : null;
    this.second.visible = !!parents;
    if (parents) {
      this.second.load(parents);
      const box = this.boxOf(this.track, [0, 0, 0]);
      const size = box.getSize(new THREE.Vector3());
      this.offset = [1.5 * Math.max(size.x, size.z, 0.3 * size.y), 0, 0];
    } else {
      this.offset = [0, 0, 0];
    }
    this.frameCamera();
    if (this.pairsReady()) this.show(this.frame);
  }
  pairsReady() { return !!this.figure.pairs && !!this.track; }
  boxOf(track, offset) {
    const box = new THREE.Box3();
    for (let n = 0; n < track.nodes; ++n) {
      const v = track.node(0, n);
      box.expandByPoint(new THREE.Vector3(v[0] + offset[0], v[1] + offset[1], v[2] + offset[2]));
    }
    return box;
  }
  // A better track of the same clip (the full clip after the preview).
  refine(track) { this.track = track; this.setTrail(this.trailNode); this.show(this.frame); }
  frameCamera() {
    const box = this.boxOf(this.track, [0, 0, 0]);
    if (this.compareTrack) box.union(this.boxOf(this.compareTrack, this.offset));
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
    this.figure.draw(t, k, [0, 0, 0]);
    if (this.compareTrack) this.second.draw(this.compareTrack, this.compareTrack.sampleAt(f), this.offset);
    this.shownSample = k;
    this.render();
  }
  // The joint positions drawn now (node-major x, y, z), for tests and tools.
  drawnJoints() { return this.figure.drawn(); }
  // The side-by-side stream's joints drawn now, without the offset.
  drawnCompareJoints() {
    if (!this.compareTrack) return null;
    return this.second.drawn().map((v, i) => v - this.offset[i % 3]);
  }
  // Renders at the browser's next frame, once however many changes come before it: each
  // render is queued to the GPU process, and (with SwiftShader) drawn on the same CPU cores.
  render() {
    if (this.pending === null) this.pending = requestAnimationFrame(() => this.renderNow());
  }
  renderNow() {
    this.pending = null;
    this.renderer.render(this.scene, this.camera);
    const done = this.rendered;
    this.rendered = [];
    for (const f of done) f();
  }
  // Calls f once the scene as it is now has been rendered (at the next frame).
  afterRender(f) { this.rendered.push(f); this.render(); }
}
