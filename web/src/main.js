// The page of `fkin view`: a three.js scene of the robot, a slider per joint
// variable, and the pose of a selected frame. Every pose comes from the fkin
// server (/api/fk), so what is shown is exactly `fkin pose`.

import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { STLLoader } from 'three/examples/jsm/loaders/STLLoader.js';
import { ColladaLoader } from 'three/examples/jsm/loaders/ColladaLoader.js';
import { OBJLoader } from 'three/examples/jsm/loaders/OBJLoader.js';

const $ = (id) => document.getElementById(id);

// What the browser test reads: latencies (ms) from a slider event to the
// updated pose and picture, and how many meshes are still loading.
const probe = {
  ready: false,
  meshesPending: 0,
  meshErrors: [],
  updates: 0,
  latencies: [],
  poseLatencies: [],
  renderMs: [],
  framesLatencies: [],
};
window.fkinView = probe;

const state = {
  model: null,
  q: [],
  deg: false,
  frame: '',
  inflight: false,
  pending: false,
  eventTimes: [],
};

// ---------------------------------------------------------------- scene

const container = $('view');
const renderer = new THREE.WebGLRenderer({ antialias: true });
renderer.setPixelRatio(window.devicePixelRatio);
renderer.setSize(window.innerWidth, window.innerHeight);
container.appendChild(renderer.domElement);

const scene = new THREE.Scene();
scene.background = new THREE.Color(0x1d2026);
// Robots are z-up.
THREE.Object3D.DEFAULT_UP.set(0, 0, 1);
const camera = new THREE.PerspectiveCamera(45, window.innerWidth / window.innerHeight, 0.005, 500);
camera.up.set(0, 0, 1);
camera.position.set(2, -2, 1.5);
const controls = new OrbitControls(camera, renderer.domElement);
controls.addEventListener('change', requestRender);

scene.add(new THREE.HemisphereLight(0xffffff, 0x404050, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.8);
sun.position.set(3, -2, 5);
scene.add(sun);
const fill = new THREE.DirectionalLight(0xffffff, 0.6);
fill.position.set(-3, 3, 2);
scene.add(fill);

const grid = new THREE.GridHelper(4, 40, 0x5a606c, 0x353a44);
grid.rotation.x = Math.PI / 2; // into the xy plane
scene.add(grid);
scene.add(new THREE.AxesHelper(0.25));

const robot = new THREE.Group(); // joint groups, placed by world_from_joint
const frames = new THREE.Group(); // frame axes, placed by world_from_frame
scene.add(robot, frames);
let jointGroups = [];
let frameGroups = [];
let pickables = [];
let cloudPoints = null;

let renderQueued = false;
function requestRender() {
  if (renderQueued) return;
  renderQueued = true;
  requestAnimationFrame(() => {
    renderQueued = false;
    renderer.render(scene, camera);
  });
}

window.addEventListener('resize', () => {
  camera.aspect = window.innerWidth / window.innerHeight;
  camera.updateProjectionMatrix();
  renderer.setSize(window.innerWidth, window.innerHeight);
  requestRender();
});

// A row-major 4×4 matrix (16 numbers) into an Object3D's matrix.
function place(obj, m) {
  obj.matrix.set(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7],
    m[8], m[9], m[10], m[11], m[12], m[13], m[14], m[15]);
  obj.matrixWorldNeedsUpdate = true;
}

function material(color) {
  const c = color || [0.7, 0.72, 0.75, 1];
  return new THREE.MeshStandardMaterial({
    color: new THREE.Color().setRGB(c[0], c[1], c[2], THREE.SRGBColorSpace),
    opacity: c[3],
    transparent: c[3] < 1,
    metalness: 0.1,
    roughness: 0.6,
  });
}

const manager = new THREE.LoadingManager();
// Frame the robot again once its meshes are in (only the first time).
let fittedAfterMeshes = false;
manager.onLoad = () => {
  if (!fittedAfterMeshes && probe.ready) { fittedAfterMeshes = true; fit(); }
  requestRender();
};
const loaders = {
  stl: new STLLoader(manager),
  dae: new ColladaLoader(manager),
  obj: new OBJLoader(manager),
};

// One load per mesh file; visuals that share it get clones.
const meshCache = new Map();
function loadMesh(url, format) {
  if (!meshCache.has(url)) {
    probe.meshesPending++;
    meshCache.set(url, new Promise((resolve, reject) => {
      loaders[format].load(url, resolve, undefined, reject);
    }).finally(() => { probe.meshesPending--; }));
  }
  return meshCache.get(url);
}

function meshObject(format, loaded, color) {
  if (format === 'stl') {
    return new THREE.Mesh(loaded, material(color));
  }
  if (format === 'dae') {
    const obj = loaded.scene.clone(true);
    // The file's vertices are in the link frame, as in RViz: undo the
    // loader's z-up → y-up turn, keep its unit scale.
    obj.rotation.set(0, 0, 0);
    obj.updateMatrix();
    return obj;
  }
  const obj = loaded.clone(true);
  if (color) {
    obj.traverse((o) => { if (o.isMesh) o.material = material(color); });
  }
  return obj;
}

function visualObject(v, onMesh) {
  const g = v.geometry;
  if (g.type === 'box') {
    return new THREE.Mesh(new THREE.BoxGeometry(g.size[0], g.size[1], g.size[2]), material(v.color));
  }
  if (g.type === 'sphere') {
    return new THREE.Mesh(new THREE.SphereGeometry(g.radius, 32, 16), material(v.color));
  }
  if (g.type === 'cylinder') {
    // URDF cylinders lie along z, three's along y.
    const m = new THREE.Mesh(new THREE.CylinderGeometry(g.radius, g.radius, g.length, 32), material(v.color));
    m.rotation.x = Math.PI / 2;
    const holder = new THREE.Group();
    holder.add(m);
    return holder;
  }
  const holder = new THREE.Group();
  holder.scale.set(g.scale[0], g.scale[1], g.scale[2]);
  loadMesh(g.url, g.format).then((loaded) => {
    const obj = meshObject(g.format, loaded, v.color);
    holder.add(obj);
    onMesh(holder);
  }, (err) => {
    const msg = `mesh ${g.uri} (${g.url}) could not be read: ${err && err.message ? err.message : err}`;
    probe.meshErrors.push(msg);
    console.error(msg);
    addWarning(msg);
  });
  return holder;
}

function tag(obj, info) {
  obj.traverse((o) => { o.userData.fkin = info; });
}

function buildScene(model) {
  const size = model.size;
  jointGroups = model.joints.map((j) => {
    const g = new THREE.Group();
    g.matrixAutoUpdate = false;
    g.name = j.name;
    robot.add(g);
    return g;
  });
  for (const v of model.visuals) {
    const info = { kind: 'link', name: v.link, joint: v.joint };
    const holder = new THREE.Group();
    holder.matrixAutoUpdate = false;
    place(holder, v.origin);
    const obj = visualObject(v, (mesh) => {
      tag(mesh, info);
      mesh.traverse((o) => { if (o.isMesh) pickables.push(o); });
      requestRender();
    });
    tag(obj, info);
    obj.traverse((o) => { if (o.isMesh) pickables.push(o); });
    holder.add(obj);
    jointGroups[v.joint].add(holder);
  }
  const axisLength = 0.08 * size;
  const dot = new THREE.SphereGeometry(0.012 * size, 12, 8);
  const dotMaterial = new THREE.MeshBasicMaterial({ color: 0xffffff, transparent: true, opacity: 0.35 });
  frameGroups = model.frames.map((f) => {
    const g = new THREE.Group();
    g.matrixAutoUpdate = false;
    g.add(new THREE.AxesHelper(axisLength));
    const marker = new THREE.Mesh(dot, dotMaterial);
    marker.userData.fkin = { kind: 'frame', name: f.name };
    pickables.push(marker);
    g.add(marker);
    frames.add(g);
    return g;
  });
}

async function loadCloud(info) {
  const res = await fetch(info.url);
  if (!res.ok) throw new Error(`cloud: HTTP ${res.status}`);
  const pts = new Float32Array(await res.arrayBuffer());
  const geom = new THREE.BufferGeometry();
  geom.setAttribute('position', new THREE.BufferAttribute(pts, 3));
  cloudPoints = new THREE.Points(geom, new THREE.PointsMaterial({
    color: 0x4fb3ff, size: 2, sizeAttenuation: false, transparent: true, opacity: 0.35, depthWrite: false,
  }));
  scene.add(cloudPoints);
  $('cloud-toggle').hidden = false;
  requestRender();
}

function fit() {
  const box = new THREE.Box3();
  robot.updateMatrixWorld(true);
  frames.updateMatrixWorld(true);
  box.expandByObject(robot);
  box.expandByObject(frames);
  if (box.isEmpty()) return;
  const centre = box.getCenter(new THREE.Vector3());
  const radius = Math.max(box.getSize(new THREE.Vector3()).length() / 2, 0.05);
  const dist = radius / Math.sin(THREE.MathUtils.degToRad(camera.fov / 2)) * 1.05;
  const dir = camera.position.clone().sub(controls.target).normalize();
  if (!isFinite(dir.x)) dir.set(1, -1, 0.7).normalize();
  controls.target.copy(centre);
  camera.position.copy(centre).addScaledVector(dir, dist);
  camera.near = dist / 200;
  camera.far = dist * 50;
  camera.updateProjectionMatrix();
  controls.update();
  requestRender();
}

// ---------------------------------------------------------------- joints

function range(v, size) {
  if (v.kind === 'angle') {
    return [v.lower ?? -Math.PI, v.upper ?? Math.PI];
  }
  if (v.kind === 'quaternion') return [-1, 1];
  return [v.lower ?? -size, v.upper ?? size];
}

function shown(i, value) {
  const v = state.model.variables[i];
  return v.kind === 'angle' && state.deg ? value * 180 / Math.PI : value;
}

function fromShown(i, value) {
  const v = state.model.variables[i];
  return v.kind === 'angle' && state.deg ? value * Math.PI / 180 : value;
}

const sliderRows = [];
function buildSliders(model) {
  const box = $('sliders');
  box.textContent = '';
  model.variables.forEach((v, i) => {
    const row = document.createElement('div');
    row.className = 'row';
    const label = document.createElement('label');
    label.textContent = v.name;
    label.title = `${v.name} (${v.type}, ${v.kind === 'angle' ? 'rad' : v.kind === 'length' ? 'm' : 'quaternion'})`;
    const slider = document.createElement('input');
    slider.type = 'range';
    slider.dataset.index = i;
    slider.setAttribute('aria-label', v.name);
    const num = document.createElement('input');
    num.type = 'number';
    num.step = 'any';
    num.dataset.index = i;
    num.setAttribute('aria-label', `${v.name} value`);
    slider.addEventListener('input', (e) => {
      state.eventTimes.push(e.timeStamp || performance.now());
      state.q[i] = fromShown(i, parseFloat(slider.value));
      num.value = formatBox(shown(i, state.q[i]));
      changed();
    });
    num.addEventListener('change', (e) => {
      const x = parseFloat(num.value);
      if (!isFinite(x)) { num.value = formatBox(shown(i, state.q[i])); return; }
      state.eventTimes.push(e.timeStamp || performance.now());
      state.q[i] = fromShown(i, x);
      slider.value = shown(i, state.q[i]);
      changed();
    });
    row.append(label, slider, num);
    box.appendChild(row);
    sliderRows.push({ slider, num });
  });
  const mimics = model.joints.filter((j) => j.mimic);
  $('mimics').textContent = mimics.length
    ? `Mimic joints (follow their master): ${mimics.map((j) => `${j.name} = ${j.mimic.multiplier}·${j.mimic.master} + ${j.mimic.offset}`).join(', ')}`
    : '';
  updateSliderRanges();
}

function formatBox(x) {
  return Number.isInteger(x) ? String(x) : x.toFixed(4);
}

function updateSliderRanges() {
  const model = state.model;
  model.variables.forEach((v, i) => {
    const [lo, hi] = range(v, model.size);
    const { slider, num } = sliderRows[i];
    slider.min = shown(i, lo);
    slider.max = shown(i, hi);
    slider.step = (shown(i, hi) - shown(i, lo)) / 2000;
    slider.value = shown(i, state.q[i]);
    num.value = formatBox(shown(i, state.q[i]));
  });
}

function setAll(q) {
  state.q = q.slice();
  updateSliderRanges();
  state.eventTimes.push(performance.now());
  changed();
}

function randomQ() {
  const model = state.model;
  const q = model.variables.map((v) => {
    const [lo, hi] = range(v, model.size);
    return lo + Math.random() * (hi - lo);
  });
  // Unit quaternions for floating joints.
  model.variables.forEach((v, i) => {
    if (v.kind === 'quaternion' && v.name.endsWith('.qx')) {
      const n = Math.hypot(q[i], q[i + 1], q[i + 2], q[i + 3]) || 1;
      for (let k = 0; k < 4; k++) q[i + k] /= n;
    }
  });
  return q;
}

// ---------------------------------------------------------------- poses

function changed() {
  scheduleUrl();
  if (state.inflight) { state.pending = true; return; }
  requestFk();
}

async function requestFk() {
  state.inflight = true;
  state.pending = false;
  const events = state.eventTimes;
  state.eventTimes = [];
  const params = new URLSearchParams({ q: state.q.map(String).join(','), frame: state.frame });
  try {
    const res = await fetch(`/api/fk?${params}`);
    const body = await res.json();
    if (!res.ok) {
      showError(body.error || `HTTP ${res.status}`);
    } else {
      apply(body, events);
    }
  } catch (e) {
    showError(`the fkin server does not answer (${e.message}); is fkin view still running?`);
  }
  state.inflight = false;
  if (state.pending) requestFk();
}

function showError(msg) {
  $('error').textContent = msg;
}

// Ten decimals, and no "-0.0000000000".
const fmt = (x) => (Math.abs(x) < 5e-11 ? 0 : x).toFixed(10);

// One POSIX shell word: as it is when plain, else in single quotes (as
// the server quotes the robot's options).
function shellWord(w) {
  return /^[A-Za-z0-9_\-.\/:=,+@%]+$/.test(w) ? w : `'${w.replace(/'/g, "'\\''")}'`;
}

function apply(fk, events) {
  showError(fk.warnings.join('\n'));
  fk.joints.forEach((m, i) => place(jointGroups[i], m));
  fk.frames.forEach((m, i) => place(frameGroups[i], m));
  const s = fk.selected;
  const table = $('matrix');
  table.textContent = '';
  s.matrix.forEach((row, r) => {
    const tr = table.insertRow();
    row.forEach((x, c) => {
      const td = tr.insertCell();
      td.textContent = fmt(x);
      td.dataset.r = r;
      td.dataset.c = c;
    });
  });
  $('xyz').textContent = `xyz  ${s.xyz.map(fmt).join('  ')} m`;
  const rpyText = state.deg ? s.rpy.map((x) => (x * 180 / Math.PI).toFixed(8)).join('  ') + ' °' : s.rpy.map(fmt).join('  ') + ' rad';
  $('rpy').textContent = `rpy  ${rpyText}`;
  $('quat').textContent = `quat ${s.quaternion.map(fmt).join('  ')} (x y z w)`;
  const qText = fk.q.map(String).join(',');
  $('q').textContent = qText;
  $('q').dataset.q = qText;
  $('cmd').textContent = `${state.model.command} --frame ${shellWord(s.name)} --q=${qText}`;
  if ($('frame').value !== s.name) $('frame').value = s.name;
  const shownAt = performance.now();
  renderer.render(scene, camera);
  const now = performance.now();
  for (const t of events) {
    probe.poseLatencies.push(shownAt - t);
    probe.latencies.push(now - t);
  }
  probe.renderMs.push(now - shownAt);
  probe.updates++;
  $('pose').dataset.updates = probe.updates;
  // When the browser next paints, the new picture is on screen.
  requestAnimationFrame(() => {
    const painted = performance.now();
    for (const t of events) probe.framesLatencies.push(painted - t);
  });
}

// ---------------------------------------------------------------- URL

let urlTimer = 0;
function scheduleUrl() {
  clearTimeout(urlTimer);
  urlTimer = setTimeout(() => {
    const p = new URLSearchParams(location.search);
    p.set('q', state.q.map(String).join(','));
    if (state.frame) p.set('frame', state.frame); else p.delete('frame');
    history.replaceState(null, '', `${location.pathname}?${p.toString().replace(/%2C/g, ',')}`);
  }, 250);
}

function qFromUrl(model) {
  const text = new URLSearchParams(location.search).get('q');
  if (!text) return model.neutral.slice();
  const parts = text.split(',').map((s) => s.trim()).filter((s) => s !== '');
  const q = parts.map(Number);
  if (q.length !== model.variables.length || q.some((x) => !isFinite(x))) {
    showError(`?q= in the address has ${q.length} values (${model.variables.length} expected, numbers in radians and metres): showing the zero configuration`);
    return model.neutral.slice();
  }
  return q;
}

// ---------------------------------------------------------------- hover and picking

const raycaster = new THREE.Raycaster();
const pointer = new THREE.Vector2();
let hoverQueued = false;
let lastEvent = null;
let downAt = null;

function pick(e) {
  const rect = renderer.domElement.getBoundingClientRect();
  pointer.set(((e.clientX - rect.left) / rect.width) * 2 - 1, -((e.clientY - rect.top) / rect.height) * 2 + 1);
  raycaster.setFromCamera(pointer, camera);
  const visible = pickables.filter((o) => {
    for (let p = o; p; p = p.parent) if (!p.visible) return false;
    return true;
  });
  const hit = raycaster.intersectObjects(visible, false)[0];
  return hit ? hit.object.userData.fkin : null;
}

renderer.domElement.addEventListener('pointermove', (e) => {
  lastEvent = e;
  if (hoverQueued) return;
  hoverQueued = true;
  requestAnimationFrame(() => {
    hoverQueued = false;
    const info = pick(lastEvent);
    const tip = $('tip');
    if (info) {
      tip.textContent = info.kind === 'frame' ? `frame ${info.name}` : `link ${info.name}`;
      tip.style.left = `${lastEvent.clientX + 12}px`;
      tip.style.top = `${lastEvent.clientY + 12}px`;
      tip.style.display = 'block';
    } else {
      tip.style.display = 'none';
    }
  });
});
renderer.domElement.addEventListener('pointerdown', (e) => { downAt = [e.clientX, e.clientY]; });
renderer.domElement.addEventListener('pointerup', (e) => {
  if (!downAt || Math.hypot(e.clientX - downAt[0], e.clientY - downAt[1]) > 4) return;
  const info = pick(e);
  if (!info) return;
  // A click on a link selects its frame.
  const name = info.name;
  if (state.model.frames.some((f) => f.name === name)) selectFrame(name);
});

function selectFrame(name) {
  state.frame = name;
  $('frame').value = name;
  state.eventTimes.push(performance.now());
  changed();
}

// ---------------------------------------------------------------- start

function addWarning(msg) {
  const w = $('warnings');
  w.textContent += (w.textContent ? '\n' : '') + msg;
}

// The model's end effector (as `fkin pose`), unless it does not move (a
// fixed frame listed last, like UR's `base`): then the frame on the last joint.
function defaultFrame(model) {
  const end = model.frames.find((f) => f.name === model.end_effector);
  if (end && end.joint !== 0) return end.name;
  let best = end || model.frames[0];
  for (const f of model.frames) if (f.joint >= best.joint) best = f;
  return best.name;
}

async function start() {
  const res = await fetch('/api/model');
  if (!res.ok) throw new Error(`/api/model: HTTP ${res.status}`);
  const model = await res.json();
  state.model = model;
  document.title = `fkin view: ${model.robot}`;
  $('robot').textContent = `${model.robot} (${model.variables.length} joint variables)`;
  for (const w of model.warnings) addWarning(w);
  buildScene(model);
  const select = $('frame');
  for (const f of model.frames) {
    const o = document.createElement('option');
    o.value = f.name;
    o.textContent = f.kind === 'tool' ? `${f.name} (tool)` : f.name;
    select.appendChild(o);
  }
  const params = new URLSearchParams(location.search);
  const wanted = params.get('frame');
  state.frame = wanted && model.frames.some((f) => f.name === wanted) ? wanted : defaultFrame(model);
  select.value = state.frame;
  select.addEventListener('change', () => selectFrame(select.value));
  state.q = qFromUrl(model);
  buildSliders(model);
  $('deg').addEventListener('change', () => {
    state.deg = $('deg').checked;
    updateSliderRanges();
    state.eventTimes.push(performance.now());
    changed();
  });
  $('zero').addEventListener('click', () => setAll(model.neutral));
  $('random').addEventListener('click', () => setAll(randomQ()));
  $('axes').addEventListener('change', () => { frames.visible = $('axes').checked; requestRender(); });
  $('visuals').addEventListener('change', () => { robot.visible = $('visuals').checked; requestRender(); });
  $('cloud').addEventListener('change', () => { if (cloudPoints) cloudPoints.visible = $('cloud').checked; requestRender(); });
  $('fit').addEventListener('click', fit);
  if (model.cloud) await loadCloud(model.cloud);
  await requestFk();
  fit();
  probe.ready = true;
}

start().catch((e) => {
  showError(String(e.message || e));
  console.error(e);
});
