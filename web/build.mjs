// Bundles the editor into web/dist (offline: three.js and the app from node_modules and src/, the
// WebAssembly core from the CMake build): `node build.mjs [CORE_DIR]`, CORE_DIR defaulting to
// ../build/wasm/web/core (where `make wasm` puts warpkit_core.mjs and warpkit_core.wasm).
import * as esbuild from 'esbuild';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const coreDir = path.resolve(process.argv[2] ?? path.join(here, '../build/wasm/web/core'));
const dist = path.join(here, 'dist');
fs.mkdirSync(dist, { recursive: true });
for (const f of ['warpkit_core.mjs', 'warpkit_core.wasm']) {
  const from = path.join(coreDir, f);
  if (!fs.existsSync(from)) {
    console.error(`web/build.mjs: ${from} is missing; build the WebAssembly core first (make wasm)`);
    process.exit(1);
  }
  fs.copyFileSync(from, path.join(dist, f));
}
for (const f of ['index.html', 'style.css']) fs.copyFileSync(path.join(here, 'src', f), path.join(dist, f));
await esbuild.build({
  entryPoints: { app: path.join(here, 'src/main.js'), worker: path.join(here, 'src/worker.js') },
  bundle: true,
  format: 'esm',
  target: 'es2022',
  outdir: dist,
  external: ['./warpkit_core.mjs'],
  sourcemap: true,
  logLevel: 'warning',
});
console.log(`web/build.mjs: editor bundled in ${path.relative(process.cwd(), dist) || '.'}`);
