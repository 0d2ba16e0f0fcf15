#!/usr/bin/env python3
"""Issue 11 target 5 (mesh I/O) from one run: throughput beside memcpy, and end to end.

  bench/io_end_to_end.py BUILD_DIR [--inputs build/bench-inputs] [--rounds 7]
                         [--out build/bench/results.json]

Throughput: BUILD_DIR/bench/warpkit_io_bench (Google Benchmark, medians of 5, real time) gives
MB/s of OBJ parse and write and binary PLY parse and write, each beside a memcpy of the same
bytes in the same run; merged under "io" into results.json with the targets (OBJ parse >= 1 GB/s,
OBJ write >= 600 MB/s, PLY parse and write >= 3 GB/s).

End to end: `warpkit -q deform twist.json IN OUT` against `cat IN > OUT`.

Inputs: the million-vertex sphere OBJ written by the wires benchmark (`warpkit_wires_bench
--write=DIR`, made here when missing) and the same sphere as a binary little-endian float32 PLY
(converted here from the OBJ: positions rounded to float, the quads as `list uchar int`).
For each format the two commands run in interleaved rounds on a warm cache (one untimed round
first); the medians and their ratio are printed and merged under "io_end_to_end" into
results.json (other sections kept). Peak memory of the deform is the maximum resident set size
reported by `/usr/bin/time -v` (Debian package `time`), also as a multiple of the file size.
Targets: PLY within 4x the copy, OBJ within 10x, OBJ peak memory at most 3x the file size.
"""
import argparse
import json
import os
import re
import statistics
import struct
import subprocess
import sys
import time

from results_file import merge_results


def obj_to_ply(obj_path, ply_path):
    """The OBJ's vertices and faces as a binary little-endian float32 PLY."""
    vertices = bytearray()
    faces = bytearray()
    nv = nf = 0
    with open(obj_path, "rb") as f:
        for line in f:
            if line.startswith(b"v "):
                x, y, z = line.split()[1:4]
                vertices += struct.pack("<3f", float(x), float(y), float(z))
                nv += 1
            elif line.startswith(b"f "):
                idx = [int(t.split(b"/")[0]) - 1 for t in line.split()[1:]]
                faces += struct.pack("<B%di" % len(idx), len(idx), *idx)
                nf += 1
    header = ("ply\nformat binary_little_endian 1.0\ncomment warpkit io_end_to_end sphere\n"
              "element vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
              "element face %d\nproperty list uchar int vertex_indices\nend_header\n" % (nv, nf))
    with open(ply_path, "wb") as f:
        f.write(header.encode())
        f.write(vertices)
        f.write(faces)


def timed(cmd, shell=False):
    t = time.perf_counter()
    subprocess.run(cmd, shell=shell, check=True)
    return time.perf_counter() - t


def peak_rss_bytes(cmd):
    r = subprocess.run(["/usr/bin/time", "-v", *cmd], check=True, capture_output=True, text=True)
    m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", r.stderr)
    return int(m.group(1)) * 1024


def throughput(build):
    exe = os.path.join(build, "bench", "warpkit_io_bench")
    out = subprocess.run([exe, "--benchmark_format=json", "--benchmark_repetitions=5",
                          "--benchmark_report_aggregates_only=true"],
                         check=True, capture_output=True, text=True).stdout
    mbps = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            # bytes of file over real (wall) time: both threads of the OBJ parse count
            name = b["run_name"].removeprefix("BM_").removesuffix("/real_time")
            mbps[name] = b["bytes_per_second"] / 1e6
    rows = (("obj_parse", "ParseObj", "CopyObjBytes", 1000.0),
            ("obj_write", "SerializeObjDeformed", "CopyObjBytes", 600.0),
            ("ply_parse", "ParsePlyBinary", "CopyPlyBytes", 3000.0),
            ("ply_write", "SerializePlyBinaryDeformed", "CopyPlyBytes", 3000.0))
    results = {}
    for name, bench, copy, target in rows:
        r = {"MB_per_s": mbps[bench], "memcpy_MB_per_s": mbps[copy], "target_MB_per_s": target}
        r["fraction_of_memcpy"] = r["MB_per_s"] / r["memcpy_MB_per_s"]
        results[name] = r
        print("%-10s %8.0f MB/s (target >= %g), memcpy %8.0f MB/s, %.3f of memcpy"
              % (name, r["MB_per_s"], target, r["memcpy_MB_per_s"], r["fraction_of_memcpy"]))
    return results


def main():
    p = argparse.ArgumentParser()
    p.add_argument("build")
    p.add_argument("--inputs", default="build/bench-inputs")
    p.add_argument("--rounds", type=int, default=7)
    p.add_argument("--out", default="build/bench/results.json")
    p.add_argument("--skip-throughput", action="store_true", help="only the end-to-end figures")
    args = p.parse_args()
    io = {} if args.skip_throughput else throughput(args.build)
    exe = os.path.join(args.build, "apps", "warpkit", "warpkit")
    os.makedirs(args.inputs, exist_ok=True)
    obj = os.path.join(args.inputs, "sphere_1m.obj")
    ply = os.path.join(args.inputs, "sphere_1m.ply")
    if not os.path.exists(obj):
        subprocess.run([os.path.join(args.build, "bench", "warpkit_wires_bench"),
                        "--write=" + args.inputs, "--benchmark_filter=none"], check=True,
                       stdout=subprocess.DEVNULL)
    if not os.path.exists(ply) or os.path.getmtime(ply) < os.path.getmtime(obj):
        obj_to_ply(obj, ply)
    rig = "bench/data/twist_1m.json"
    results = {}
    for name, path, target in (("ply", ply, 4.0), ("obj", obj, 10.0)):
        out = os.path.join(args.inputs, "deformed_1m." + name)
        copy = os.path.join(args.inputs, "copy_1m." + name)
        deform = [exe, "-q", "deform", rig, path, out]
        cat = "cat '%s' > '%s'" % (path, copy)
        timed(deform)
        timed(cat, shell=True)
        deform_s, cat_s = [], []
        for _ in range(args.rounds):  # interleaved, so both see the same machine
            deform_s.append(timed(deform))
            cat_s.append(timed(cat, shell=True))
        size = os.path.getsize(path)
        rss = peak_rss_bytes(deform)
        r = {
            "file_bytes": size,
            "deform_ms": 1e3 * statistics.median(deform_s),
            "cat_ms": 1e3 * statistics.median(cat_s),
            "peak_rss_bytes": rss,
            "peak_rss_over_file": rss / size,
            "target_ratio": target,
        }
        r["ratio"] = r["deform_ms"] / r["cat_ms"]
        results[name] = r
        print("end to end %s (%.1f MB): deform %.1f ms, cat %.1f ms, ratio %.2f (target <= %g); "
              "peak RSS %.1f MB = %.2f x the file" % (name, size / 1e6, r["deform_ms"], r["cat_ms"],
                                                      r["ratio"], target, rss / 1e6, rss / size))
        for f in (out, copy):
            os.remove(f)
    results["obj"]["target_peak_rss_over_file"] = 3.0
    if io:
        merge_results(args.out, "io", io)
    merge_results(args.out, "io_end_to_end", results)
    return 0


if __name__ == "__main__":
    sys.exit(main())
