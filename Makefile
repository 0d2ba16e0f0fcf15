# The two set-up commands: `make run` (demo) and `make test` (every test).
# Both install missing Debian packages first, then build with CMake presets.
JOBS ?= $(shell nproc)
BUILD_RELEASE := build/release
.PHONY: run test deps build bench test-asan fuzz clean format

deps:
	@./scripts/install-deps.sh

build: deps
	@cmake --preset release >/dev/null
	@cmake --build --preset release -j $(JOBS)

run: build
	@$(BUILD_RELEASE)/apps/warpkit/warpkit demo out

test: build
	ctest --preset release -j $(JOBS)

# Benchmarks (docs/performance.md): Google Benchmark suites, then `warpkit bench` on the
# million-vertex sphere and 8-wire rig written by the wires benchmark.
bench: build
	$(BUILD_RELEASE)/bench/warpkit_io_bench
	$(BUILD_RELEASE)/bench/warpkit_wires_bench
	mkdir -p build/bench-inputs
	$(BUILD_RELEASE)/bench/warpkit_wires_bench --write=build/bench-inputs --benchmark_filter=none
	$(BUILD_RELEASE)/apps/warpkit/warpkit bench build/bench-inputs/wires_1m.json build/bench-inputs/sphere_1m.obj --repeat 5
	$(BUILD_RELEASE)/apps/warpkit/warpkit bench bench/data/twist_1m.json build/bench-inputs/sphere_1m.obj --repeat 7
	$(BUILD_RELEASE)/apps/warpkit/warpkit bench bench/data/lattice_1m.json build/bench-inputs/sphere_1m.obj --repeat 7
	# Global warps (issue 11 targets 1, 2): warps bench + float32 + Blender SimpleDeform, into build/bench/results.json
	$(BUILD_RELEASE)/apps/warpkit/warpkit bench bench/data/twist_1m.json build/bench-inputs/sphere_1m.obj --repeat 7 --float32
	if command -v blender >/dev/null; then blender -b --factory-startup -noaudio --python-exit-code 1 \
	  -P bench/blender_simpledeform.py -- --warpkit $(BUILD_RELEASE)/apps/warpkit/warpkit --out build/bench/blender.json; fi
	python3 bench/global_warps_results.py $(BUILD_RELEASE)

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
