#!/usr/bin/env python3
"""Issue 11 targets 1 and 2 (vectorised global warps, float32) from one run, for `make bench`.

  bench/global_warps_results.py BUILD_DIR [--blender build/bench/blender.json]

Runs BUILD_DIR/bench/warpkit_warps_bench (Google Benchmark, medians of 5) and `warpkit bench`
of the twist rig on the million-vertex sphere (float64, float32, the scalar loops, 1 and 2
threads), prints every figure with its same-run ratio and target, and merges them under
"global_warps" into build/bench/results.json (other sections of that file are kept). The
Blender SimpleDeform comparison (bench/blender_simpledeform.py) is merged when its JSON exists.
"""
import argparse
import json
import os
import subprocess
import sys

from results_file import merge_results


def warps_bench(build):
    out = subprocess.run([os.path.join(build, "bench", "warpkit_warps_bench"), "--benchmark_format=json"],
                         check=True, capture_output=True, text=True).stdout
    medians = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            # run_name "BM_twist_apply/repeats:5/real_time" → "twist_apply"
            medians[b["run_name"].split("/")[0].removeprefix("BM_")] = b["real_time"]  # ms (Unit(kMillisecond))
    return medians


def cli_bench(build, *extra):
    exe = os.path.join(build, "apps", "warpkit", "warpkit")
    cmd = [exe, "bench", "bench/data/twist_1m.json", "build/bench-inputs/sphere_1m.obj", "--repeat", "7", *extra]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)["deform_ms"]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("build")
    p.add_argument("--blender", default="build/bench/blender.json")
    p.add_argument("--out", default="build/bench/results.json")
    args = p.parse_args()

    ms = warps_bench(args.build)
    ratios = {}
    checks = []  # (name, value, target, holds)

    def ratio(name, num, den, target=None, at_most=True):
        value = ms[num] / ms[den]
        ratios[name] = value
        if target is not None:
            checks.append((name, value, ("<= " if at_most else ">= ") + str(target),
                           value <= target if at_most else value >= target))

    for warp in ("twist", "bend"):
        ratio(f"{warp}_apply_over_shear", f"{warp}_apply", "shear_apply", 2.0)
        ratio(f"{warp}_jacobian_over_shear_jacobian", f"{warp}_jacobian", "shear_jacobian", 2.0)
        ratio(f"{warp}_apply_f32_over_shear_f32", f"{warp}_apply_f32", "shear_apply_f32", 2.0)
    for warp in ("twist", "bend", "taper", "shear"):
        ratio(f"{warp}_f64_over_f32", f"{warp}_apply", f"{warp}_apply_f32", 1.5, at_most=False)
        ratio(f"{warp}_scalar_over_vector", f"{warp}_apply_scalar", f"{warp}_apply")
    if "sincos_floor" in ms:
        # The floor under target 1's twist/bend ≤ 2× a shear: SLEEF's 1-ulp sincos alone, one per
        # point, with no load or store (warps_bench.cpp BM_sincos_floor).
        ratio("sincos_floor_over_shear", "sincos_floor", "shear_apply")
    ratio("shear_over_copy", "shear_apply", "copy_baseline")
    ratio("shear_in_place_over_copy", "shear_apply_in_place", "copy_baseline")

    cli = {}
    if os.path.exists("build/bench-inputs/sphere_1m.obj"):
        cli["twist_f64_ms"] = cli_bench(args.build)
        cli["twist_f32_ms"] = cli_bench(args.build, "--float32")
        cli["twist_scalar_f64_ms"] = cli_bench(args.build, "--simd", "scalar")
        cli["twist_f64_1_thread_ms"] = cli_bench(args.build, "--threads", "1")
        cli["twist_f64_2_threads_ms"] = cli_bench(args.build, "--threads", "2")
        cli["twist_f64_over_f32"] = cli["twist_f64_ms"] / cli["twist_f32_ms"]
        cli["twist_1_over_2_threads"] = cli["twist_f64_1_thread_ms"] / cli["twist_f64_2_threads_ms"]

    section = {"median_ms": ms, "ratios": ratios, "warpkit_bench": cli,
               "targets": {name: {"value": v, "target": t, "holds": h} for name, v, t, h in checks}}
    if os.path.exists(args.blender):
        with open(args.blender) as f:
            blender = json.load(f)
        section["blender_simpledeform"] = blender
        # Claimed from the lower end of the 95 % interval of one stacked SimpleDeform modifier's
        # cost (blender_simpledeform.py); the median's ratio is shown beside it.
        for name, value in blender.get("lower_ratios", {}).items():
            target = 5.0 if name.endswith("f32") else 3.0
            section["targets"][name + " (interval's lower end)"] = {
                "value": value, "target": ">= %g" % target, "holds": value >= target,
                "at_the_median": blender["ratios"].get(name)}

    merge_results(args.out, "global_warps", section)

    print("global warps, 1M points (medians, ms):")
    for name, value in sorted(ms.items()):
        print(f"  {name:28s} {value:8.3f}")
    for name, value in sorted(cli.items()):
        print(f"  warpkit bench {name:28s} {value:8.3f}")
    if "sincos_floor_over_shear" in ratios:
        print(f"  floor: SLEEF's sincos alone is {ratios['sincos_floor_over_shear']:.2f} shears "
              "(twist and bend cannot be within 2 shears while it is above 2)")
    print("targets (issue 11):")
    for name, t in section["targets"].items():
        print(f"  {name:40s} {t['value']:7.2f}  target {t['target']:7s} {'holds' if t['holds'] else 'NOT MET'}")
    if "blender_simpledeform" in section:
        b = section["blender_simpledeform"]
        def span(interval):
            return f"[{interval[0]:.2f}, {interval[1]:.2f}] ms" if interval else "none"
        for kind in ("twist", "bend"):
            claimed = any(k.startswith("blender_" + kind) for k in b.get("lower_ratios", {}))
            print(f"  Blender SimpleDeform {kind}: one of {b.get('stack', '?')} stacked modifiers "
                  f"{b.get('blender_%s_stacked_ms' % kind, float('nan')):.2f} ms "
                  f"({b.get('blender_samples', '?')} paired samples), 95% interval "
                  + span(b.get("blender_%s_stacked_interval_ms" % kind))
                  + ("" if claimed else ": the interval reaches 0, no ratio claimed"))
            print(f"    cross-checks: update minus idle {b.get('blender_%s_modifier_ms' % kind, float('nan')):.2f} ms, "
                  + "95% interval " + span(b.get("blender_%s_modifier_interval_ms" % kind))
                  + f"; upper bound {b.get('blender_%s_upper_bound_ms' % kind, float('nan')):.1f} ms")
    print(f"written to {args.out} (global_warps)")


if __name__ == "__main__":
    sys.exit(main())
