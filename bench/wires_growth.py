#!/usr/bin/env python3
"""Issue 11 target 3: how the wires bind grows with the spans per wire and with the vertices.

  bench/wires_growth.py BUILD_DIR [--img docs/img] [--out build/bench/results.json]

Runs the growth families of BUILD_DIR/bench/warpkit_wires_bench (BM_GrowthBindSpans: 8 cubic
wires of 16 … 4096 spans on the million-vertex sphere, the same curves sampled more finely;
BM_GrowthBindVertices: 64 spans, 1e4 … 1e7 vertices; medians of 3, all cores), writes
IMG/wires_bind_spans.png and IMG/wires_bind_vertices.png (log-log, with the V·log S reference
the target allows), prints the growth ratios and merges them under "wires_growth" into the
results file. Target: 64× the spans (64 → 4096) at most 3× the bind time.
"""
import argparse
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from results_file import merge_results  # noqa: E402
from wires_results import wires_bench  # noqa: E402


def series(ms, family, key):
    points = []
    for name, value in ms.items():
        if name.startswith(family + "/" + key + ":"):
            points.append((int(name.split(":")[1]), value))
    return sorted(points)


def plot(points, xlabel, reference, path, title):
    xs = [x for x, _ in points]
    ys = [y for _, y in points]
    fig, ax = plt.subplots(figsize=(6, 4), dpi=100)
    ax.loglog(xs, ys, "o-", label="bind (median)")
    x0, y0 = points[0]
    ax.loglog(xs, [y0 * reference(x) / reference(x0) for x in xs], "--", label=reference.__doc__)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("bind time, ms")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    print("wrote", path)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("build")
    p.add_argument("--img", default="docs/img")
    p.add_argument("--out", default="build/bench/results.json")
    args = p.parse_args()

    ms = wires_bench(args.build, "Growth")
    spans = series(ms, "GrowthBindSpans", "spans")
    vertices = series(ms, "GrowthBindVertices", "vertices")
    os.makedirs(args.img, exist_ok=True)

    def log_spans(s):
        """log S (target: at most V·log S)"""
        return math.log(s)

    def linear(v):
        """V (linear)"""
        return v

    plot(spans, "spans per wire (8 wires, 1M vertices)", log_spans,
         os.path.join(args.img, "wires_bind_spans.png"), "Wires bind against spans")
    plot(vertices, "vertices (8 wires of 64 spans)", linear,
         os.path.join(args.img, "wires_bind_vertices.png"), "Wires bind against vertices")

    by_spans = dict(spans)
    by_vertices = dict(vertices)
    growth = {
        "spans_ms": by_spans,
        "vertices_ms": by_vertices,
        "spans_4096_over_64": by_spans[4096] / by_spans[64],
        "vertices_1e7_over_1e6": by_vertices[10000000] / by_vertices[1000000],
    }
    for s, t in spans:
        print(f"spans {s:6d}      {t:10.2f} ms")
    for v, t in vertices:
        print(f"vertices {v:9d} {t:10.2f} ms")
    holds = growth["spans_4096_over_64"] <= 3
    print(f"64x the spans (64 -> 4096): {growth['spans_4096_over_64']:.2f}x the time, target <= 3: "
          f"{'holds' if holds else 'MISSED'}")
    print(f"10x the vertices (1e6 -> 1e7): {growth['vertices_1e7_over_1e6']:.2f}x the time")
    growth["spans_target_holds"] = holds

    merge_results(args.out, "wires_growth", growth)


if __name__ == "__main__":
    main()
