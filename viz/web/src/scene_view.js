// The 3-D view: the arm from the task's URDF (collision primitives: the URDF has no meshes),
// the scene objects, the plan and executed paths of the feature frame, one arrow per push.
// Everything is in phri's world frame (z up), inside a group turned to three.js's y up.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import URDFLoader from 'urdf-loader';

const ARROW_M_PER_N = 0.02;  // arrow length per newton of hand force, clamped below

/// True when WebGL runs on the CPU (SwiftShader, llvmpipe): then the page draws cheaper and
/// less often, so that a page on the robot's own computer takes little CPU from the services.
function softwareRendering() {
  const gl = document.createElement('canvas').getContext('webgl2');
  if (!gl) return true;
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  const name = String(info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER));
  gl.getExtension('WEBGL_lose_context')?.loseContext();
  return /swiftshader|llvmpipe|softpipe|software/i.test(name);
}

/// A polyline whose points are appended in place (the executed path grows at 20 points/s).
class GrowingLine extends THREE.Line {
  constructor(color) {
    super(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color }));
    this.frustumCulled = false;  // no bounding sphere to recompute on every append
    this.count = 0;
    this.allocate(1024);
  }

  allocate(capacity) {
    const old = this.array;
    this.array = new Float32Array(3 * capacity);
    if (old) this.array.set(old.subarray(0, 3 * this.count));
    this.geometry.setAttribute('position', new THREE.BufferAttribute(this.array, 3));
  }

  set(points) {
    this.count = 0;
    this.append(points);
  }

  append(points) {
    if (this.count + points.length > this.array.length / 3) this.allocate(2 * (this.count + points.length));
    for (const p of points) this.array.set(p, 3 * this.count++);
    this.geometry.attributes.position.needsUpdate = true;
    this.geometry.setDrawRange(0, this.count);
  }

  last() { return this.count ? Array.from(this.array.subarray(3 * this.count - 3, 3 * this.count)) : null; }
}

function objectMesh(o) {
  const solid = o.collision;
  const material = new THREE.MeshLambertMaterial({
    color: solid ? 0x8d8a83 : 0x6f9fd8, transparent: !solid, opacity: solid ? 1 : 0.15, depthWrite: solid });
  let geometry;
  if (o.shape === 'box') {
    geometry = new THREE.BoxGeometry(2 * o.half_extents[0], 2 * o.half_extents[1], 2 * o.half_extents[2]);
  } else if (o.shape === 'cylinder') {
    geometry = new THREE.CylinderGeometry(o.radius, o.radius, o.length, 32).rotateX(Math.PI / 2);  // its z
  } else if (o.shape === 'sphere') {
    geometry = new THREE.SphereGeometry(o.radius, 24, 16);
  } else {
    geometry = new THREE.SphereGeometry(0.015, 8, 6);  // a point of interest
  }
  const mesh = new THREE.Mesh(geometry, material);
  mesh.position.fromArray(o.position);
  mesh.quaternion.fromArray(o.quaternion);
  mesh.name = o.name;
  return mesh;
}

export class SceneView {
  constructor(canvas) {
    this.canvas = canvas;
    this.software = softwareRendering();
    this.frameMs = this.software ? 100 : 1000 / 30;  // ≤ 10 frames/s drawn on the CPU, else ≤ 30
    this.lastRender = -Infinity;
    // preserveDrawingBuffer: the page test reads the canvas's pixels back.
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: !this.software, preserveDrawingBuffer: true });
    // A CPU renderer's cost grows with the pixels it fills: half the resolution, a quarter of them.
    this.renderer.setPixelRatio(this.software ? 0.5 : window.devicePixelRatio);
    this.renderer.setClearColor(0xf4f4f2);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.01, 50);
    // From beside the table, opposite the person (three.js (x, y, z) is phri's (x, z, −y)).
    this.camera.position.set(0.7, 1.0, -1.5);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.target.set(-0.35, 0.1, 0.0);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x777777, 2.0));
    const sun = new THREE.DirectionalLight(0xffffff, 1.5);
    sun.position.set(1, 3, 2);
    this.scene.add(sun);
    this.world = new THREE.Group();
    this.world.rotation.x = -Math.PI / 2;  // phri's z up → three's y up
    this.scene.add(this.world);
    this.world.add(new THREE.AxesHelper(0.15));
    this.objects = new THREE.Group();
    this.arrows = new THREE.Group();
    this.plan = new GrowingLine(0x1f6fd1);
    this.executed = new GrowingLine(0x333333);
    this.world.add(this.objects, this.arrows, this.plan, this.executed);
    this.robot = null;
    this.urdf = null;
    this.jointNames = [];
    this.frameLink = null;
    this.arm = null;
    this.armPending = false;
    // Drawn only after a change, at most once per frameMs: an idle page costs nothing.
    this.frameRequested = false;
    this.controls.addEventListener('change', () => this.invalidate());
    new ResizeObserver(() => this.invalidate()).observe(canvas);
    this.invalidate();
  }

  async setScene(scene) {
    this.objects.clear();
    for (const o of scene.objects) this.objects.add(objectMesh(o));
    this.jointNames = scene.joint_names;
    this.frameLink = scene.feature_frame;
    if (this.urdf !== scene.urdf) {
      this.urdf = scene.urdf;
      const loader = new URDFLoader();
      loader.parseCollision = true;  // the only geometry this URDF has
      const robot = await loader.loadAsync(scene.urdf);
      const material = new THREE.MeshLambertMaterial({ color: 0xe08a2c, roughness: 0.6 });
      robot.traverse((c) => {
        if (c.isURDFCollider) c.visible = true;
        if (c.isMesh) c.material = material;
        if (c.isURDFJoint) c.ignoreLimits = true;  // show what the arm reports, as phri's FK computes it
      });
      if (this.robot) this.world.remove(this.robot);
      this.robot = robot;
      this.world.add(robot);
    }
    if (this.arm) this.setArm(this.arm);
    this.invalidate();
  }

  setArm(arm) {
    this.arm = arm;
    this.armPending = true;  // posed when drawn: statuses come faster than frames are drawn
    this.invalidate();
  }

  poseArm() {
    if (!this.armPending || !this.robot) return;
    this.armPending = false;
    if (this.arm) this.jointNames.forEach((name, i) => this.robot.setJointValue(name, this.arm.q[i]));
  }

  setPlan(plan) {
    this.plan.set(plan ? plan.path : []);
    this.invalidate();
  }

  resetExecuted(points) {
    this.executed.set(points);
    this.invalidate();
  }

  appendExecuted(points) {
    if (!points.length) return;
    this.executed.append(points);
    this.invalidate();
  }

  setPush(push) {
    const old = this.arrows.getObjectByName(`push-${push.seq}`);
    if (old) this.arrows.remove(old);
    const force = new THREE.Vector3().fromArray(push.force);
    const newtons = force.length();
    if (newtons === 0) force.set(0, 0, 1);
    const length = Math.min(0.4, Math.max(0.06, ARROW_M_PER_N * newtons));
    const arrow = new THREE.ArrowHelper(force.normalize(), new THREE.Vector3().fromArray(push.origin), length,
      0xd1341f, 0.05, 0.03);
    arrow.name = `push-${push.seq}`;
    this.arrows.add(arrow);
    this.invalidate();
  }

  clearPushes() {
    this.arrows.clear();
    this.invalidate();
  }

  pushCount() { return this.arrows.children.length; }

  lastExecuted() { return this.executed.last(); }

  /// The feature-frame link's origin in phri's world frame, as three.js places it (m).
  linkPosition(name) {
    if (!this.robot || !this.robot.links[name]) return null;
    this.poseArm();
    this.scene.updateMatrixWorld(true);
    const p = this.robot.links[name].getWorldPosition(new THREE.Vector3());
    this.world.worldToLocal(p);
    return [p.x, p.y, p.z];
  }

  /// Something changed: draw it with the next frame the rate allows.
  invalidate() {
    this.dirty = true;
    if (this.frameRequested) return;
    this.frameRequested = true;
    const wait = Math.max(0, this.lastRender + this.frameMs - performance.now());
    setTimeout(() => requestAnimationFrame((now) => { this.frameRequested = false; this.render(now); }), wait);
  }

  render(now) {
    const w = this.canvas.clientWidth, h = this.canvas.clientHeight;
    const ratio = this.renderer.getPixelRatio();
    if (this.canvas.width !== Math.floor(w * ratio) || this.canvas.height !== Math.floor(h * ratio)) {
      this.renderer.setSize(w, h, false);
      this.camera.aspect = w / Math.max(1, h);
      this.camera.updateProjectionMatrix();
      this.dirty = true;  // a resized canvas is blank
    }
    if (!this.dirty) return;
    this.dirty = false;
    this.lastRender = now;
    this.poseArm();
    this.renderer.render(this.scene, this.camera);
  }
}
