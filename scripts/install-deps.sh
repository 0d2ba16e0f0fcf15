#!/usr/bin/env bash
# Installs warpkit's build and test dependencies from Debian's packages, only those missing.
# Called by `make` before configuring; safe to run again.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libeigen3-dev        # linear algebra (points, Jacobians, least squares)
  libnanoflann-dev     # k-d tree for point-set reference sets
  nlohmann-json3-dev   # rig, surface and scene JSON
  libfmt-dev           # shortest round-trip number text ({fmt}, header-only; no float std::to_chars in Emscripten's libc++)
  libtinygltf-dev      # glTF 2.0 reading and writing (.gltf, .glb; `warpkit animate` to glTF)
  libfast-float-dev    # number parsing in the mesh readers (no float std::from_chars in Emscripten's libc++)
  libcli11-dev         # command-line parsing
  libhwy-dev           # Highway: the global warps' vector loops with run-time dispatch (optional at configure time)
  libsleef-dev         # SLEEF: 1-ulp vector sin/cos for twist and bend (optional at configure time, with Highway)
  libpng-dev           # PNG output of `warpkit render`
  libosmesa6-dev       # headless OpenGL (Mesa llvmpipe) for `warpkit render`
  libgtest-dev libgmock-dev libbenchmark-dev
  time                 # GNU /usr/bin/time -v: peak memory of warpkit deform in make bench (bench/io_end_to_end.py)
  blender              # the Blender add-on's tests and the Lattice modifier reference (Blender 3.4, headless)
  emscripten           # the editor's WebAssembly core (web/core; ships its prebuilt system libraries)
  nodejs               # the editor's bundle (esbuild, three.js from npm ci) and its tests
  chromium             # the editor's browser tests (Playwright drives it; WebGL on SwiftShader)
  pybind11-dev         # the Python module warpkit._warpkit (python/src)
  python3-pybind11     # pybind11's Python side, for Debian's /usr/bin/python3
  python3-dev          # Python headers for the module
  python3-numpy        # arrays in and out of the Python module
  python3-pytest       # the Python tests (tests/python, run by ctest)
  python3-venv         # `pip install ./python` into a venv (docs/python.md)
  python3-setuptools   # the package's build backend (python/pyproject.toml)
  python3-wheel        # setuptools' wheel building for pip install
  python3-dask         # warpkit.dask: dask arrays of points (deform_points) and the graph API (docs/scale-out.md)
  python3-distributed  # warpkit.dask: frames on a dask.distributed cluster; its tests' LocalCluster
  python3-matplotlib   # the wires bind growth plots of `make bench` (bench/wires_growth.py, docs/img)
)
# npm for `npm ci` in web/ and tests/gltf/: Debian's package unless an npm is already there
# (NodeSource's nodejs bundles one and conflicts with Debian's npm package).
command -v npm >/dev/null || packages+=(npm)
# clang: the sanitizer build (`make test-asan`) and the libFuzzer targets (`make fuzz`)
if [ "${WARPKIT_CLANG:-0}" = 1 ]; then packages+=(clang libclang-rt-14-dev); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}" >&2
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
