#!/usr/bin/env python3
"""`warpkit polygonize` of the demo's implicit scene end to end (issue 11, targets 4 and 6).

Runs the command as a user does (read the rig and scene, polygonise, write the mesh), dense
against sparse and on 1 against 2 threads, in interleaved rounds; prints the median wall time of
each and the ratios, checks that every configuration wrote the same bytes, and writes JSON.

    python3 bench/implicit_cli_bench.py build/release [--rounds 3] [--resolution 256]
        [--out build/bench/implicit_cli.json]

Run from the repository root (the scene and rig are bench/data/implicit_*.json, the files
`warpkit demo` writes).
"""
import argparse
import filecmp
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("build", help="the release build directory, e.g. build/release")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--resolution", type=int, default=256)
    parser.add_argument("--out", default="build/bench/implicit_cli.json")
    args = parser.parse_args()

    warpkit = os.path.join(args.build, "apps", "warpkit", "warpkit")
    rig, scene = "bench/data/implicit_twist.json", "bench/data/implicit_scene.json"
    configs = [(f"{mode}_{threads}t_{ext}", mode == "dense", threads, ext)
               for ext in ("obj", "ply") for mode in ("dense", "sparse") for threads in (1, 2)]
    times = {name: [] for name, *_ in configs}
    with tempfile.TemporaryDirectory() as tmp:
        outputs = {}
        for _ in range(args.rounds):
            for name, dense, threads, ext in configs:
                out = os.path.join(tmp, f"{name}.{ext}")
                cmd = [warpkit, "-q", "polygonize", rig, scene, out, "--resolution", str(args.resolution),
                       "--threads", str(threads)] + (["--dense"] if dense else [])
                start = time.perf_counter()
                subprocess.run(cmd, check=True)
                times[name].append(time.perf_counter() - start)
                outputs[name] = (out, ext)
        for ext in ("obj", "ply"):
            same = [name for name, (path, e) in outputs.items() if e == ext]
            first = outputs[same[0]][0]
            for name in same[1:]:
                if not filecmp.cmp(first, outputs[name][0], shallow=False):
                    sys.exit(f"{name} wrote another {ext} than {same[0]}: the outputs must be identical")

    median = {name: statistics.median(t) for name, t in times.items()}
    print(f"warpkit polygonize, demo implicit scene at resolution {args.resolution}, "
          f"median of {args.rounds} interleaved rounds (every configuration wrote the same bytes):")
    for name, *_ in configs:
        print(f"  {name:16s} {median[name]:7.3f} s")
    result = {"resolution": args.resolution, "rounds": args.rounds}
    for ext in ("obj", "ply"):
        sparse2, dense2, sparse1 = median[f"sparse_2t_{ext}"], median[f"dense_2t_{ext}"], median[f"sparse_1t_{ext}"]
        print(f"  {ext}: sparse 2 threads {sparse2:.3f} s (target <= 1.2 s), sparse vs dense {dense2 / sparse2:.2f}x, "
              f"2 threads vs 1 {sparse1 / sparse2:.2f}x (target >= 1.8x)")
        result.update({f"{name}_s": median[name] for name, *_ in configs})
        result[f"sparse_speedup_{ext}"] = dense2 / sparse2
        result[f"threads_speedup_{ext}"] = sparse1 / sparse2
    os.makedirs(os.path.dirname(args.out) or ".", exist_ok=True)
    with open(args.out, "w") as f:
        json.dump(result, f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    main()
