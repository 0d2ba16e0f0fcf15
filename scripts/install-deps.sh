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
  libfast-float-dev    # number parsing in the mesh readers (no float std::from_chars in Emscripten's libc++)
  libcli11-dev         # command-line parsing
  libhwy-dev           # Highway: the global warps' vector loops with run-time dispatch (optional at configure time)
  libsleef-dev         # SLEEF: 1-ulp vector sin/cos for twist and bend (optional at configure time, with Highway)
  libpng-dev           # PNG output of `warpkit render`
  libosmesa6-dev       # headless OpenGL (Mesa llvmpipe) for `warpkit render`
  libgtest-dev libgmock-dev libbenchmark-dev
)
if [ "${WARPKIT_FUZZ:-0}" = 1 ]; then packages+=(clang libclang-rt-14-dev); fi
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
