# The two set-up commands: `make run` (demo) and `make test` (every test).
# Both install missing Debian packages first, then build with CMake presets.
JOBS ?= $(shell nproc)
BUILD_RELEASE := build/release
.PHONY: run test deps build bench test-asan fuzz clean format wasm editor editor-build test-editor bench-editor python blender-addon

deps:
	@./scripts/install-deps.sh

build: deps
	@cmake --preset release >/dev/null
	@cmake --build --preset release -j $(JOBS)

run: build
	@$(BUILD_RELEASE)/apps/warpkit/warpkit demo out

test: build
	ctest --preset release -j $(JOBS)
	@$(MAKE) --no-print-directory test-editor

# The Python package in place (docs/python.md): PYTHONPATH=build/release/python /usr/bin/python3
python: deps
	@cmake --preset release >/dev/null
	@cmake --build --preset release -j $(JOBS) --target warpkit_python

# Benchmarks (docs/performance.md): Google Benchmark suites, then `warpkit bench` on the
# million-vertex sphere and 8-wire rig written by the wires benchmark.
bench: build
	$(BUILD_RELEASE)/bench/warpkit_io_bench
	# Wires bind/deform (issue 11 targets 3, 4; wires benchmark) and the bind's growth plots
	# (docs/img/wires_bind_*.png), into build/bench/results.json
	/usr/bin/python3 bench/wires_results.py $(BUILD_RELEASE)
	/usr/bin/python3 bench/wires_growth.py $(BUILD_RELEASE)
	mkdir -p build/bench-inputs
	$(BUILD_RELEASE)/bench/warpkit_wires_bench --write=build/bench-inputs --benchmark_filter=none
	# warpkit bench of every 1M-vertex rig (1 and 2 threads) and warpkit animate's frames/s, in rounds
	test -f out/wire_pull.json || $(BUILD_RELEASE)/apps/warpkit/warpkit -q demo out
	python3 bench/cli_results.py $(BUILD_RELEASE)
	# Global warps (issue 11 targets 1, 2): warps bench + float32 + Blender SimpleDeform, into build/bench/results.json
	if command -v blender >/dev/null; then blender -b --factory-startup -noaudio --python-exit-code 1 \
	  -P bench/blender_simpledeform.py -- --warpkit $(BUILD_RELEASE)/apps/warpkit/warpkit --out build/bench/blender.json; fi
	python3 bench/global_warps_results.py $(BUILD_RELEASE)
	# Sparse polygoniser (issue 11 targets 4, 6): library and CLI, dense vs sparse, 1 vs 2 threads
	$(BUILD_RELEASE)/bench/warpkit_implicit_bench --demo-json=build/bench/implicit.json
	python3 bench/implicit_cli_bench.py $(BUILD_RELEASE) --out build/bench/implicit_cli.json
	# Mesh I/O (issue 11 target 5): MB/s beside memcpy, deform vs cat end to end, peak memory
	python3 bench/io_end_to_end.py $(BUILD_RELEASE)

# The Blender add-on with the compiled module, installable from Blender's Preferences
# (docs/blender.md): build/release/warpkit_blender.zip.
blender-addon: deps
	@cmake --preset release >/dev/null
	@cmake --build --preset release -j $(JOBS) --target blender_addon

# The whole suite under clang's AddressSanitizer + UBSan + LeakSanitizer, and every fuzz target
# replaying its seed corpus (tests/fuzz: ctest's fuzz.* tests) in the same build.
test-asan:
	@WARPKIT_CLANG=1 ./scripts/install-deps.sh
	@cmake --preset asan >/dev/null
	@cmake --build --preset asan -j $(JOBS)
	ctest --preset asan -j $(JOBS)

fuzz:
	./scripts/fuzz.sh

clean:
	rm -rf build out

format:
	clang-format -i $$(git ls-files '*.h' '*.cpp')

# The browser editor (web/, docs/editor.md): the library built with Emscripten into one
# WebAssembly module (build/wasm), bundled with three.js by esbuild (npm ci, web/package-lock.json).
BUILD_WASM := build/wasm
wasm: deps
	@NODE_PATH=/usr/share/nodejs emcmake cmake -S . -B $(BUILD_WASM) -DCMAKE_BUILD_TYPE=Release \
	  -DWARPKIT_RENDER=OFF -DWARPKIT_TESTS=OFF -DWARPKIT_BENCH=OFF -DWARPKIT_CLI=OFF -DWARPKIT_GLTF=OFF -DWARPKIT_PYTHON=OFF \
	  -DCMAKE_PROJECT_INCLUDE=$(CURDIR)/web/core/wasm.cmake -Wno-dev >/dev/null
	@NODE_PATH=/usr/share/nodejs cmake --build $(BUILD_WASM) -j $(JOBS)

web/node_modules/.package-lock.json: web/package-lock.json
	cd web && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund

editor-build: wasm web/node_modules/.package-lock.json
	@cd web && node build.mjs ../$(BUILD_WASM)/web/core

editor: editor-build
	@cd web && node serve.mjs 8080

# Node: the wasm core against `warpkit deform`; Playwright: the page in Debian's chromium.
test-editor: build editor-build
	WARPKIT_CLI=$(CURDIR)/$(BUILD_RELEASE)/apps/warpkit/warpkit WARPKIT_CORE=$(CURDIR)/$(BUILD_WASM)/web/core/warpkit_core.mjs \
	  node --test web/tests/core_vs_cli.test.mjs
	cd web && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 WARPKIT_CLI=$(CURDIR)/$(BUILD_RELEASE)/apps/warpkit/warpkit npx playwright test

# Frame times and wasm vs native deform (docs/performance.md, "Editor").
bench-editor: build editor-build
	cd web && WARPKIT_CLI=$(CURDIR)/$(BUILD_RELEASE)/apps/warpkit/warpkit node bench/bench_editor.mjs
