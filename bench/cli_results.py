#!/usr/bin/env python3
"""`warpkit bench` and `warpkit animate` on the million-vertex sphere, for `make bench`.

  bench/cli_results.py BUILD_DIR [--rounds R] [--no-animate]

Runs, in R interleaved rounds (so a busy machine's noise falls on every rig alike), `warpkit
bench` of the twist, the 4×4×4 lattice, the masked twist, the one-wire rigs of issue 10 (plain,
twist keys, twist keys + rmf) and the 8-wire rig, each with 1 and 2 threads; then the wall time
of `warpkit -q animate` of the demo's 48-frame wire pull with 1 and 2 jobs and into one .glb.
Prints each figure's median over the rounds and its ratio to the twist of the same run, and
merges them under "warpkit_bench" into build/bench/results.json (other sections are kept).
Needs build/bench-inputs/sphere_1m.obj and wires_1m.json (`warpkit_wires_bench --write`) and
out/wire_pull.json (`warpkit demo out`).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

from results_file import merge_results

SPHERE = "build/bench-inputs/sphere_1m.obj"
RIGS = {
    "twist": "bench/data/twist_1m.json",
    "lattice": "bench/data/lattice_1m.json",
    "twist_masked": "bench/data/twist_masked_1m.json",
    "wire_plain": "bench/data/wire_plain_1m.json",
    "wire_twist": "bench/data/wire_twist_1m.json",
    "wire_rmf": "bench/data/wire_rmf_1m.json",
    "wires_8": "build/bench-inputs/wires_1m.json",
}


def bench(exe, rig, threads, repeat):
    cmd = [exe, "bench", rig, SPHERE, "--repeat", str(repeat), "--threads", str(threads)]
    out = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    return out["bind_ms"], out["deform_ms"]


def animate_seconds(exe, out_path, *extra):
    cmd = [exe, "-q", "animate", "out/wire_pull.json", SPHERE, out_path, "--frames", "1:48", *extra]
    start = time.perf_counter()
    subprocess.run(cmd, check=True)
    return time.perf_counter() - start


def main():
    p = argparse.ArgumentParser()
    p.add_argument("build")
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--repeat", type=int, default=5, help="warpkit bench --repeat per round")
    p.add_argument("--no-animate", action="store_true")
    p.add_argument("--out", default="build/bench/results.json")
    args = p.parse_args()
    exe = os.path.join(args.build, "apps", "warpkit", "warpkit")
    for path in [SPHERE, *RIGS.values()]:
        if not os.path.exists(path):
            sys.exit(f"cli_results.py: {path} is missing (run warpkit_wires_bench --write=build/bench-inputs first)")

    samples = {}  # "rig/threads/bind|deform" -> [ms per round]
    for _ in range(args.rounds):
        for name, rig in RIGS.items():
            for threads in (1, 2):
                bind_ms, deform_ms = bench(exe, rig, threads, args.repeat)
                samples.setdefault(f"{name}/{threads}/bind_ms", []).append(bind_ms)
                samples.setdefault(f"{name}/{threads}/deform_ms", []).append(deform_ms)
    med = {k: statistics.median(v) for k, v in samples.items()}

    ratios = {}
    for name in RIGS:
        for threads in (1, 2):
            ratios[f"{name}/{threads}/deform_over_twist"] = med[f"{name}/{threads}/deform_ms"] / med[f"twist/{threads}/deform_ms"]
        ratios[f"{name}/deform_1_over_2_threads"] = med[f"{name}/1/deform_ms"] / med[f"{name}/2/deform_ms"]
        if med[f"{name}/2/bind_ms"] > 0:
            ratios[f"{name}/bind_1_over_2_threads"] = med[f"{name}/1/bind_ms"] / med[f"{name}/2/bind_ms"]

    animate = {}
    if not args.no_animate and os.path.exists("out/wire_pull.json"):
        with tempfile.TemporaryDirectory(prefix="warpkit-animate-") as work:
            runs = {"ply_jobs_1": [], "ply_jobs_2": [], "glb_sample_every_4": []}
            for _ in range(args.rounds):
                runs["ply_jobs_1"].append(animate_seconds(exe, os.path.join(work, "f_%04d.ply"), "--jobs", "1"))
                runs["ply_jobs_2"].append(animate_seconds(exe, os.path.join(work, "f_%04d.ply"), "--jobs", "2"))
                runs["glb_sample_every_4"].append(animate_seconds(exe, os.path.join(work, "all.glb"), "--sample-every", "4"))
            animate = {k + "_frames_per_s": 48 / statistics.median(v) for k, v in runs.items()}

    section = {"rounds": args.rounds, "median_ms": med, "ratios": ratios, "animate": animate}
    merge_results(args.out, "warpkit_bench", section)

    print(f"warpkit bench on 1,000,000 vertices, median of {args.rounds} rounds (ms):")
    print(f"  {'rig':14s} {'bind 1t':>9s} {'bind 2t':>9s} {'deform 1t':>10s} {'deform 2t':>10s} {'× twist 1t':>11s} {'× twist 2t':>11s}")
    for name in RIGS:
        print(f"  {name:14s} {med[f'{name}/1/bind_ms']:9.1f} {med[f'{name}/2/bind_ms']:9.1f} "
              f"{med[f'{name}/1/deform_ms']:10.2f} {med[f'{name}/2/deform_ms']:10.2f} "
              f"{ratios[f'{name}/1/deform_over_twist']:11.2f} {ratios[f'{name}/2/deform_over_twist']:11.2f}")
    for name, value in animate.items():
        print(f"  animate {name:30s} {value:7.2f}")
    print(f"written to {args.out} (warpkit_bench)")


if __name__ == "__main__":
    sys.exit(main())
