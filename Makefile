# The two set-up commands: `make run` (demo) and `make test` (every test).
# Both install missing Debian packages first, then build with CMake presets.
JOBS ?= $(shell nproc)
BUILD_RELEASE := build/release
.PHONY: run test deps build bench test-asan fuzz clean format python blender-addon

deps:
	@./scripts/install-deps.sh

build: deps
	@cmake --preset release >/dev/null
	@cmake --build --preset release -j $(JOBS)

run: build
	@$(BUILD_RELEASE)/apps/warpkit/warpkit demo out

test: build
	ctest --preset release -j $(JOBS)

# The Python package in place (docs/python.md): PYTHONPATH=build/release/python /usr/bin/python3
python: deps
	@cmake --preset release >/dev/null
	@cmake --build --preset release -j $(JOBS) --target warpkit_python

# Benchmarks (docs/performance.md): Google Benchmark suites, then `warpkit bench` on the
# million-vertex sphere and 8-wire rig written by the wires benchmark.
bench: build
	$(BUILD_RELEASE)/bench/warpkit_warps_bench
	$(BUILD_RELEASE)/bench/warpkit_io_bench
	$(BUILD_RELEASE)/bench/warpkit_wires_bench
	mkdir -p build/bench-inputs
	$(BUILD_RELEASE)/bench/warpkit_wires_bench --write=build/bench-inputs --benchmark_filter=none
	$(BUILD_RELEASE)/apps/warpkit/warpkit bench build/bench-inputs/wires_1m.json build/bench-inputs/sphere_1m.obj --repeat 5
	$(BUILD_RELEASE)/apps/warpkit/warpkit bench bench/data/twist_1m.json build/bench-inputs/sphere_1m.obj --repeat 7
	$(BUILD_RELEASE)/apps/warpkit/warpkit bench bench/data/lattice_1m.json build/bench-inputs/sphere_1m.obj --repeat 7

# The Blender add-on with the compiled module, installable from Blender's Preferences
# (docs/blender.md): build/release/warpkit_blender.zip.
blender-addon: deps
	@cmake --preset release >/dev/null
	@cmake --build --preset release -j $(JOBS) --target blender_addon

test-asan: deps
	@cmake --preset asan >/dev/null
	@cmake --build --preset asan -j $(JOBS)
	ctest --preset asan -j $(JOBS)

fuzz:
	./scripts/fuzz.sh

clean:
	rm -rf build out

format:
	clang-format -i $$(git ls-files '*.h' '*.cpp')
