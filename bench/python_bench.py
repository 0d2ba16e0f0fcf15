#!/usr/bin/env python3
"""rig.apply from Python against the same C++ call, and float32 against float64
(docs/performance.md, "Python"). A benchmark, not a test: it prints one JSON object.

    make python
    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_bench.py [RIG] [--points N] [--repeat R]

For each dtype the median of R calls of rig.apply(points, out=out) (C-contiguous, no copy) and
of rig.apply(points) (a new array), beside warpkit._warpkit._time_apply: the same library call
timed in C++ (std::chrono around Rig::apply, or bind + deform for rigs with a bound stage), with
no numpy checks or conversions. The issue's targets: python/C++ <= 1.1 for float64;
float32 no slower than float64.
"""

import argparse
import json
import statistics
import time
from pathlib import Path

import numpy as np

import warpkit
from warpkit import _warpkit

ROOT = Path(__file__).resolve().parents[1]


def median_ms(f, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("rig", nargs="?", default=str(ROOT / "bench/data/twist_1m.json"))
    parser.add_argument("--points", type=int, default=1_000_000)
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    rig = warpkit.read_rig(args.rig)
    p64 = np.random.default_rng(0).uniform(-1, 1, size=(args.points, 3))
    p32 = p64.astype(np.float32)
    out64 = np.empty_like(p64)
    out32 = np.empty_like(p32)
    rig.apply(p64, out=out64)  # warm-up (pages, OpenMP threads)
    result = {
        "rig": args.rig, "points": args.points, "repeat": args.repeat,
        "cpp_ms": _warpkit._time_apply(rig, p64, args.repeat),
        "python_out_f64_ms": median_ms(lambda: rig.apply(p64, out=out64), args.repeat),
        "python_new_f64_ms": median_ms(lambda: rig.apply(p64), args.repeat),
        "python_out_f32_ms": median_ms(lambda: rig.apply(p32, out=out32), args.repeat),
        "python_new_f32_ms": median_ms(lambda: rig.apply(p32), args.repeat),
    }
    result["python_over_cpp"] = result["python_out_f64_ms"] / result["cpp_ms"]
    result["f32_over_f64"] = result["python_out_f32_ms"] / result["python_out_f64_ms"]
    print(json.dumps(result))


if __name__ == "__main__":
    main()
