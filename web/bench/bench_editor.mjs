// `make bench-editor` (docs/performance.md, "Editor"): in headless chromium (SwiftShader WebGL),
// a 100,000-vertex UV sphere and a rig of 4 wires; 60 drag frames through
// window.warpkit.moveControlPoint, each = set_parameter + deform through the binding in the
// worker (deform_ms) + positions into the GPU buffer, overlay and renderer.render issued
// (upload_ms; SwiftShader rasterises it afterwards in the GPU process); then the
// WebAssembly deform alone (Scene.benchDeform, median of 15) beside the native
// `warpkit bench --threads 1` deform_ms of the same rig and mesh. move_period_ms: the wall time
// of the 60 moveControlPoint calls over 60 (each awaited, so it holds everything serial in a
// move: the messages, the panels' refresh after each move, and any wait on the GPU process).
// Prints one JSON line.
import { chromium } from '@playwright/test';
import { execFileSync, spawn } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '../..');
const cli = process.env.WARPKIT_CLI ?? path.join(root, 'build/release/apps/warpkit/warpkit');
const out = path.join(root, 'build/bench-editor');
fs.mkdirSync(out, { recursive: true });
const kFrames = 60, kRings = 250, kSegments = 400;  // 249·400 + 2 = 99,602 vertices

// A UV sphere of radius 1 about y, as OBJ text.
function sphereObj() {
  const lines = ['v 0 1 0'];
  for (let i = 1; i < kRings; ++i) {
    const t = (Math.PI * i) / kRings;
    for (let j = 0; j < kSegments; ++j) {
      const p = (2 * Math.PI * j) / kSegments;
      lines.push(`v ${Math.sin(t) * Math.cos(p)} ${Math.cos(t)} ${Math.sin(t) * Math.sin(p)}`);
    }
  }
  lines.push('v 0 -1 0');
  const at = (i, j) => 2 + (i - 1) * kSegments + (j % kSegments);
  const last = 2 + (kRings - 1) * kSegments;
  for (let j = 0; j < kSegments; ++j) lines.push(`f 1 ${at(1, j + 1)} ${at(1, j)}`);
  for (let i = 1; i + 1 < kRings; ++i)
    for (let j = 0; j < kSegments; ++j) {
      lines.push(`f ${at(i, j)} ${at(i, j + 1)} ${at(i + 1, j + 1)}`);
      lines.push(`f ${at(i, j)} ${at(i + 1, j + 1)} ${at(i + 1, j)}`);
    }
  for (let j = 0; j < kSegments; ++j) lines.push(`f ${last} ${at(kRings - 1, j)} ${at(kRings - 1, j + 1)}`);
  return lines.join('\n') + '\n';
}

// Four cubic wires around the sphere at heights −0.6, −0.2, 0.2, 0.6, each lifted a little.
function rig() {
  const wires = [-0.6, -0.2, 0.2, 0.6].map((y) => {
    const r = Math.sqrt(1 - y * y);
    const points = [-0.8, -0.3, 0.3, 0.8].map((a) => [r * Math.sin(a), y, r * Math.cos(a)]);
    return { reference: { type: 'bspline', points }, deformed: { type: 'bspline', points: points.map((p) => [p[0], p[1] + 0.05, p[2] * 1.05]) }, radius: 0.3 };
  });
  return JSON.stringify({ deformers: [{ type: 'wires', wires }] });
}

const median = (a) => [...a].sort((x, y) => x - y)[Math.floor(a.length / 2)];
const meshFile = path.join(out, 'sphere_100k.obj'), rigFile = path.join(out, 'wires_4.json');
fs.writeFileSync(meshFile, sphereObj());
fs.writeFileSync(rigFile, rig());

const port = 8190;
const server = spawn(process.execPath, [path.join(root, 'web/serve.mjs'), String(port)], { stdio: 'ignore' });
try {
  await new Promise((r) => setTimeout(r, 500));
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
  });
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  await page.goto(`http://127.0.0.1:${port}/`);
  await page.evaluate(() => window.warpkit.ready);
  const result = await page.evaluate(async ({ mesh, rigText, frames }) => {
    const w = window.warpkit;
    await w.loadMesh('sphere_100k.obj', new TextEncoder().encode(mesh));
    await w.setRig(rigText);
    const p0 = JSON.parse(rigText).deformers[0].wires[1].deformed.points[1];
    const start = performance.now();
    for (let k = 0; k < frames; ++k) {
      const s = 0.1 * Math.sin(k / 5);
      await w.moveControlPoint(0, 1, 1, [p0[0] + s, p0[1] + s, p0[2]]);
    }
    const period = (performance.now() - start) / frames;
    return { frames: w.frameTimes().slice(-frames), period, wasm_deform_ms: await w.benchDeform(15),
             vertices: (await w.positions()).length / 3 };
  }, { mesh: fs.readFileSync(meshFile, 'utf8'), rigText: fs.readFileSync(rigFile, 'utf8'), frames: kFrames });
  await browser.close();
  const native = JSON.parse(execFileSync(cli, ['bench', rigFile, meshFile, '--threads', '1', '--repeat', '15']).toString());
  const deform = result.frames.map((f) => f.deform_ms), upload = result.frames.map((f) => f.upload_ms);
  const total = result.frames.map((f) => f.deform_ms + f.upload_ms);
  console.log(JSON.stringify({
    vertices: result.vertices, wires: 4, frames: result.frames.length,
    frame_median_ms: median(total), frame_deform_median_ms: median(deform), frame_upload_median_ms: median(upload),
    move_period_ms: result.period,
    wasm_deform_ms: result.wasm_deform_ms, native_deform_ms: native.deform_ms,
    wasm_over_native: result.wasm_deform_ms / native.deform_ms,
  }));
} finally {
  server.kill();
}
