// The editor in Debian's chromium (docs/editor.md, "Tests"), checked against `warpkit deform`:
// the page's positions() must be the CLI's vertices bit for bit for a rig without sine, cosine
// or arctangent, and within kTrigTolerance of the bounding-box diagonal for one with them
// (Emscripten's musl libm against glibc's). Screenshots go to build/editor-screenshots.
import { test, expect } from '@playwright/test';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '../../..');
const cli = process.env.WARPKIT_CLI ?? path.join(root, 'build/release/apps/warpkit/warpkit');
const shots = path.join(root, 'build/editor-screenshots');
fs.mkdirSync(shots, { recursive: true });
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'warpkit-editor-'));
const rigFile = (name) => fs.readFileSync(path.join(here, '../rigs', name), 'utf8');

// Relative to the bounding-box diagonal: the bound where trigonometry is involved.
const kTrigTolerance = 1e-12;

// Vertices of an OBJ or OFF file written by warpkit (text formats), N×3.
function vertices(file) {
  const text = fs.readFileSync(file, 'utf8');
  if (file.endsWith('.obj')) {
    const v = [];
    for (const line of text.split('\n')) if (line.startsWith('v ')) v.push(...line.trim().split(/\s+/).slice(1, 4).map(Number));
    return v;
  }
  const lines = text.split('\n').filter((l) => l.trim() && !l.startsWith('#'));
  let at = lines[0].trim() === 'OFF' ? 1 : 0;
  const n = Number(lines[at].trim().split(/\s+/)[0]);
  const v = [];
  for (let i = 0; i < n; ++i) v.push(...lines[at + 1 + i].trim().split(/\s+/).slice(0, 3).map(Number));
  return v;
}

// `warpkit deform` of `mesh` by the rig text `rig` (written to a file first): its vertices.
function cliDeform(rig, mesh) {
  const rigPath = path.join(tmp, `rig_${Date.now()}.json`);
  fs.writeFileSync(rigPath, rig);
  const out = path.join(tmp, `out_${Date.now()}${path.extname(mesh)}`);
  execFileSync(cli, ['deform', rigPath, mesh, out]);
  return vertices(out);
}

function diagonal(p) {
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  p.forEach((x, i) => { lo[i % 3] = Math.min(lo[i % 3], x); hi[i % 3] = Math.max(hi[i % 3], x); });
  return Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
}

function expectBitForBit(actual, expected) {
  expect(actual.length).toBe(expected.length);
  for (let i = 0; i < actual.length; ++i)
    if (!Object.is(actual[i], expected[i])) throw new Error(`positions()[${i}] = ${actual[i]}, warpkit deform: ${expected[i]}`);
}

function expectWithinTrig(actual, expected) {
  expect(actual.length).toBe(expected.length);
  const bound = kTrigTolerance * diagonal(expected);
  for (let i = 0; i < actual.length; ++i)
    if (!(Math.abs(actual[i] - expected[i]) <= bound)) throw new Error(`positions()[${i}] = ${actual[i]}, warpkit deform: ${expected[i]}`);
}

// Bytes cross from the page as base64 (a large Array through page.evaluate is slow).
async function exported(page) {
  return Buffer.from(await page.evaluate(async () => {
    const b = await window.warpkit.exportMesh();
    let s = '';
    for (let i = 0; i < b.length; i += 0x8000) s += String.fromCharCode(...b.subarray(i, i + 0x8000));
    return btoa(s);
  }), 'base64');
}
const positions = (page) => page.evaluate(async () => Array.from(await window.warpkit.positions()));
const getRig = (page) => page.evaluate(() => window.warpkit.getRig());

async function open(page) {
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto('/');
  await page.evaluate(() => window.warpkit.ready);
  return errors;
}

// The demo object the page shows, written where the CLI can read it (exportMesh of an empty
// rig is the mesh as loaded).
async function currentMeshFile(page, name) {
  const file = path.join(tmp, name);
  fs.writeFileSync(file, await exported(page));
  return file;
}

test('the default scene shows the mesh (screenshot not blank)', async ({ page }) => {
  const errors = await open(page);
  const file = path.join(shots, 'editor_default.png');
  await page.locator('#canvas').screenshot({ path: file });
  // Count pixels far from the background colour: the sphere covers a good part of the view.
  const counts = await page.evaluate(() => {
    const c = document.getElementById('canvas');
    const g = document.createElement('canvas');
    g.width = c.width; g.height = c.height;
    const x = g.getContext('2d');
    x.drawImage(c, 0, 0);
    const d = x.getImageData(0, 0, g.width, g.height).data;
    let mesh = 0;
    const levels = new Set();
    for (let i = 0; i < d.length; i += 4) {
      if (Math.abs(d[i] - 0x30) + Math.abs(d[i + 1] - 0x32) + Math.abs(d[i + 2] - 0x36) > 40) ++mesh;
      levels.add(d[i] >> 3);
    }
    return { mesh, total: d.length / 4, levels: levels.size };
  });
  expect(counts.mesh / counts.total).toBeGreaterThan(0.05);  // the sphere, not an empty canvas
  expect(counts.levels).toBeGreaterThan(4);                  // shaded, not one flat colour
  expect(errors).toEqual([]);
});

test('loadMesh + setRig reproduce warpkit deform (bit for bit without trigonometry)', async ({ page }) => {
  await open(page);
  const mesh = path.join(root, 'tests/data/elephant.off');
  await page.evaluate(async (bytes) => window.warpkit.loadMesh('elephant.off', new Uint8Array(bytes)),
    Array.from(fs.readFileSync(mesh)));
  // The rigs are written for a unit-sized object; the elephant is about that size.
  for (const [name, check] of [['no_trig.json', expectBitForBit], ['trig.json', expectWithinTrig]]) {
    const rig = rigFile(name);
    await page.evaluate((text) => window.warpkit.setRig(text), rig);
    const canonical = await getRig(page);
    const ours = await positions(page);
    check(ours, cliDeform(rig, mesh));
    check(ours, cliDeform(canonical, mesh));  // the canonical writer's text deforms the same
  }
  // And the exported file is the CLI's, byte for byte, for the rig without trigonometry.
  const rig = rigFile('no_trig.json');
  await page.evaluate((text) => window.warpkit.setRig(text), rig);
  const bytes = await exported(page);
  const rigPath = path.join(tmp, 'no_trig.json');
  fs.writeFileSync(rigPath, rig);
  const out = path.join(tmp, 'elephant_cli.off');
  execFileSync(cli, ['deform', rigPath, mesh, out]);
  expect(bytes.equals(fs.readFileSync(out))).toBe(true);
});

test('draw a wire by clicking, drag a control point, undo/redo, save and reload', async ({ page }) => {
  const errors = await open(page);
  const meshFile = await currentMeshFile(page, 'sphere.obj');
  const rest = await positions(page);
  const box = await page.locator('#canvas').boundingBox();
  const cx = box.x + box.width / 2, cy = box.y + box.height / 2;

  // Draw: W, three clicks across the sphere's front, Enter.
  await page.keyboard.press('w');
  for (const dx of [-90, 0, 90]) await page.mouse.click(cx + dx, cy + 20);
  await page.keyboard.press('Enter');
  await expect.poll(async () => JSON.parse(await getRig(page)).deformers.length).toBe(1);
  const drawn = JSON.parse(await getRig(page)).deformers[0];
  expect(drawn.type).toBe('wires');
  expect(drawn.wires[0].reference.points.length).toBe(3);
  expect(await positions(page)).toEqual(rest);  // W = R: nothing moves yet
  const beforeDrag = await getRig(page);

  // Drag the middle deformed control point 120 px up with real mouse events.
  const at = await page.evaluate(() => window.warpkit.handleScreenPosition(0, 'wires[0].deformed.points[1]'));
  await page.mouse.move(at[0], at[1]);
  await page.mouse.down();
  for (let k = 1; k <= 12; ++k) await page.mouse.move(at[0], at[1] - 10 * k);
  await page.mouse.up();
  await expect.poll(async () => (await getRig(page)) !== beforeDrag).toBe(true);
  await page.waitForFunction(() => window.warpkit.frameTimes().length > 0);
  const dragged = await positions(page);
  const afterDrag = await getRig(page);
  expect(dragged).not.toEqual(rest);
  const moved = JSON.parse(afterDrag).deformers[0].wires[0].deformed.points[1];
  expect(moved[1]).toBeGreaterThan(drawn.wires[0].deformed.points[1][1]);  // up on screen: +y
  // The wire turns its neighbourhood (rotation 1: atan2), so the trigonometric bound applies.
  expectWithinTrig(dragged, cliDeform(afterDrag, meshFile));
  await page.keyboard.press('Escape');  // the gizmo off, for the picture
  await page.keyboard.press('h');       // the influence heat map on
  await page.screenshot({ path: path.join(shots, 'editor_wire.png') });
  await page.keyboard.press('h');

  // Undo / redo with the keyboard.
  await page.keyboard.press('Control+z');
  await expect.poll(() => getRig(page)).toBe(beforeDrag);
  expect(await positions(page)).toEqual(rest);
  await page.keyboard.press('Control+Shift+z');
  await expect.poll(() => getRig(page)).toBe(afterDrag);
  expect(await positions(page)).toEqual(dragged);

  // Save the rig (a download), clear it, load the saved file through the file button.
  const download = page.waitForEvent('download');
  await page.click('#save-rig');
  const saved = path.join(tmp, 'saved_rig.json');
  await (await download).saveAs(saved);
  expect(fs.readFileSync(saved, 'utf8')).toBe(afterDrag);
  await page.evaluate(() => window.warpkit.setRig('{"deformers": []}'));
  expect(await positions(page)).toEqual(rest);
  await page.setInputFiles('#file', saved);
  await expect.poll(() => getRig(page)).toBe(afterDrag);
  expect(await positions(page)).toEqual(dragged);
  expect(errors).toEqual([]);
});

test('a malformed file shows the core message and leaves the scene', async ({ page }) => {
  await open(page);
  await page.evaluate((text) => window.warpkit.setRig(text), rigFile('no_trig.json'));
  const rig = await getRig(page);
  const before = await positions(page);
  const bad = path.join(tmp, 'bad.obj');
  fs.writeFileSync(bad, 'v 0 0 0\nv 1 0 zero\nv 0 1 0\nf 1 2 3\n');
  let cliMessage = '';
  try {
    execFileSync(cli, ['info', bad], { stdio: 'pipe' });
  } catch (e) {
    cliMessage = e.stderr.toString();
  }
  await page.setInputFiles('#file', bad);
  await expect(page.locator('#message')).toHaveClass(/error/);
  const shown = await page.locator('#message').textContent();
  expect(shown).toMatch(/^bad\.obj:2: /);
  expect(cliMessage).toContain(shown);
  expect(await getRig(page)).toBe(rig);
  expect(await positions(page)).toEqual(before);

  const badRig = path.join(tmp, 'rig.json');
  fs.writeFileSync(badRig, '{"deformers": [{"type": "twist", "axis": "z", "rate": "fast"}]}');
  await page.setInputFiles('#file', badRig);
  await expect(page.locator('#message')).toHaveText('rig.json: deformers[0].rate: expected a number, got "fast"');
  expect(await getRig(page)).toBe(rig);
  expect(await positions(page)).toEqual(before);
});

test('muting a stage writes "enabled": false and the CLI reproduces it; moveControlPoint', async ({ page }) => {
  await open(page);
  const meshFile = await currentMeshFile(page, 'sphere.obj');
  await page.evaluate((text) => window.warpkit.setRig(text), rigFile('no_trig.json'));
  await page.locator('#stack li').nth(1).locator('.stage-enabled').uncheck();
  await expect.poll(async () => JSON.parse(await getRig(page)).deformers[1].enabled).toBe(false);
  const muted = await getRig(page);
  expectBitForBit(await positions(page), cliDeform(muted, meshFile));
  await page.evaluate(() => window.warpkit.moveControlPoint(3, 0, 0, [1.4, 0.3, 0.1]));
  const rig = JSON.parse(await getRig(page));
  expect(rig.deformers[3].deformed[0]).toEqual([1.4, 0.3, 0.1]);
  expectBitForBit(await positions(page), cliDeform(await getRig(page), meshFile));
  await page.check('#heat');
  await page.locator('#view').screenshot({ path: path.join(shots, 'editor_heat.png') });
});
