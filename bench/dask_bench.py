#!/usr/bin/env python3
"""warpkit.dask.animate's throughput, frames per second with 1 and 2 workers, beside
`warpkit animate --jobs 1` in one process (docs/scale-out.md, "Throughput"). A benchmark, not
a test: it prints one JSON object.

    make python
    PYTHONPATH=build/release/python /usr/bin/python3 bench/dask_bench.py [--vertices V] [--frames F] [--repeat R]

The mesh is a UV sphere of about V vertices written here as OBJ (radius 1); the rig keys a
twist winding up in front of a wire pulled over the sphere (the twist rebinds the wires stage
every frame, the heavier case: tests/python/test_dask.py's rig). Each worker count gets a fresh
LocalCluster on 127.0.0.1 (worker processes, one thread each; Dask's nanny sets
OMP_NUM_THREADS=1 in them, so one frame runs on one core); after a warm-up run of two frames
(imports, first bind), the median of R runs of F frames is timed from the client, from submit
to the last path returned. The CLI baseline runs with OMP_NUM_THREADS=1 too. Frames/s = F /
median seconds. Each worker count runs twice: with Dask's worker environment as it is (its nanny
sets MALLOC_TRIM_THRESHOLD_=65536, which also fixes glibc's mmap threshold at 128 KiB, so each
frame's multi-megabyte buffers may be mapped and unmapped again), and with
MALLOC_TRIM_THRESHOLD_ and MALLOC_MMAP_THRESHOLD_ at 256 MiB (docs/scale-out.md,
"Throughput"). Run it on a quiet machine: on a shared one the numbers mean nothing.
"""

import argparse
import json
import logging
import os
import shutil
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

import warpkit
import warpkit.dask

ROOT = Path(__file__).resolve().parents[1]

RIG = {"deformers": [
    {"type": "twist", "axis": "z", "rate": {"keys": [[0, 0], [2, 0.6]], "interp": "smooth"}},
    {"type": "wires", "wires": [{
        "radius": 0.6,
        "reference": {"type": "bspline", "degree": 3,
                      "points": [[-1.5, 0, 1.05], [-0.5, 0, 1.05], [0.5, 0, 1.05], [1.5, 0, 1.05]]},
        "deformed": {"type": "bspline", "degree": 3, "points": [
            [-1.5, 0, 1.05],
            [-0.5, 0, 1.05],
            {"keys": [[0, [0.5, 0, 1.05]], [2, [0.5, 0, 1.6]]], "interp": "smooth"},
            [1.5, 0, 1.05]]}}]}]}


def write_sphere(path: Path, vertices: int) -> int:
    """A UV sphere of radius 1 with about `vertices` vertices (rings x segments + 2 poles)."""
    rings = max(2, int(round(np.sqrt(vertices / 2))))
    segments = 2 * rings
    theta = np.pi * np.arange(1, rings + 1) / (rings + 1)
    phi = 2 * np.pi * np.arange(segments) / segments
    t, p = np.meshgrid(theta, phi, indexing="ij")
    ring_points = np.stack([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)], -1)
    points = np.vstack([[0, 0, 1], ring_points.reshape(-1, 3), [0, 0, -1]])
    faces = []
    index = lambda r, s: 2 + r * segments + s % segments  # 1-based OBJ indices
    for s in range(segments):
        faces.append((1, index(0, s), index(0, s + 1)))
        last = len(points)
        faces.append((last, index(rings - 1, s + 1), index(rings - 1, s)))
    for r in range(rings - 1):
        for s in range(segments):
            faces.append((index(r, s), index(r + 1, s), index(r + 1, s + 1), index(r, s + 1)))
    with open(path, "w") as f:
        f.write("".join(f"v {x:.9g} {y:.9g} {z:.9g}\n" for x, y, z in points))
        f.write("".join("f " + " ".join(map(str, face)) + "\n" for face in faces))
    return len(points)


def median_seconds(run, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        run()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vertices", type=int, default=200_000)
    parser.add_argument("--frames", type=int, default=48)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--cli", default=os.environ.get(
        "WARPKIT_CLI", str(ROOT / "build/release/apps/warpkit/warpkit")))
    args = parser.parse_args()
    import distributed

    work = Path(tempfile.mkdtemp(prefix="warpkit-dask-bench-"))
    try:
        mesh = work / "sphere.obj"
        vertices = write_sphere(mesh, args.vertices)
        rig_path = work / "rig.json"
        rig_path.write_text(json.dumps(RIG))
        rig = warpkit.read_animated_rig(str(rig_path))
        frames = range(1, args.frames + 1)
        out = work / "out"
        out.mkdir()
        pattern = str(out / "frame_%04d.obj")
        result = {"vertices": vertices, "frames": args.frames, "repeat": args.repeat,
                  "cores": os.cpu_count()}

        cli_env = dict(os.environ, OMP_NUM_THREADS="1")
        cli = [args.cli, "-q", "animate", str(rig_path), str(mesh), pattern,
               "--frames", f"1:{args.frames}", "--jobs", "1"]
        seconds = median_seconds(lambda: subprocess.run(cli, check=True, env=cli_env),
                                 args.repeat)
        result["cli_jobs1_frames_per_s"] = args.frames / seconds

        # Dask's environment first: a nanny writes its pre-spawn variables into this process's
        # environment, and variables set here before a nanny starts override its own values
        # and pass on to the worker at spawn (LocalCluster's env= comes too late for malloc:
        # the worker sets it after it started).
        tuned = {"MALLOC_TRIM_THRESHOLD_": "268435456", "MALLOC_MMAP_THRESHOLD_": "268435456"}
        for malloc, env in [("", {}), ("_malloc_256m", tuned)]:
            os.environ.update(env)
            for workers in (1, 2):
                with distributed.LocalCluster(n_workers=workers, processes=True, host="127.0.0.1",
                                              threads_per_worker=1, dashboard_address=None,
                                              silence_logs=logging.ERROR) as cluster, \
                        distributed.Client(cluster) as client:
                    client.wait_for_workers(workers, timeout=120)
                    seen = set(client.run(lambda: os.environ.get("MALLOC_MMAP_THRESHOLD_")).values())
                    assert seen == {env.get("MALLOC_MMAP_THRESHOLD_")}, seen
                    warpkit.dask.animate(rig, str(mesh), [1, 2], pattern, client,
                                         partitions=workers)
                    seconds = median_seconds(
                        lambda: warpkit.dask.animate(rig, str(mesh), frames, pattern, client),
                        args.repeat)
                result[f"dask_{workers}_workers{malloc}_frames_per_s"] = args.frames / seconds
        print(json.dumps(result, indent=2))
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
