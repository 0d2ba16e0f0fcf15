// The WebAssembly core against the native CLI (docs/editor.md, "What is checked"): the same
// mesh and rig through Scene (web/core/warpkit_core.cpp) and through `warpkit deform`.
//  - A rig without sine, cosine or arctangent (taper, wires and points with rotation 0, a muted
//    shear): positions() must equal the CLI's vertices bit for bit, and the exported file the
//    CLI's line for line, its normals (through the Jacobians) within kNormalTolerance.
//  - A rig with them (twist, bend, wires turning): every coordinate within 1e-12 of the bounding
//    box diagonal (Emscripten links musl's libm, whose last bits differ from glibc's).
// Run: node --test web/tests/core_vs_cli.test.mjs (WARPKIT_CLI and WARPKIT_CORE override the default paths).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '../..');
const cli = process.env.WARPKIT_CLI ?? path.join(root, 'build/release/apps/warpkit/warpkit');
const corePath = process.env.WARPKIT_CORE ?? path.join(root, 'build/wasm/web/core/warpkit_core.mjs');

// Relative to the bounding-box diagonal: the bound for results through musl's libm.
const kTrigTolerance = 1e-12;
// Unit normals, transformed by the rig's Jacobians: Eigen's 3×3 products reduce in another order
// without SSE2 (docs/editor.md, "Reduction order"), so normals may differ in the last bits.
const kNormalTolerance = 1e-12;

// The exported OBJ against the CLI's: every line equal except `vn` lines, equal within
// kNormalTolerance per component.
function expectSameObj(exported, cliBytes) {
  const a = exported.toString().split('\n'), b = cliBytes.toString().split('\n');
  assert.equal(a.length, b.length);
  for (let i = 0; i < a.length; ++i) {
    if (a[i] === b[i]) continue;
    assert.ok(a[i].startsWith('vn ') && b[i].startsWith('vn '), `line ${i + 1}: "${a[i]}", warpkit deform: "${b[i]}"`);
    const x = a[i].split(/\s+/).slice(1).map(Number), y = b[i].split(/\s+/).slice(1).map(Number);
    for (let k = 0; k < 3; ++k)
      assert.ok(Math.abs(x[k] - y[k]) <= kNormalTolerance, `line ${i + 1}: "${a[i]}", warpkit deform: "${b[i]}"`);
  }
}

const { default: createWarpkitCore } = await import(corePath);
// Built for the web and workers only: Node hands it the .wasm bytes.
const core = await createWarpkitCore({ wasmBinary: fs.readFileSync(corePath.replace(/\.mjs$/, '.wasm')) });
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'warpkit-core-'));

function ok(message) {
  assert.equal(message, '', message);
}

function objVertices(text) {
  const v = [];
  for (const line of text.split('\n'))
    if (line.startsWith('v ')) v.push(...line.trim().split(/\s+/).slice(1, 4).map(Number));
  return Float64Array.from(v);
}

function diagonal(p) {
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < p.length; ++i) {
    lo[i % 3] = Math.min(lo[i % 3], p[i]);
    hi[i % 3] = Math.max(hi[i % 3], p[i]);
  }
  return Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
}

// The editor's scene and the CLI's output for `demo` deformed by the rig file `rig`.
function both(demo, rig) {
  const scene = new core.Scene();
  ok(scene.demoMesh(demo));
  const input = path.join(tmp, `${demo}.obj`);
  fs.writeFileSync(input, scene.bytes().slice());
  ok(scene.loadMesh(`${demo}.obj`, fs.readFileSync(input)));
  const rigText = fs.readFileSync(path.join(here, 'rigs', rig), 'utf8');
  ok(scene.setRig(rigText));
  const output = path.join(tmp, `${demo}_${rig}.obj`);
  execFileSync(cli, ['deform', path.join(here, 'rigs', rig), input, output]);
  ok(scene.exportMesh());
  const exported = Buffer.from(scene.bytes().slice());
  const positions = scene.positions().slice();
  scene.delete();
  return { exported, positions, cliBytes: fs.readFileSync(output) };
}

for (const demo of ['sphere', 'bar', 'plate']) {
  test(`${demo}: no trigonometry, bit for bit with warpkit deform`, () => {
    const { exported, positions, cliBytes } = both(demo, 'no_trig.json');
    const expected = objVertices(cliBytes.toString());
    assert.equal(positions.length, expected.length);
    for (let i = 0; i < positions.length; ++i)
      if (!Object.is(positions[i], expected[i]))
        assert.fail(`positions()[${i}] = ${positions[i]}, warpkit deform: ${expected[i]}`);
    expectSameObj(exported, cliBytes);
  });

  test(`${demo}: with trigonometry, within 1e-12 of the diagonal`, () => {
    const { positions, cliBytes } = both(demo, 'trig.json');
    const expected = objVertices(cliBytes.toString());
    assert.equal(positions.length, expected.length);
    const bound = kTrigTolerance * diagonal(expected);
    let moved = 0;
    for (let i = 0; i < positions.length; ++i) {
      const d = Math.abs(positions[i] - expected[i]);
      if (!(d <= bound)) assert.fail(`positions()[${i}] = ${positions[i]}, warpkit deform: ${expected[i]}`);
      if (d > 0) ++moved;
    }
    console.log(`${demo}: ${moved} of ${positions.length} coordinates differ in the last bits`);
  });
}

test('a malformed mesh and a bad rig give the one-line message and keep the scene', () => {
  const scene = new core.Scene();
  ok(scene.demoMesh('bar'));
  ok(scene.loadMesh('bar.obj', scene.bytes().slice()));
  ok(scene.setRig(fs.readFileSync(path.join(here, 'rigs', 'no_trig.json'), 'utf8')));
  const before = scene.positions().slice();
  const rig = scene.rigText();
  const cliMessage = (file, args) => {
    try {
      execFileSync(cli, args, { stdio: 'pipe' });
    } catch (e) {
      return e.stderr.toString().trim();
    }
    assert.fail(`warpkit ${args.join(' ')} accepted ${file}`);
  };
  const badMesh = path.join(tmp, 'bad.obj');
  fs.writeFileSync(badMesh, 'v 0 0 0\nv 1 0 zero\nf 1 2 1\n');
  const meshMessage = scene.loadMesh('bad.obj', fs.readFileSync(badMesh));
  assert.match(meshMessage, /^bad\.obj:2: /);
  assert.ok(cliMessage(badMesh, ['info', badMesh]).includes(meshMessage), meshMessage);
  const badRig = path.join(tmp, 'rig.json');
  fs.writeFileSync(badRig, '{"deformers": [{"type": "twist", "axis": "z", "rate": "fast"}]}');
  const rigMessage = scene.setRig(fs.readFileSync(badRig, 'utf8'));
  assert.equal(rigMessage, 'rig.json: deformers[0].rate: expected a number, got "fast"');
  assert.ok(cliMessage(badRig, ['rig', 'check', badRig]).includes(rigMessage), rigMessage);
  assert.deepEqual(scene.positions().slice(), before);
  assert.equal(scene.rigText(), rig);
  scene.delete();
});
