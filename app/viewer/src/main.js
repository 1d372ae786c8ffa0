// The nsq replay page: the runs `nsq view` embedded (poses, forces, ellipsoids, summaries)
// drawn with three.js, on one timeline. Nothing is loaded at view time.

import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { mergeVertices } from 'three/examples/jsm/utils/BufferGeometryUtils.js';

// Drawing scales, shown in the legend.
const FORCE_SCALE = 0.02; // m of arrow per N
const ELLIPSOID_SCALE = 0.5; // m of half-axis per m/rad of σ
const FLAT_AXIS = 0.008; // m: half-thickness drawn for an axis with σ = 0 (k < 3)
const MODE_COLORS = {
  none: 0x888888, unprojected: 0xd9822b, projected: 0x2b7bd9, full: 0x8e44ad,
};
const SPEEDS = [0.25, 0.5, 1, 2, 4];

const $ = (id) => document.getElementById(id);
const marks = {}; // ms since navigation start, for the browser test's timing report
const errors = [];

function fail(message) {
  errors.push(message);
  $('app').style.display = 'none';
  const box = $('error');
  box.style.display = 'block';
  box.textContent = `nsq replay: ${message}`;
}

function readData() {
  const text = $('nsq-replay-data').textContent.trim();
  if (text === '' || text.startsWith('/*')) {
    throw new Error('this page holds no replay data: it is the template; make a replay with nsq view DIR');
  }
  const data = JSON.parse(text);
  if (data.replay_format !== 1) throw new Error(`replay_format ${data.replay_format}, expected 1`);
  return data;
}

// ---- geometry -------------------------------------------------------------------------------

function meshGeometry(entry) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(entry.vertices, 3));
  geometry.setIndex(entry.triangles);
  geometry.computeVertexNormals();
  return geometry;
}

function elementGeometry(element) {
  switch (element.kind) {
    case 'mesh': return meshGeometry(element);
    case 'box': return new THREE.BoxGeometry(...element.size);
    case 'sphere': return new THREE.SphereGeometry(element.radius, 24, 16);
    case 'cylinder': {
      // three's cylinder runs along y, URDF's along z.
      const g = new THREE.CylinderGeometry(element.radius, element.radius, element.length, 24);
      return g.rotateX(Math.PI / 2);
    }
    default: throw new Error(`unknown collision element kind '${element.kind}'`);
  }
}

function setPose(object, array, offset) {
  object.position.set(array[offset], array[offset + 1], array[offset + 2]);
  object.quaternion.set(array[offset + 3], array[offset + 4], array[offset + 5], array[offset + 6]);
}

// The obstacle's surface pushed out by ρ_0 along its vertex normals: the shell the repulsive
// field starts at (exact for a sphere, close for other convex shapes).
function shellGeometry(entry, rho0) {
  let geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(entry.vertices, 3));
  geometry.setIndex(entry.triangles);
  geometry = mergeVertices(geometry);
  geometry.computeVertexNormals();
  const p = geometry.attributes.position;
  const n = geometry.attributes.normal;
  for (let i = 0; i < p.count; ++i) {
    p.setXYZ(i, p.getX(i) + rho0 * n.getX(i), p.getY(i) + rho0 * n.getY(i), p.getZ(i) + rho0 * n.getZ(i));
  }
  geometry.computeVertexNormals();
  return geometry;
}

function sharedGeometry(geometryData) {
  return {
    links: geometryData.links.map((link) => link.elements.map((e) => {
      const origin = new THREE.Object3D();
      setPose(origin, e.origin, 0);
      return { geometry: elementGeometry(e), origin };
    })),
    obstacles: geometryData.obstacles.map(meshGeometry),
    shells: geometryData.obstacles.map((o) => shellGeometry(o, geometryData.rho0)),
  };
}

// ---- one run's scene ------------------------------------------------------------------------

function linkGroup(name, elements, material) {
  const group = new THREE.Group();
  group.name = `link:${name}`;
  for (const { geometry, origin } of elements) {
    const mesh = new THREE.Mesh(geometry, material);
    mesh.position.copy(origin.position);
    mesh.quaternion.copy(origin.quaternion);
    group.add(mesh);
  }
  return group;
}

// An arrow of shaft and head along its local y axis, drawn over the arm (which would hide its
// root at the control point).
function arrow(name, color) {
  const material = new THREE.MeshBasicMaterial({ color, depthTest: false });
  const shaft = new THREE.Mesh(new THREE.CylinderGeometry(1, 1, 1, 12).translate(0, 0.5, 0), material);
  const head = new THREE.Mesh(new THREE.ConeGeometry(1, 1, 16).translate(0, 0.5, 0), material);
  shaft.name = `${name}:shaft`;
  head.name = `${name}:head`;
  const group = new THREE.Group();
  group.name = name;
  group.add(shaft, head);
  group.renderOrder = 10;
  shaft.renderOrder = 10;
  head.renderOrder = 10;
  return group;
}

function marker(name, radius, color, wire = false) {
  const m = new THREE.Mesh(new THREE.SphereGeometry(radius, 16, 10),
    new THREE.MeshBasicMaterial({ color, wireframe: wire }));
  m.name = name;
  return m;
}

function buildRun(run, geometryData, shared) {
  const color = MODE_COLORS[run.mode] ?? 0x444444;
  const root = new THREE.Group();
  root.name = `mode:${run.mode}`;
  const armMaterial = new THREE.MeshLambertMaterial({ color, flatShading: true });
  const links = geometryData.links.map((l, i) => linkGroup(l.name, shared.links[i], armMaterial));
  const obstacleMaterial = new THREE.MeshLambertMaterial({ color: 0x6a8f5a, flatShading: true });
  const obstacles = geometryData.obstacles.map((o, i) => {
    const m = new THREE.Mesh(shared.obstacles[i], obstacleMaterial);
    m.name = `obstacle:${o.name}`;
    return m;
  });
  const shellMaterial = new THREE.MeshBasicMaterial({ color: 0xcc3333, transparent: true, opacity: 0.12, depthWrite: false });
  const shells = geometryData.obstacles.map((o, i) => {
    const s = new THREE.Mesh(shared.shells[i], shellMaterial);
    s.name = `rho0_shell:${o.name}`;
    return s;
  });
  const ellipsoid = new THREE.Mesh(new THREE.SphereGeometry(1, 32, 16),
    new THREE.MeshLambertMaterial({ color: 0x7b3fc4, transparent: true, opacity: 0.6, flatShading: true }));
  ellipsoid.name = 'nsq_ellipsoid';
  ellipsoid.material.depthTest = false; // its centre lies on the link's surface
  ellipsoid.renderOrder = 9;
  const rawArrow = arrow('F_obs', 0xd62728);
  const appliedArrow = arrow('F_applied', 0x2ca02c);
  const target = marker('ee_target', 0.012, 0x111111, true);
  const contacts = [0, 1, 2, 3].map((c) => marker(`contact:${c}`, 0.012, 0xff0000));
  const trace = buildTrace(run.tracks.ee, color);
  root.add(...links, ...obstacles, ...shells, ellipsoid, rawArrow, appliedArrow, target, trace, ...contacts);
  return { run, root, color, armMaterial, links, obstacles, shells, ellipsoid, rawArrow, appliedArrow, target, trace, contacts, frame: -1 };
}

function buildTrace(ee, color) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(ee.map((v) => v ?? 0), 3));
  const line = new THREE.Line(geometry, new THREE.LineBasicMaterial({ color }));
  line.name = 'ee_trace';
  line.frustumCulled = false;
  return line;
}

// ---- posing a run at a frame ----------------------------------------------------------------

function vec3(array, frame, k = 0) {
  const i = 3 * frame + k;
  if (array[i] === null || array[i + 1] === null || array[i + 2] === null) return null;
  return new THREE.Vector3(array[i], array[i + 1], array[i + 2]);
}

const UP = new THREE.Vector3(0, 1, 0);

function setArrow(a, origin, force) {
  const length = force ? force.length() * FORCE_SCALE : 0;
  a.visible = origin !== null && length > 1e-4;
  if (!a.visible) return;
  a.position.copy(origin);
  a.quaternion.setFromUnitVectors(UP, force.clone().normalize());
  const head = Math.min(0.03, 0.4 * length);
  const [shaft, cone] = a.children;
  shaft.scale.set(0.003, length - head, 0.003);
  cone.position.set(0, length - head, 0);
  cone.scale.set(0.009, head, 0.009);
}

// Half-axes σ_i·scale along V_i (eq. 13); the axes with σ = 0 completed to a right-handed frame.
function setEllipsoid(e, tracks, frame, point) {
  const rank = tracks.rank[frame] ?? 0;
  e.visible = point !== null && rank > 0;
  if (!e.visible) return;
  const axes = [0, 1, 2].map((i) => vec3(tracks.axes, frame * 3 + i) ?? new THREE.Vector3());
  const sigma = [0, 1, 2].map((i) => tracks.sigma[3 * frame + i] ?? 0);
  const a = axes[0].clone().normalize();
  let b = rank > 1 ? axes[1].clone().normalize() : new THREE.Vector3(0, 0, 1).cross(a);
  if (b.lengthSq() < 1e-8) b = new THREE.Vector3(1, 0, 0).cross(a);
  b.normalize();
  const c = new THREE.Vector3().crossVectors(a, b);
  e.position.copy(point);
  e.quaternion.setFromRotationMatrix(new THREE.Matrix4().makeBasis(a, b, c));
  e.scale.set(...sigma.map((s) => Math.max(FLAT_AXIS, s * ELLIPSOID_SCALE)));
}

function poseRun(view, frame, showShell) {
  const t = view.run.tracks;
  view.frame = frame;
  view.links.forEach((link, i) => setPose(link, t.links, (frame * view.links.length + i) * 7));
  view.obstacles.forEach((o, i) => setPose(o, t.obstacles, (frame * view.obstacles.length + i) * 7));
  const nearest = t.nearest_obstacle[frame];
  view.shells.forEach((s, i) => {
    s.visible = showShell && i === nearest && !view.overlayHidden;
    s.position.copy(view.obstacles[i].position);
    s.quaternion.copy(view.obstacles[i].quaternion);
  });
  const point = vec3(t.control_point, frame);
  setArrow(view.rawArrow, point, vec3(t.raw_force, frame));
  setArrow(view.appliedArrow, point, vec3(t.applied_force, frame));
  setEllipsoid(view.ellipsoid, t, frame, point);
  const target = vec3(t.target, frame);
  view.target.visible = target !== null;
  if (target) view.target.position.copy(target);
  view.trace.geometry.setDrawRange(0, frame + 1);
  const count = t.contacts[frame] ?? 0;
  view.contacts.forEach((c, i) => {
    const p = vec3(t.contact_points, frame * 4 + i);
    c.visible = i < count && p !== null;
    if (c.visible) c.position.copy(p);
  });
}

// The last frame at or before time (binary search on the run's own times).
function frameAt(times, time) {
  let lo = 0;
  let hi = times.length - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (times[mid] <= time + 1e-9) lo = mid; else hi = mid - 1;
  }
  return lo;
}

// ---- the page -------------------------------------------------------------------------------

function sceneExtent(views) {
  const box = new THREE.Box3();
  for (const view of views) {
    const t = view.run.tracks;
    for (const array of [t.links, t.obstacles]) {
      for (let i = 0; i + 2 < array.length; i += 7) {
        if (array[i] !== null) box.expandByPoint(new THREE.Vector3(array[i], array[i + 1], array[i + 2]));
      }
    }
  }
  box.expandByScalar(0.15);
  return box;
}

// Lines every `step` m over ±half m in the base frame's z = 0 plane (one colour: one shader).
function floorGrid(half, step) {
  const points = [];
  for (let v = -half; v <= half + 1e-9; v += step) {
    points.push(-half, v, 0, half, v, 0, v, -half, 0, v, half, 0);
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(points, 3));
  const grid = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color: 0xd0d4da }));
  grid.name = 'floor_grid';
  return grid;
}

class Replay {
  constructor(data) {
    this.data = data;
    this.time = 0;
    this.playing = false;
    this.speed = 1;
    this.sideBySide = data.runs.length > 1;
    this.showShell = true;
    this.end = Math.max(...data.runs.map((r) => r.tracks.t[r.tracks.t.length - 1]));
    this.frameTimes = data.runs.map((r) => r.tracks.t);
    this.setUpRenderer();
    marks.renderer = performance.now();
    const shared = sharedGeometry(data.geometry);
    marks.geometry = performance.now();
    this.views = data.runs.map((run) => buildRun(run, data.geometry, shared));
    marks.runs = performance.now();
    this.views.forEach((v) => this.scene.add(v.root));
    this.extent = sceneExtent(this.views);
    this.labels = this.views.map((v) => this.makeLabel(v));
    this.layout();
  }

  setUpRenderer() {
    const container = $('view');
    this.renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setClearColor(0xf4f5f7);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8899aa, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(2, -1.5, 3);
    this.scene.add(sun);
    this.scene.add(floorGrid(2, 0.1));
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.01, 50);
    this.camera.up.set(0, 0, 1);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => this.requestRender());
    this.controls.addEventListener('start', () => { this.userMoved = true; });
    new ResizeObserver(() => this.resize()).observe(container);
  }

  makeLabel(view) {
    const div = document.createElement('div');
    div.className = 'label';
    div.textContent = view.run.mode;
    div.style.background = `#${view.color.toString(16).padStart(6, '0')}`;
    $('view').appendChild(div);
    return div;
  }

  // Side by side: the runs one beside the other along y; overlaid: all at the origin, the
  // obstacles (the same in every run) drawn once.
  layout() {
    const size = this.extent.getSize(new THREE.Vector3());
    const spacing = size.y + 0.3;
    const n = this.views.length;
    this.views.forEach((v, i) => {
      v.root.position.set(0, this.sideBySide ? (i - (n - 1) / 2) * spacing : 0, 0);
      // Overlaid, the second and later arms are see-through, and the obstacles and their shells
      // (the same in every run) are drawn once.
      const behind = !this.sideBySide && i > 0;
      v.obstacles.forEach((o) => { o.visible = !behind; });
      v.overlayHidden = behind;
      v.armMaterial.transparent = behind;
      v.armMaterial.opacity = behind ? 0.45 : 1;
      v.armMaterial.depthWrite = !behind;
      // Pushed back in depth: where the arms coincide the first one shows, not a flicker of both.
      v.armMaterial.polygonOffset = behind;
      v.armMaterial.polygonOffsetFactor = 2;
      v.armMaterial.polygonOffsetUnits = 8;
      v.armMaterial.needsUpdate = true;
    });
    this.frameCamera();
    $('layout').textContent = this.sideBySide ? 'overlay' : 'side by side';
    this.update(true);
  }

  // Looks at every run from the front (+x), slightly from above, fitting their width and height.
  frameCamera() {
    const size = this.extent.getSize(new THREE.Vector3());
    const n = this.views.length;
    const width = this.sideBySide ? n * (size.y + 0.3) : size.y;
    const vertical = Math.tan((this.camera.fov * Math.PI) / 360);
    const horizontal = vertical * this.camera.aspect;
    const distance = 0.6 + Math.max(width / 2 / horizontal, size.z / 2 / vertical);
    const center = this.extent.getCenter(new THREE.Vector3());
    const view = new THREE.Vector3(0.9, -0.12, 0.35).normalize().multiplyScalar(distance);
    this.controls.target.copy(center);
    this.camera.position.copy(center).add(view);
    this.controls.update();
  }

  resize() {
    const container = $('view');
    const w = container.clientWidth;
    const h = container.clientHeight;
    this.renderer.setSize(w, h);
    this.camera.aspect = w / Math.max(1, h);
    this.camera.updateProjectionMatrix();
    if (!this.userMoved) this.frameCamera();
    this.requestRender();
  }

  setTime(time) {
    this.time = Math.min(Math.max(0, time), this.end);
    this.update(false);
  }

  step(direction) {
    this.playing = false;
    const times = this.frameTimes[0];
    const frame = frameAt(times, this.time) + direction;
    this.setTime(times[Math.min(Math.max(0, frame), times.length - 1)]);
  }

  update(force) {
    this.views.forEach((v, i) => {
      const frame = frameAt(this.frameTimes[i], this.time);
      if (force || frame !== v.frame) poseRun(v, frame, this.showShell);
    });
    this.requestRender();
    updatePanel(this);
  }

  requestRender() {
    this.dirty = true;
  }

  render() {
    const begin = performance.now();
    this.renderer.render(this.scene, this.camera);
    if (!this.rendered) marks.firstRenderCall = performance.now() - begin;
    this.placeLabels();
    this.dirty = false;
    this.rendered = (this.rendered ?? 0) + 1;
  }

  placeLabels() {
    const w = this.renderer.domElement.clientWidth;
    const h = this.renderer.domElement.clientHeight;
    this.views.forEach((v, i) => {
      const label = this.labels[i];
      label.style.display = this.sideBySide ? 'block' : 'none';
      const p = new THREE.Vector3(this.extent.getCenter(new THREE.Vector3()).x, 0, this.extent.max.z)
        .add(v.root.position).project(this.camera);
      label.style.left = `${((p.x + 1) / 2) * w}px`;
      label.style.top = `${((1 - p.y) / 2) * h}px`;
    });
  }

  // The arm's bounding box on the canvas (CSS pixels from its top left), for the browser test.
  armScreenBox(mode) {
    const view = this.views.find((v) => v.run.mode === mode);
    if (!view) return null;
    const box = new THREE.Box3();
    view.links.forEach((l) => box.expandByObject(l));
    const rect = this.renderer.domElement.getBoundingClientRect();
    let x0 = Infinity; let y0 = Infinity; let x1 = -Infinity; let y1 = -Infinity;
    for (let c = 0; c < 8; ++c) {
      const p = new THREE.Vector3(c & 1 ? box.max.x : box.min.x, c & 2 ? box.max.y : box.min.y,
        c & 4 ? box.max.z : box.min.z).project(this.camera);
      const x = ((p.x + 1) / 2) * rect.width;
      const y = ((1 - p.y) / 2) * rect.height;
      x0 = Math.min(x0, x); y0 = Math.min(y0, y); x1 = Math.max(x1, x); y1 = Math.max(y1, y);
    }
    return { x: x0, y: y0, width: x1 - x0, height: y1 - y0 };
  }
}

// ---- panel: title, summary, values at the cursor, plot --------------------------------------

const fmt = (x, digits, scale = 1) => (x === null || x === undefined ? '–' : (scale * x).toFixed(digits));

function swatch(color) {
  return `<span class="swatch" style="background:#${color.toString(16).padStart(6, '0')}"></span>`;
}

function fillStatic(replay) {
  const { data, views } = replay;
  document.title = `nsq replay: ${data.scenario}`;
  $('title').textContent = data.scenario;
  const runs = data.runs;
  const decimation = runs.map((r) => (r.frames < r.samples
    ? `${r.mode}: ${r.samples} logged samples decimated to ${r.frames} frames (at most ${data.max_frames})`
    : `${r.mode}: all ${r.samples} logged samples shown`)).join('; ');
  $('scenario').textContent = `${data.scenario_file} · nsq ${data.nsq_version} · ${decimation}`;
  const rows = [
    ['min clearance [mm]', (s) => fmt(s.min_clearance_m, 1, 1e3)],
    ['time in ρ₀ zone [s]', (s) => fmt(s.time_in_zone_s, 2)],
    ['peak force [N]', (s) => fmt(s.peak_force_N, 2)],
    ['force impulse [N s]', (s) => fmt(s.force_impulse_Ns, 3)],
    ['ee drift max [mm]', (s) => fmt(s.ee_pos_drift_max_m, 3, 1e3)],
    ['ee rotation drift [mrad]', (s) => fmt(s.ee_rot_drift_max_rad, 3, 1e3)],
    ['contact steps', (s) => `${s.contact_steps ?? '–'}`],
    ['saturated steps', (s) => `${s.saturated_steps ?? '–'}`],
    ['min Q', (s) => fmt(s.min_quality, 4)],
    ['angle F/V at start [°]', (s) => fmt(s.avoidance_start_angle_deg, 1)],
  ];
  const head = `<tr><th></th>${views.map((v) => `<th>${swatch(v.color)}${v.run.mode}</th>`).join('')}</tr>`;
  $('summary').innerHTML = head + rows.map(([label, f]) =>
    `<tr><td>${label}</td>${runs.map((r) => `<td>${f(r.summary)}</td>`).join('')}</tr>`).join('');
  $('legend').innerHTML = [
    `${swatch(0xd62728)}F_obs, the repulsive force (eq. 16) at the control point`,
    `${swatch(0x2ca02c)}applied force F_S for the mode (projected: eq. 14; unprojected: F_obs itself, drawn over it)`,
    `arrows: ${FORCE_SCALE * 100} cm per N`,
    `${swatch(0x7b3fc4)}null-space-quality ellipsoid at the control point: half-axes σ_i along V_i (eq. 13), drawn ${ELLIPSOID_SCALE} m per m/rad; an axis with σ = 0 (rank k &lt; 3) is drawn ${FLAT_AXIS * 1e3} mm thick`,
    `${swatch(0xcc3333)}ρ₀ = ${data.geometry.rho0} m shell around the nearest obstacle`,
    '○ end-effector target; line: its trace; red dots: contacts (Bullet)',
    'drag: orbit · wheel: zoom · right-drag: pan · space: play/pause · ←/→: step',
  ].map((l) => `<div>${l}</div>`).join('');
}

function updatePanel(replay) {
  $('time').textContent = `t = ${replay.time.toFixed(3)} s / ${replay.end.toFixed(2)} s`;
  $('scrub').max = String(replay.end);
  $('scrub').value = String(replay.time);
  $('play').textContent = replay.playing ? '❚❚' : '▶';
  const value = (v, key, k, digits, scale = 1) => fmt(v.run.tracks[key][v.frame * k], digits, scale);
  const norm = (v, key) => {
    const f = vec3(v.run.tracks[key], v.frame);
    return f ? f.length().toFixed(2) : '–';
  };
  const rows = [
    ['clearance [mm]', (v) => value(v, 'clearance', 1, 1, 1e3)],
    ['|F_obs| [N]', (v) => norm(v, 'raw_force')],
    ['|F applied| [N]', (v) => norm(v, 'applied_force')],
    ['Q (σ₁⋯σ_k)', (v) => value(v, 'quality', 1, 4)],
    ['σ₁ [m/rad]', (v) => value(v, 'sigma', 3, 4)],
    ['angle F/V [°]', (v) => value(v, 'angle_deg', 1, 1)],
    ['contacts', (v) => `${v.run.tracks.contacts[v.frame] ?? 0}`],
  ];
  $('now').innerHTML = `<tr><th></th>${replay.views.map((v) => `<th>${v.run.mode}</th>`).join('')}</tr>` +
    rows.map(([label, f]) => `<tr><td>${label}</td>${replay.views.map((v) => `<td>${f(v)}</td>`).join('')}</tr>`).join('');
  drawPlot(replay);
}

// Clearance (solid, left axis, mm) and applied-force magnitude (dashed, right axis, N) of every
// run over time, drawn once; then a cursor at the current time over it.
function drawPlot(replay) {
  const canvas = $('plot');
  const ratio = window.devicePixelRatio || 1;
  const w = canvas.clientWidth;
  const h = canvas.clientHeight;
  if (!replay.plotImage || replay.plotImage.width !== w * ratio || replay.plotImage.height !== h * ratio) {
    canvas.width = w * ratio;
    canvas.height = h * ratio;
    replay.plotImage = document.createElement('canvas');
    replay.plotImage.width = w * ratio;
    replay.plotImage.height = h * ratio;
    replay.plotAxes = drawPlotCurves(replay, replay.plotImage.getContext('2d'), w, h, ratio);
  }
  const g = canvas.getContext('2d');
  g.setTransform(1, 0, 0, 1, 0, 0);
  g.clearRect(0, 0, canvas.width, canvas.height);
  g.drawImage(replay.plotImage, 0, 0);
  g.setTransform(ratio, 0, 0, ratio, 0, 0);
  const { x, pad } = replay.plotAxes;
  g.strokeStyle = '#000';
  g.beginPath(); g.moveTo(x(replay.time), pad.t); g.lineTo(x(replay.time), h - pad.b); g.stroke();
  canvas.onclick = (event) => {
    const r = canvas.getBoundingClientRect();
    replay.playing = false;
    replay.setTime(((event.clientX - r.left - pad.l) / (r.width - pad.l - pad.r)) * replay.end);
  };
}

function drawPlotCurves(replay, g, w, h, ratio) {
  g.setTransform(ratio, 0, 0, ratio, 0, 0);
  const pad = { l: 34, r: 30, t: 8, b: 18 };
  const rho0 = replay.data.geometry.rho0;
  const clearanceMax = 2 * rho0 * 1e3;
  const forces = replay.views.map((v) => v.run.tracks.t.map((_, i) => {
    const f = vec3(v.run.tracks.applied_force, i);
    return f ? f.length() : 0;
  }));
  const forceMax = Math.max(1, ...forces.map((f) => Math.max(...f))) * 1.1;
  const x = (t) => pad.l + (t / replay.end) * (w - pad.l - pad.r);
  const yc = (c) => pad.t + (1 - Math.min(c, clearanceMax) / clearanceMax) * (h - pad.t - pad.b);
  const yf = (f) => pad.t + (1 - f / forceMax) * (h - pad.t - pad.b);
  g.strokeStyle = '#ccc';
  g.setLineDash([2, 3]);
  g.beginPath(); g.moveTo(pad.l, yc(rho0 * 1e3)); g.lineTo(w - pad.r, yc(rho0 * 1e3)); g.stroke();
  replay.views.forEach((v, k) => {
    const t = v.run.tracks.t;
    const color = `#${v.color.toString(16).padStart(6, '0')}`;
    g.strokeStyle = color;
    g.setLineDash([]);
    g.beginPath();
    t.forEach((ti, i) => g.lineTo(x(ti), yc((v.run.tracks.clearance[i] ?? Infinity) * 1e3)));
    g.stroke();
    g.setLineDash([4, 3]);
    g.beginPath();
    t.forEach((ti, i) => g.lineTo(x(ti), yf(forces[k][i])));
    g.stroke();
  });
  g.setLineDash([]);
  g.fillStyle = '#444';
  g.font = '10px system-ui, sans-serif';
  g.fillText(`${clearanceMax.toFixed(0)} mm`, 2, pad.t + 8);
  g.fillText('0', pad.l - 10, h - pad.b);
  g.fillText(`${forceMax.toFixed(0)} N`, w - pad.r + 2, pad.t + 8);
  g.fillText(`${replay.end.toFixed(1)} s`, w - pad.r - 22, h - 4);
  $('plotlegend').textContent = 'solid: clearance [mm] (dotted grey: ρ₀); dashed: |F applied| [N]; click to seek';
  return { x, pad };
}

// ---- controls and the loop ------------------------------------------------------------------

function hashTime() {
  const match = /(?:^#|&)t=([0-9.eE+-]+)/.exec(window.location.hash);
  const t = match ? Number(match[1]) : NaN;
  return Number.isFinite(t) ? t : null;
}

function wireControls(replay) {
  $('play').onclick = () => {
    if (!replay.playing && replay.time >= replay.end) replay.setTime(0);
    replay.playing = !replay.playing;
    replay.update(false);
  };
  $('back').onclick = () => replay.step(-1);
  $('forward').onclick = () => replay.step(1);
  $('scrub').oninput = (event) => { replay.playing = false; replay.setTime(Number(event.target.value)); };
  $('speed').onchange = (event) => { replay.speed = SPEEDS.includes(Number(event.target.value)) ? Number(event.target.value) : 1; };
  $('shell').onchange = (event) => { replay.showShell = event.target.checked; replay.update(true); };
  $('layout').onclick = () => { replay.sideBySide = !replay.sideBySide; replay.layout(); };
  $('layout').style.display = replay.views.length > 1 ? '' : 'none';
  window.addEventListener('hashchange', () => {
    const t = hashTime();
    if (t !== null) { replay.playing = false; replay.setTime(t); }
  });
  window.addEventListener('keydown', (event) => {
    if (event.target.tagName === 'SELECT') return;
    if (event.key === ' ') { event.preventDefault(); $('play').click(); }
    if (event.key === 'ArrowLeft') replay.step(-1);
    if (event.key === 'ArrowRight') replay.step(1);
  });
}

function loop(replay, last) {
  requestAnimationFrame((now) => {
    if (replay.playing) {
      const time = replay.time + (Math.min(now - last, 100) / 1000) * replay.speed;
      if (time >= replay.end) replay.playing = false;
      replay.setTime(time);
    }
    if (replay.dirty) replay.render();
    if (replay.firstRenderMs === undefined && replay.rendered) replay.firstRenderMs = performance.now();
    loop(replay, now);
  });
}

// The test hook: read-only views of the scene and the state (tests/viewer).
function exposeTestHook(replay) {
  const names = () => {
    const out = [];
    replay.scene.traverse((o) => { if (o.name) out.push(o.name); });
    return out;
  };
  const objectVisible = (mode, name) => {
    const view = replay.views.find((v) => v.run.mode === mode);
    const o = view && view.root.getObjectByName(name);
    return Boolean(o && o.visible);
  };
  const linkPosition = (mode, link) => {
    const view = replay.views.find((v) => v.run.mode === mode);
    const o = view && view.root.getObjectByName(`link:${link}`);
    return o ? o.getWorldPosition(new THREE.Vector3()).toArray() : null;
  };
  window.__nsq = Object.freeze({
    get ready() { return Boolean(replay.rendered); },
    /** ms from the start of navigation to the first frame drawn. */
    get firstRenderMs() { return replay.firstRenderMs; },
    get marks() { return { ...marks }; },
    get time() { return replay.time; },
    get playing() { return replay.playing; },
    get modes() { return replay.views.map((v) => v.run.mode); },
    get errors() { return errors.slice(); },
    names,
    objectVisible,
    linkPosition,
    armScreenBox: (mode) => replay.armScreenBox(mode),
  });
}

function main() {
  marks.script = performance.now();
  let data;
  try {
    data = readData();
  } catch (error) {
    fail(error.message);
    return;
  }
  marks.parsed = performance.now();
  const replay = new Replay(data);
  marks.built = performance.now();
  fillStatic(replay);
  wireControls(replay);
  replay.resize();
  const t = hashTime();
  replay.playing = t === null;
  replay.setTime(t ?? 0);
  exposeTestHook(replay);
  loop(replay, performance.now());
}

try {
  main();
} catch (error) {
  fail(error.message);
  throw error;
}
