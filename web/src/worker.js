// The editor's Web Worker: owns the WebAssembly core's Scene (web/core/warpkit_core.cpp) and
// answers the page's requests {id, op, args} with {id, ...result} or {id, error}. Every result
// carries copies (transferred, not shared) of what the view needs after the call.
import createWarpkitCore from './warpkit_core.mjs';

let scene;
const ready = createWarpkitCore().then((core) => {
  scene = new core.Scene();
});

const copy = (view) => view.slice();

// The rig's state after an edit: canonical text, deformed positions, what each stage draws.
function rigState(withInfluence) {
  const controls = [];
  for (let s = 0; s < scene.stageCount(); ++s) controls.push(scene.controls(s, 64));
  const state = { rig: scene.rigText(), positions: copy(scene.positions()), controls };
  if (withInfluence) state.influence = copy(scene.influence());
  return state;
}

function check(message) {
  if (message) throw new Error(message);
}

function loadMesh(name, bytes) {
  check(scene.loadMesh(name, new Uint8Array(bytes)));
  return { mesh: { name, format: scene.format(), rest: copy(scene.rest()), triangles: copy(scene.triangles()) },
           ...rigState(true) };
}

const ops = {
  loadMesh,
  demo(name) {
    check(scene.demoMesh(name));
    return loadMesh(`${name}.obj`, copy(scene.bytes()));
  },
  setRig(text) {
    check(scene.setRig(text));
    return rigState(true);
  },
  setParameter(stage, path, value) {
    check(scene.setParameter(stage, path, value));
    return rigState(false);
  },
  // One drag frame: set_parameter + deform through the binding + the float32 positions for the
  // GPU buffer, timed here (deform_ms). The positions go into `recycled`, the buffer of the frame
  // before that the page sent back, so that a frame allocates no megabytes: a fresh buffer's
  // pages fault in on first touch, and on these VMs that cost more than the deform (docs/editor.md,
  // "Frame time"). The Float64 positions stay here until positions() asks for them.
  dragFrame(stage, path, value, recycled) {
    const t0 = performance.now();
    check(scene.setParameter(stage, path, value));
    const view = scene.positions32();
    const out = recycled && recycled.byteLength === view.byteLength ? new Float32Array(recycled) : new Float32Array(view.length);
    out.set(view);
    const deform_ms = performance.now() - t0;
    const controls = [];
    for (let s = 0; s < scene.stageCount(); ++s) controls.push(scene.controls(s, 64));
    return { rig: scene.rigText(), positions32: out, controls, deform_ms };
  },
  positions() {
    return { positions: copy(scene.positions()) };
  },
  exportMesh() {
    check(scene.exportMesh());
    return { bytes: copy(scene.bytes()), name: scene.sourceName(), format: scene.format() };
  },
  benchDeform(repeat) {
    return { deform_ms: scene.benchDeform(repeat) };
  },
  getRig() {
    return { rig: scene.rigText() };
  },
};

self.onmessage = async (event) => {
  const { id, op, args } = event.data;
  try {
    await ready;
    const result = ops[op](...args);
    const transfer = [];
    for (const v of [result.positions, result.positions32, result.influence, result.bytes, result.mesh?.rest, result.mesh?.triangles])
      if (v) transfer.push(v.buffer);
    self.postMessage({ id, ...result }, transfer);
  } catch (e) {
    self.postMessage({ id, error: e.message ?? String(e) });
  }
};
