#!/usr/bin/env python3
"""Issue 11 targets 3 and 4 (wires bind and deform) from one run, for `make bench`.

  bench/wires_results.py BUILD_DIR [--out build/bench/results.json]

Runs BUILD_DIR/bench/warpkit_wires_bench (Google Benchmark, medians: bind and deform on all
cores, 1 and 2 threads, deform with Jacobians, a shear of the same points, the deform's memory
floor (the binding read and the output written, no arithmetic), the brute-force
closest-point baseline), prints every figure with its same-run ratio and target, and merges them
under "wires" into the results file (other sections of it are kept).
"""
import argparse
import json
import os
import subprocess

from results_file import merge_results


def wires_bench(build, bench_filter=None):
    cmd = [os.path.join(build, "bench", "warpkit_wires_bench"), "--benchmark_format=json"]
    if bench_filter:
        cmd.append("--benchmark_filter=" + bench_filter)
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    medians = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            # "BM_WiresBind/threads:1/iterations:1/repeats:5/real_time" -> "WiresBind/threads:1"
            parts = b["run_name"].removeprefix("BM_").split("/")
            name = "/".join(p for p in parts if not p.startswith(("iterations:", "repeats:", "real_time")))
            medians[name] = b["real_time"]  # ms (Unit(kMillisecond))
    return medians


def main():
    p = argparse.ArgumentParser()
    p.add_argument("build")
    p.add_argument("--out", default="build/bench/results.json")
    args = p.parse_args()

    ms = wires_bench(args.build)
    ratios, checks = {}, []

    def ratio(name, num, den, target, at_most):
        value = ms[num] / ms[den]
        ratios[name] = value
        holds = value <= target if at_most else value >= target
        checks.append((name, value, ("<= " if at_most else ">= ") + str(target), holds))

    ratio("brute_force_over_bind", "BruteForceClosestPoints", "WiresBind/threads:0", 250, at_most=False)
    ratio("deform_over_shear", "WiresDeform/threads:0", "Shear/threads:0", 4, at_most=True)
    ratio("deform_jacobians_over_deform", "WiresDeformJacobians/threads:0", "WiresDeform/threads:0", 2, at_most=True)
    # The floor under "deform within 4× a shear": reading the binding and writing the output,
    # with no arithmetic (wires_bench.cpp BM_WiresDeformMemoryFloor). Reported, not a target.
    ratios["deform_memory_floor_over_shear"] = ms["WiresDeformMemoryFloor"] / ms["Shear/threads:0"]
    ratio("bind_1_over_2_threads", "WiresBind/threads:1", "WiresBind/threads:2", 1.8, at_most=False)
    ratio("deform_1_over_2_threads", "WiresDeform/threads:1", "WiresDeform/threads:2", 1.8, at_most=False)

    for name, value in sorted(ms.items()):
        print(f"{name:40s} {value:12.3f} ms")
    for name, value, target, holds in checks:
        print(f"{name:40s} {value:12.2f}   target {target:8s} {'holds' if holds else 'MISSED'}")

    print(f"floor: the deform's memory pass alone is {ratios['deform_memory_floor_over_shear']:.2f} shears "
          "(the deform cannot be within 4 shears while it is above 4)")

    merge_results(args.out, "wires", {
        "ms": ms,
        "ratios": ratios,
        "targets": {name: {"value": value, "target": target, "holds": holds} for name, value, target, holds in checks},
    })


if __name__ == "__main__":
    main()
