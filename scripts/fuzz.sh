#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) and runs each for FUZZ_SECONDS (default 30)
# on its seed corpus in tests/fuzz/corpus/<target>/. New findings go to build/fuzz/findings/;
# every crash found must become a regression test, and its input goes into the seed corpus.
# FUZZ_SECONDS=0 only replays the seed corpora (deterministic; what CI runs).
set -euo pipefail
cd "$(dirname "$0")/.."
WARPKIT_CLANG=1 ./scripts/install-deps.sh
seconds="${FUZZ_SECONDS:-30}"
cmake -S . -B build/fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DWARPKIT_FUZZ=ON -DWARPKIT_TESTS=OFF -DWARPKIT_BENCH=OFF -DWARPKIT_RENDER=OFF \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined" >/dev/null
# Only the fuzz targets (and the library they link): the CLI and examples are not fuzzed.
targets=()
for src in tests/fuzz/fuzz_*.cpp; do targets+=(--target "$(basename "$src" .cpp)"); done
cmake --build build/fuzz -j "$(nproc)" "${targets[@]}"
mkdir -p build/fuzz/findings
status=0
for target in build/fuzz/tests/fuzz/fuzz_*; do
  [ -x "$target" ] || continue
  name=$(basename "$target"); corpus_name=${name#fuzz_}
  work=build/fuzz/corpus/$corpus_name; mkdir -p "$work"
  echo "fuzz: $name for ${seconds}s" >&2
  if [ "$seconds" = 0 ]; then limit=(-runs=0); else limit=(-max_total_time="$seconds"); fi
  if ! "$target" "${limit[@]}" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
       -artifact_prefix=build/fuzz/findings/"$name"- "$work" tests/fuzz/corpus/"$corpus_name" \
       >build/fuzz/"$name".log 2>&1; then
    echo "fuzz: $name FOUND A PROBLEM, see build/fuzz/$name.log and build/fuzz/findings/" >&2
    tail -30 build/fuzz/"$name".log >&2
    status=1
  fi
done
exit $status
