// The warpkit editor (docs/editor.md): a three.js view of one mesh deformed by one rig, both held
// by the WebAssembly core in a Web Worker (worker.js). The page keeps only what it draws and the
// rig's canonical text; every edit goes to the core (set_parameter or a whole new rig) and comes
// back as positions, so what is shown is what `warpkit deform` writes.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { TransformControls } from 'three/examples/jsm/controls/TransformControls.js';
import { handlesOf, controlPointPath, stageTemplate, newWireStage, newWire } from './rig_model.js';
import { buildProperties } from './properties.js';

// ---------------------------------------------------------------- the core, in a worker
const worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
let nextId = 0;
const pending = new Map();
worker.onmessage = (e) => {
  const { id, error, ...result } = e.data;
  const p = pending.get(id);
  pending.delete(id);
  if (error) p.reject(new Error(error));
  else p.resolve(result);
};
function call(op, ...args) {
  return callTransferring(op, [], ...args);
}
// As call, handing the ArrayBuffers in `transfer` (among the args) over to the worker.
function callTransferring(op, transfer, ...args) {
  return new Promise((resolve, reject) => {
    const id = nextId++;
    pending.set(id, { resolve, reject });
    worker.postMessage({ id, op, args }, transfer);
  });
}

// ---------------------------------------------------------------- the view
const canvas = document.getElementById('canvas');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
const scene3 = new THREE.Scene();
scene3.background = new THREE.Color(0x303236);
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
camera.position.set(3, 2.5, 5);
scene3.add(new THREE.HemisphereLight(0xffffff, 0x303030, 0.9));
const sun = new THREE.DirectionalLight(0xffffff, 2.4);
sun.position.set(-3, 5, 4);
scene3.add(sun);
const orbit = new OrbitControls(camera, canvas);
orbit.enableDamping = false;
const gizmo = new TransformControls(camera, canvas);
const gizmoTarget = new THREE.Object3D();
scene3.add(gizmoTarget);
scene3.add(gizmo.getHelper ? gizmo.getHelper() : gizmo);
gizmo.addEventListener('dragging-changed', (e) => {
  orbit.enabled = !e.value;
  if (e.value) beginDrag(selected.handle);
  else endDrag();
});
gizmo.addEventListener('objectChange', () => {
  if (drag) dragTo(gizmoTarget.position.toArray());
});

const meshMaterial = new THREE.MeshStandardMaterial({ color: 0xd8d0c4, flatShading: true, roughness: 0.7, side: THREE.DoubleSide });
const heatMaterial = new THREE.MeshStandardMaterial({ vertexColors: true, flatShading: true, roughness: 0.8, side: THREE.DoubleSide });
const geometry = new THREE.BufferGeometry();
const mesh3 = new THREE.Mesh(geometry, meshMaterial);
// The one mesh is always drawn: no culling, so a drag frame need not recompute its bounds (they
// are recomputed when the drag ends, for picking).
mesh3.frustumCulled = false;
scene3.add(mesh3);
const overlay = new THREE.Group();
scene3.add(overlay);
const handleGroup = new THREE.Group();
scene3.add(handleGroup);
const kGrey = 0x9a9a9a, kOrange = 0xff8c1a;

function resize() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== Math.floor(w * renderer.getPixelRatio()) || canvas.height !== Math.floor(h * renderer.getPixelRatio())) {
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(h, 1);
    camera.updateProjectionMatrix();
  }
}
let renderQueued = false;
function render() {
  resize();
  renderer.render(scene3, camera);
}
function requestRender() {
  if (renderQueued) return;
  renderQueued = true;
  requestAnimationFrame(() => {
    renderQueued = false;
    render();
  });
}
orbit.addEventListener('change', requestRender);
window.addEventListener('resize', requestRender);

// ---------------------------------------------------------------- editor state
const state = {
  mesh: null,       // {name, format, rest, triangles}
  rigText: '{\n  "deformers": []\n}\n',
  rig: { deformers: [] },
  vertices: 0,     // the mesh's vertex count (the positions live in the worker and the GPU buffer)
  controls: [],
  influence: null,
  diagonal: 1,
  center: new THREE.Vector3(),
};
const selected = { stage: -1, handle: null };
const undoStack = [], redoStack = [];
const frames = [];  // {deform_ms, upload_ms} of the last drag frames
const kFramesKept = 120;
let drawing = null;  // {points: [[x,y,z]...]} while drawing a wire
let drag = null;     // {handle, before, inFlight, pending, plane}

const messageEl = document.getElementById('message');
function showMessage(text, isError = false) {
  messageEl.textContent = text;
  messageEl.className = isError ? 'error' : '';
}
function showStatus() {
  const m = state.mesh;
  document.getElementById('status').textContent = m
    ? `${m.name}: ${state.vertices} vertices, ${m.triangles.length / 3} triangles, ${state.rig.deformers.length} stages`
    : '';
}

// The deformed positions (Float64, from the core) into the GPU buffer, converted to float32.
function uploadPositions(p) {
  let attr = geometry.getAttribute('position');
  if (!attr || attr.count * 3 !== p.length) {
    attr = new THREE.BufferAttribute(new Float32Array(p.length), 3);
    attr.setUsage(THREE.DynamicDrawUsage);
    geometry.setAttribute('position', attr);
  }
  attr.array.set(p);
  attr.needsUpdate = true;
  geometry.computeBoundingSphere();
  geometry.computeBoundingBox();
}

function applyHeat() {
  const on = document.getElementById('heat').checked && state.influence;
  if (on) {
    const f = state.influence, c = new Float32Array(f.length * 3);
    for (let i = 0; i < f.length; ++i) {
      // F = 0 grey-blue, F = 1 red, through yellow (a simple heat ramp).
      const t = f[i];
      c[3 * i] = t < 0.5 ? 0.35 + 1.3 * t : 1.0;
      c[3 * i + 1] = t < 0.5 ? 0.4 + 0.8 * t : 1.6 - 1.6 * t + 0.2;
      c[3 * i + 2] = t === 0 ? 0.5 : 0.15 * (1 - t);
    }
    geometry.setAttribute('color', new THREE.BufferAttribute(c, 3));
  }
  mesh3.material = on ? heatMaterial : meshMaterial;
}

function setMesh(m) {
  state.mesh = m;
  geometry.setIndex(new THREE.BufferAttribute(m.triangles, 1));
  geometry.deleteAttribute('position');
  geometry.deleteAttribute('color');
  const box = new THREE.Box3();
  for (let i = 0; i < m.rest.length; i += 3) box.expandByPoint(new THREE.Vector3(m.rest[i], m.rest[i + 1], m.rest[i + 2]));
  state.diagonal = box.isEmpty() ? 1 : box.getSize(new THREE.Vector3()).length() || 1;
  box.getCenter(state.center);
  frameView();
}

function frameView() {
  const d = state.diagonal;
  orbit.target.copy(state.center);
  camera.position.copy(state.center).add(new THREE.Vector3(0.55, 0.45, 1).normalize().multiplyScalar(1.9 * d));
  camera.near = d / 200;
  camera.far = d * 100;
  camera.updateProjectionMatrix();
  orbit.update();
}

// The rig of a result of the core: its canonical text, parsed, and what each stage draws.
function takeRig(r) {
  if (r.rig !== undefined) {
    state.rigText = r.rig;
    state.rig = JSON.parse(r.rig);
  }
  if (r.controls) state.controls = r.controls;
}
// Takes a result of the core (rig text, positions, controls, influence) into the view; the
// stack and properties panels too unless `panels` is false or a drag is under way.
function takeState(r, panels = true) {
  if (r.mesh) setMesh(r.mesh);
  takeRig(r);
  if (r.influence) state.influence = r.influence;
  if (selected.stage >= state.rig.deformers.length) selected.stage = state.rig.deformers.length - 1;
  if (r.positions) {
    state.vertices = r.positions.length / 3;
    uploadPositions(r.positions);
  }
  applyHeat();
  drawOverlay();
  if (panels && !drag) {
    buildStack();
    buildProps();
  }
  showStatus();
  requestRender();
}

// ---------------------------------------------------------------- overlay: R grey, W orange
// The overlay's materials, one per kind, colour and size, kept for the page's life: a material
// made and disposed per frame would make three.js compile its shader program again each frame.
const overlayMaterials = new Map();
function overlayMaterial(Kind, color, size) {
  const key = `${Kind.name} ${color} ${size ?? ''}`;
  if (!overlayMaterials.has(key))
    overlayMaterials.set(key, new Kind({ color, depthTest: false, transparent: true, ...(size === undefined ? {} : { size }) }));
  return overlayMaterials.get(key);
}
function lineOf(xyz, color, closed = false) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(Float32Array.from(xyz), 3));
  const m = overlayMaterial(THREE.LineBasicMaterial, color);
  const line = closed ? new THREE.LineLoop(g, m) : new THREE.Line(g, m);
  line.renderOrder = 2;
  return line;
}
function pointsOf(xyz, color, size) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(Float32Array.from(xyz), 3));
  const p = new THREE.Points(g, overlayMaterial(THREE.PointsMaterial, color, size));
  p.renderOrder = 3;
  return p;
}
// A control net of nu × nv points (i fastest) as its grid lines.
function netOf(xyz, nu, nv, color) {
  const seg = [];
  const at = (i, j) => xyz.slice(3 * (i + nu * j), 3 * (i + nu * j) + 3);
  for (let j = 0; j < nv; ++j) for (let i = 0; i + 1 < nu; ++i) seg.push(...at(i, j), ...at(i + 1, j));
  for (let i = 0; i < nu; ++i) for (let j = 0; j + 1 < nv; ++j) seg.push(...at(i, j), ...at(i, j + 1));
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(Float32Array.from(seg), 3));
  const l = new THREE.LineSegments(g, overlayMaterial(THREE.LineBasicMaterial, color));
  l.renderOrder = 2;
  return l;
}
const kAxes = { x: new THREE.Vector3(1, 0, 0), y: new THREE.Vector3(0, 1, 0), z: new THREE.Vector3(0, 0, 1) };

function drawOverlay() {
  for (const o of overlay.children) o.geometry.dispose();  // each line and point set owns its geometry
  overlay.clear();
  handleGroup.clear();  // the handles share handleGeometry and their two materials
  const d = state.diagonal;
  state.rig.deformers.forEach((stage, s) => {
    if (stage.enabled === false) return;
    const c = state.controls[s];
    if (c) {
      for (const curve of c.curves) {
        overlay.add(lineOf(curve.reference, kGrey));
        overlay.add(lineOf(curve.deformed, kOrange));
      }
      for (const set of c.points) {
        overlay.add(pointsOf(set.reference, kGrey, 0.012 * d));
        overlay.add(pointsOf(set.deformed, kOrange, 0.012 * d));
      }
      for (const surf of c.surfaces) {
        overlay.add(netOf(surf.reference, surf.size[0], surf.size[1], kGrey));
        overlay.add(netOf(surf.deformed, surf.size[0], surf.size[1], kOrange));
      }
      for (const cage of c.lattices) {
        // Edges along i only (a light cage): enough to see it move.
        const [l, m, n] = cage.divisions;
        overlay.add(netOf(cage.reference, l, m * n, kGrey));
        overlay.add(netOf(cage.deformed, l, m * n, kOrange));
      }
    }
    if (stage.axis && ['twist', 'taper', 'bend', 'shear'].includes(stage.type)) {
      // The warp's axis through its origin over its range (the mesh's extent where unbounded).
      const o = new THREE.Vector3(...(stage.origin ?? [0, 0, 0]));
      const a = kAxes[stage.axis];
      const extent = state.center.clone().sub(o).dot(a);
      const lo = stage.range ? stage.range[0] : extent - 0.6 * d, hi = stage.range ? stage.range[1] : extent + 0.6 * d;
      const p0 = o.clone().addScaledVector(a, lo), p1 = o.clone().addScaledVector(a, hi);
      overlay.add(lineOf([...p0.toArray(), ...p1.toArray()], s === selected.stage ? kOrange : kGrey));
      overlay.add(pointsOf([...p0.toArray(), ...p1.toArray()], kOrange, 0.02 * d));
    }
    // Draggable handles of the deformed elements (spheres), from the rig JSON.
    for (const h of handlesOf(stage, s)) {
      const sphere = new THREE.Mesh(handleGeometry, s === selected.stage ? handleSelectedMaterial : handleMaterial);
      sphere.position.set(...h.point);
      sphere.scale.setScalar(0.012 * d);
      sphere.userData.handle = h;
      sphere.renderOrder = 4;
      handleGroup.add(sphere);
    }
  });
  if (drawing) {
    if (drawing.points.length) overlay.add(pointsOf(drawing.points.flat(), 0x44ddff, 0.02 * d));
    if (drawing.points.length > 1) overlay.add(lineOf(drawing.points.flat(), 0x44ddff));
  }
}
const handleGeometry = new THREE.SphereGeometry(1, 12, 8);
const handleMaterial = new THREE.MeshBasicMaterial({ color: kOrange, depthTest: false, transparent: true, opacity: 0.85 });
const handleSelectedMaterial = new THREE.MeshBasicMaterial({ color: 0xffd060, depthTest: false, transparent: true });

// ---------------------------------------------------------------- edits, undo and redo
async function edit(op, ...args) {
  const before = state.rigText;
  try {
    takeState(await call(op, ...args));
  } catch (e) {
    showMessage(e.message, true);
    throw e;
  }
  if (state.rigText !== before) {
    undoStack.push(before);
    redoStack.length = 0;
  }
  showMessage('');
}
async function setRigText(text) {
  return edit('setRig', text);
}
async function setParameter(stage, path, value) {
  return edit('setParameter', stage, path, value);
}
async function undo() {
  if (!undoStack.length) return;
  const text = undoStack.pop();
  redoStack.push(state.rigText);
  takeState(await call('setRig', text));
}
async function redo() {
  if (!redoStack.length) return;
  const text = redoStack.pop();
  undoStack.push(state.rigText);
  takeState(await call('setRig', text));
}
function rigWith(change) {
  const rig = JSON.parse(state.rigText);
  change(rig.deformers);
  return JSON.stringify(rig);
}

// ---------------------------------------------------------------- dragging control points
function beginDrag(handle) {
  drag = { handle, before: state.rigText, inFlight: false, pending: null };
}
// One frame: moves the point through the core; while a frame is in flight only the latest
// position waits (frames are never queued behind each other).
function dragTo(xyz) {
  if (!drag) return;
  drag.pending = xyz;
  if (!drag.inFlight) pump();
}
async function pump() {
  const d = drag;
  if (!d || d.pending === null) return;
  const xyz = d.pending;
  d.pending = null;
  d.inFlight = true;
  const { stage, path } = d.handle;
  try {
    frame(await dragFrame(stage, path, vecText(xyz)));
  } catch (e) {
    showMessage(e.message, true);
  }
  d.inFlight = false;
  if (d.pending !== null) return pump();
  if (d.done) d.done();
}
// One drag frame in the worker: set_parameter + deform + the float32 positions, written into the
// buffer of the frame before (handed back, so no frame allocates megabytes; worker.js dragFrame).
let recycled = null;
function dragFrame(stage, path, value) {
  const buffer = recycled;
  recycled = null;
  return callTransferring('dragFrame', buffer ? [buffer] : [], stage, path, value, buffer);
}
// Shows one drag frame's result: the upload (float32 positions copied into the GPU buffer,
// overlay, one frame drawn) is timed here, the deform (set_parameter + deform through the
// binding + the float32 positions) in the worker. The page keeps no Float64 positions
// (positions() asks the worker), and the mesh's bounds are recomputed after the timing, when the
// move is over. A move outside a drag (moveControlPoint)
// then refreshes the panels, after the timing too: a drag frame does not rebuild them (endDrag
// does, once).
function frame(r) {
  const t0 = performance.now();
  takeRig(r);
  const attr = geometry.getAttribute('position');
  attr.array.set(r.positions32);
  attr.needsUpdate = true;
  recycled = r.positions32.buffer;
  drawOverlay();
  render();
  frames.push({ deform_ms: r.deform_ms, upload_ms: performance.now() - t0 });
  if (frames.length > kFramesKept) frames.shift();
  if (!drag) afterMove();
}
// What a move leaves to do once it is over: bounds for picking, the panels.
function afterMove() {
  geometry.computeBoundingSphere();
  geometry.computeBoundingBox();
  buildStack();
  buildProps();
  showStatus();
}
function endDrag() {
  const d = drag;
  if (!d) return Promise.resolve();
  return new Promise((resolve) => {
    const finish = () => {
      drag = null;
      if (state.rigText !== d.before) {
        undoStack.push(d.before);
        redoStack.length = 0;
      }
      afterMove();
      resolve();
    };
    if (d.inFlight || d.pending !== null) {
      d.done = finish;
      if (!d.inFlight) pump();
    } else finish();
  });
}
const vecText = (v) => `[${v.map((x) => String(x)).join(', ')}]`;

// ---------------------------------------------------------------- pointer: draw, pick, drag
const raycaster = new THREE.Raycaster();
function ndc(event) {
  const r = canvas.getBoundingClientRect();
  return new THREE.Vector2(((event.clientX - r.left) / r.width) * 2 - 1, -((event.clientY - r.top) / r.height) * 2 + 1);
}
let viewDrag = null;  // {plane, offset} while a handle is dragged in the view plane
canvas.addEventListener('pointerdown', (event) => {
  if (event.button !== 0 || gizmo.axis) return;
  raycaster.setFromCamera(ndc(event), camera);
  if (drawing) {
    const hit = raycaster.intersectObject(mesh3, false)[0];
    if (hit) {
      drawing.points.push(hit.point.toArray());
      drawOverlay();
      requestRender();
    }
    return;
  }
  const hit = raycaster.intersectObjects(handleGroup.children, false)[0];
  if (!hit) return;
  const h = hit.object.userData.handle;
  select(h.stage, h);
  const normal = camera.getWorldDirection(new THREE.Vector3());
  const at = new THREE.Vector3(...h.point);
  viewDrag = { plane: new THREE.Plane().setFromNormalAndCoplanarPoint(normal, at), offset: at.clone().sub(hit.point) };
  orbit.enabled = false;
  canvas.setPointerCapture(event.pointerId);
  beginDrag(h);
});
canvas.addEventListener('pointermove', (event) => {
  if (!viewDrag) return;
  raycaster.setFromCamera(ndc(event), camera);
  const p = raycaster.ray.intersectPlane(viewDrag.plane, new THREE.Vector3());
  if (p) {
    p.add(viewDrag.offset);
    dragTo(p.toArray());
  }
});
canvas.addEventListener('pointerup', (event) => {
  if (!viewDrag) return;
  viewDrag = null;
  orbit.enabled = true;
  canvas.releasePointerCapture(event.pointerId);
  endDrag().then(() => attachGizmo());
});

function startDrawing() {
  if (!state.mesh) return showMessage('load a mesh first', true);
  drawing = { points: [] };
  document.getElementById('draw').classList.add('active');
  document.getElementById('hint').textContent = 'Drawing a wire: click on the surface, Enter to finish, Esc to cancel';
  gizmo.detach();
}
function stopDrawing() {
  drawing = null;
  document.getElementById('draw').classList.remove('active');
  document.getElementById('hint').textContent = '';
  drawOverlay();
  requestRender();
}
async function finishDrawing() {
  const points = drawing?.points ?? [];
  const type = document.getElementById('curve-type').value;
  stopDrawing();
  if (points.length < 2) return showMessage('a wire needs at least two points', true);
  const radius = Number((0.15 * state.diagonal).toPrecision(3));
  const sel = state.rig.deformers[selected.stage];
  const text = rigWith((stages) => {
    if (sel && sel.type === 'wires') stages[selected.stage].wires.push(newWire(type, points, radius));
    else stages.push(newWireStage(type, points, radius));
  });
  const target = sel && sel.type === 'wires' ? selected.stage : state.rig.deformers.length;
  await setRigText(text);
  select(target, null);
}

// ---------------------------------------------------------------- selection and panels
function select(stage, handle) {
  selected.stage = stage;
  selected.handle = handle;
  buildStack();
  buildProps();
  drawOverlay();
  attachGizmo();
  requestRender();
}
function attachGizmo() {
  const h = selected.handle;
  if (!h) return gizmo.detach();
  const fresh = handlesOf(state.rig.deformers[h.stage] ?? {}, h.stage).find((x) => x.path === h.path);
  if (!fresh) return gizmo.detach();
  selected.handle = fresh;
  gizmoTarget.position.set(...fresh.point);
  gizmo.attach(gizmoTarget);
  gizmo.setSize(0.7);
  requestRender();
}

function buildStack() {
  const list = document.getElementById('stack');
  list.replaceChildren();
  state.rig.deformers.forEach((stage, s) => {
    const li = document.createElement('li');
    li.className = (s === selected.stage ? 'selected ' : '') + (stage.enabled === false ? 'muted' : '');
    li.dataset.stage = s;
    const mute = document.createElement('input');
    mute.type = 'checkbox';
    mute.checked = stage.enabled !== false;
    mute.title = 'enabled (M)';
    mute.className = 'stage-enabled';
    mute.onchange = () => setParameter(s, 'enabled', mute.checked ? 'true' : 'false');
    const name = document.createElement('input');
    name.className = 'stage-name';
    name.value = stage.name ?? '';
    name.placeholder = stage.type;
    name.title = `${stage.type}: rename (Enter)`;
    name.onfocus = () => selected.stage !== s && select(s, null);
    name.onchange = () => setRigText(rigWith((st) => {
      if (name.value) st[s].name = name.value;
      else delete st[s].name;
    })).catch(() => { name.value = stage.name ?? ''; });
    const type = document.createElement('span');
    type.textContent = stage.type;
    type.style.color = '#888';
    const button = (label, title, fn) => {
      const b = document.createElement('button');
      b.textContent = label;
      b.title = title;
      b.onclick = (e) => { e.stopPropagation(); fn(); };
      return b;
    };
    li.append(mute, name, type,
      button('↑', 'move up', () => move(s, -1)),
      button('↓', 'move down', () => move(s, +1)),
      button('×', 'remove (Delete)', () => removeStage(s)));
    // The row selects its stage; its own controls (mute, name, buttons) act without rebuilding
    // the list under the click.
    li.onclick = (e) => { if (!(e.target instanceof HTMLInputElement)) select(s, null); };
    list.append(li);
  });
}
async function move(s, by) {
  const t = s + by;
  if (t < 0 || t >= state.rig.deformers.length) return;
  await setRigText(rigWith((st) => { [st[s], st[t]] = [st[t], st[s]]; }));
  select(t, null);
}
async function removeStage(s) {
  await setRigText(rigWith((st) => st.splice(s, 1)));
  select(Math.min(s, state.rig.deformers.length - 1), null);
}
async function addStage(type) {
  if (type === 'wires') return startDrawing();
  const box = geometry.boundingBox ?? new THREE.Box3(new THREE.Vector3(-1, -1, -1), new THREE.Vector3(1, 1, 1));
  await setRigText(rigWith((st) => st.push(stageTemplate(type, box.min.toArray(), box.max.toArray()))));
  select(state.rig.deformers.length - 1, null);
}
function buildProps() {
  const el = document.getElementById('props');
  const stage = state.rig.deformers[selected.stage];
  if (!stage) {
    el.textContent = state.mesh ? 'Select a stage, add one from the menu or draw a wire (W).' : 'Load a mesh or pick a demo object.';
    return;
  }
  el.replaceChildren(buildProperties(stage, {
    diagonal: state.diagonal,
    set: (path, value) => setParameter(selected.stage, path, value).catch(() => buildProps()),
    replace: (newStage) => setRigText(rigWith((st) => { st[selected.stage] = newStage; })).catch(() => buildProps()),
  }));
}

// ---------------------------------------------------------------- loading and saving
async function loadFile(file) {
  const bytes = new Uint8Array(await file.arrayBuffer());
  if (file.name.toLowerCase().endsWith('.json')) {
    try {
      await setRigText(new TextDecoder().decode(bytes));
      select(-1, null);
      showMessage(`${file.name}: rig loaded`);
    } catch { /* message shown */ }
  } else {
    await loadMesh(file.name, bytes).catch(() => {});
  }
}
async function loadMesh(name, bytes) {
  try {
    const copy = bytes instanceof Uint8Array ? bytes.slice() : new Uint8Array(bytes);
    takeState(await call('loadMesh', name, copy.buffer));
    showMessage(`${name}: ${state.vertices} vertices`);
  } catch (e) {
    showMessage(e.message, true);
    throw e;
  }
}
async function loadDemo(name) {
  takeState(await call('demo', name));
  showMessage(`${name}: ${state.vertices} vertices`);
}
function download(name, data, type) {
  const url = URL.createObjectURL(new Blob([data], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}
async function exportMesh() {
  const r = await call('exportMesh');
  return r;
}
async function saveMesh() {
  try {
    const r = await exportMesh();
    const stem = r.name.replace(/\.[^.]*$/, '');
    download(`${stem}_deformed.${r.format}`, r.bytes, 'application/octet-stream');
  } catch (e) {
    showMessage(e.message, true);
  }
}
function savePng() {
  render();
  canvas.toBlob((blob) => download('warpkit_view.png', blob, 'image/png'));
}

document.getElementById('file').onchange = async (e) => {
  for (const f of e.target.files) await loadFile(f);
  e.target.value = '';
};
document.body.addEventListener('dragover', (e) => e.preventDefault());
document.body.addEventListener('drop', async (e) => {
  e.preventDefault();
  for (const f of e.dataTransfer.files) await loadFile(f);
});
document.getElementById('demo').onchange = (e) => {
  if (e.target.value) loadDemo(e.target.value);
  e.target.value = '';
};
document.getElementById('add').onchange = (e) => {
  if (e.target.value) addStage(e.target.value).catch(() => {});
  e.target.value = '';
};
document.getElementById('draw').onclick = () => (drawing ? finishDrawing() : startDrawing());
document.getElementById('heat').onchange = () => { applyHeat(); requestRender(); };
document.getElementById('undo').onclick = undo;
document.getElementById('redo').onclick = redo;
document.getElementById('save-rig').onclick = () => download('rig.json', state.rigText, 'application/json');
document.getElementById('export-mesh').onclick = saveMesh;
document.getElementById('save-png').onclick = savePng;
const help = document.getElementById('help');
document.getElementById('help-button').onclick = () => { help.hidden = !help.hidden; };

window.addEventListener('keydown', (e) => {
  const typing = e.target instanceof HTMLInputElement || e.target instanceof HTMLSelectElement;
  const ctrl = e.ctrlKey || e.metaKey;
  if (ctrl && e.key.toLowerCase() === 'z') {
    e.preventDefault();
    return e.shiftKey ? redo() : undo();
  }
  if (ctrl && e.key.toLowerCase() === 'y') { e.preventDefault(); return redo(); }
  if (ctrl && e.key.toLowerCase() === 's') { e.preventDefault(); return download('rig.json', state.rigText, 'application/json'); }
  if (ctrl && e.key.toLowerCase() === 'e') { e.preventDefault(); return saveMesh(); }
  if (typing || ctrl) return;
  if (drawing && e.key === 'Enter') return finishDrawing();
  if (e.key === 'Escape') {
    if (drawing) return stopDrawing();
    help.hidden = true;
    return select(selected.stage, null);
  }
  if (e.key === '?') help.hidden = !help.hidden;
  else if (e.key === 'w' || e.key === 'W') startDrawing();
  else if (e.key === 'h' || e.key === 'H') {
    const box = document.getElementById('heat');
    box.checked = !box.checked;
    applyHeat();
    requestRender();
  } else if (e.key === 'f' || e.key === 'F') { frameView(); requestRender(); }
  else if (e.key === 'p' || e.key === 'P') savePng();
  else if (e.key === 'g' || e.key === 'G') attachGizmo();
  else if (e.key === 'r' || e.key === 'R') { gizmo.detach(); requestRender(); }
  else if ((e.key === 'Delete' || e.key === 'Backspace') && selected.stage >= 0) removeStage(selected.stage);
  else if ((e.key === 'm' || e.key === 'M') && selected.stage >= 0) {
    const st = state.rig.deformers[selected.stage];
    setParameter(selected.stage, 'enabled', st.enabled === false ? 'true' : 'false');
  }
});

// ---------------------------------------------------------------- the test interface
// docs/editor.md, "Test interface": these names are the contract.
window.warpkit = {
  loadMesh,
  setRig: (jsonText) => setRigText(jsonText),
  getRig: async () => (await call('getRig')).rig,
  positions: async () => (await call('positions')).positions,
  moveControlPoint: async (stage, wire, index, xyz) => {
    const st = state.rig.deformers[stage];
    if (!st) throw new Error(`no stage ${stage}`);
    const before = state.rigText;
    try {
      frame(await dragFrame(stage, controlPointPath(st, wire, index), vecText(xyz)));
    } catch (e) {
      showMessage(e.message, true);
      throw e;
    }
    if (state.rigText !== before) {
      undoStack.push(before);
      redoStack.length = 0;
    }
  },
  exportMesh: async () => (await exportMesh()).bytes,
  frameTimes: () => frames.map((f) => ({ ...f })),
  // Beyond the contract, for the tests and the benchmark:
  loadDemo,
  benchDeform: async (repeat) => (await call('benchDeform', repeat)).deform_ms,
  undo,
  redo,
  ready: null,
  handleScreenPosition: (stage, path) => {
    const h = handlesOf(state.rig.deformers[stage] ?? {}, stage).find((x) => x.path === path);
    if (!h) return null;
    const v = new THREE.Vector3(...h.point).project(camera);
    const r = canvas.getBoundingClientRect();
    return [r.left + (v.x + 1) / 2 * r.width, r.top + (1 - v.y) / 2 * r.height];
  },
  message: () => messageEl.textContent,
};

// The default scene: the demo sphere, no rig.
window.warpkit.ready = loadDemo('sphere').then(() => {
  buildProps();
  render();
});
