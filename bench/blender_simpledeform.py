"""Blender 3.4's SimpleDeform modifier (twist, bend) against `warpkit bench` on the same vertices.

Run headless (Debian's `blender`):
  blender -b --factory-startup -noaudio --python-exit-code 1 -P bench/blender_simpledeform.py -- \
      --warpkit build/release/apps/warpkit/warpkit --out build/bench/blender.json

Blender builds a UV sphere of about a million vertices and writes it as an OBJ, so both sides
warp the same points. Blender 3.4 exposes no per-modifier time, so each sample times Blender's
depsgraph update, after a parameter change so the modifier really runs, in this order: the
object with a twist modifier; with a bend; with the twist limited to a vertex group whose every
weight is 0 ("idle": the modifier runs, Blender copies the mesh and loops over the vertices, but
warps none); with the modifier disabled; and with --stack (16) twist, then bend modifiers, the
first being the one above and the others alike, each warping the previous one's output. Each
round takes --blender-repeats such samples (an update costs half a second), then runs `warpkit
bench` of the matching twist and bend rigs in float64 and float32 (one process per figure, its
own median of --repeat). Interleaving the rounds spreads a busy machine's noise over both sides.

The figure claimed is the modifier's marginal cost in the stack. Blender runs deform-only
modifiers on one array of positions, so each extra modifier is one more vertex loop, while the
mesh copy and the object's fixed cost are paid once. (update with the stack − update with the
first alone) / (stack − 1), paired within the sample, is one modifier's evaluation, with the
update's noise divided by 15. Two cross-checks are reported: the update minus the idle update
(it leaves out the modifier's own loop), and the update minus the disabled one (an upper bound,
with the mesh copy in it).

Prints and writes medians, the 95 % confidence interval of each Blender warp figure (the median
of the paired figures, distribution-free: order statistics of the binomial), and the ratios
Blender / warpkit at the median and at that interval's lower end; a target (issue 11: ≥ 5 in
float32, ≥ 3 in float64) is claimed only from the lower end of the stacked figure's interval.
"""
import math
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import bpy  # noqa: E402  (only inside Blender)


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser()
    p.add_argument("--warpkit", required=True, help="path of the warpkit executable")
    p.add_argument("--out", required=True, help="JSON file to write")
    p.add_argument("--segments", type=int, default=1000, help="UV sphere segments = rings (1000: ~1M vertices)")
    p.add_argument("--rounds", type=int, default=7)
    p.add_argument("--blender-repeats", type=int, default=4, help="Blender samples per round")
    p.add_argument("--repeat", type=int, default=5, help="warpkit bench --repeat per round")
    p.add_argument("--stack", type=int, default=16, help="SimpleDeform modifiers in the stacked update (>= 2)")
    return p.parse_args(argv)


def make_sphere(segments):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.mesh.primitive_uv_sphere_add(segments=segments, ring_count=segments, radius=1.0)
    return bpy.context.active_object


def write_obj(obj, path):
    # The vertices only: `warpkit bench` warps the positions; faces do not enter the timing.
    with open(path, "w") as f:
        f.writelines("v %.9g %.9g %.9g\n" % tuple(v.co) for v in obj.data.vertices)


def evaluation_ms(obj, modifier, angle, expect_moved):
    # evaluated_depsgraph_get() evaluates whatever is pending (a new method, the modifier
    # switched on or off) outside the timing; the angle change then tags the object, so the
    # timed update() re-runs the modifier stack (or, with the modifier disabled, only the fixed
    # cost of evaluating the object: subtracted below).
    depsgraph = bpy.context.evaluated_depsgraph_get()
    modifier.angle = angle
    start = time.perf_counter()
    depsgraph.update()
    evaluated = obj.evaluated_get(depsgraph)
    probe = evaluated.data.vertices[len(evaluated.data.vertices) // 3].co.copy()
    ms = 1000.0 * (time.perf_counter() - start)
    # The modifier really ran: a vertex off the axis moved (or, disabled or idle, stayed).
    moved = (probe - obj.data.vertices[len(obj.data.vertices) // 3].co).length > 1e-6
    if moved != expect_moved:
        raise RuntimeError("SimpleDeform %s: the evaluated mesh %s" % (
            modifier.deform_method, "did not move" if expect_moved else "moved"))
    return ms


def median_interval(values, confidence=0.95):
    """A distribution-free confidence interval of the median: the k-th smallest and k-th largest
    of n values, k the largest with P(Binomial(n, 1/2) < k) <= (1 - confidence) / 2 (the
    interval's coverage is at least `confidence`; None below 6 values, where none exists)."""
    n = len(values)
    tail = (1 - confidence) / 2
    k, below = 0, 0.0
    while k < n and below + math.comb(n, k) / 2 ** n <= tail:
        below += math.comb(n, k) / 2 ** n
        k += 1
    if k == 0:
        return None
    v = sorted(values)
    return v[k - 1], v[n - k]


def warpkit_ms(exe, rig, mesh, repeat, float32):
    cmd = [exe, "bench", rig, mesh, "--repeat", str(repeat)] + (["--float32"] if float32 else [])
    out = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    return out["deform_ms"]


def main():
    args = parse_args()
    obj = make_sphere(args.segments)
    vertices = len(obj.data.vertices)
    work = tempfile.mkdtemp(prefix="warpkit-blender-")
    mesh = os.path.join(work, "sphere.obj")
    write_obj(obj, mesh)
    # SimpleDeform twist of angle A about Z over the object's extent (limits 0..1 of the bound
    # box, height 2): warpkit's twist rate A / 2 on z in [-1, 1]; bend likewise, rate A / 2.
    angle = 0.8
    rigs = {}
    for kind in ("twist", "bend"):
        rigs[kind] = os.path.join(work, kind + ".json")
        stage = {"type": kind, "axis": "z", "rate": angle / 2, "range": [-1, 1]}
        if kind == "bend":
            stage["toward"] = "x"  # SimpleDeform's bend about Z curves the object in the XZ plane
        with open(rigs[kind], "w") as f:
            json.dump({"deformers": [stage]}, f)

    if args.stack < 2:
        sys.exit("--stack must be at least 2")
    # The stack: `modifier` (timed alone below) and stack − 1 more of the same method and angle,
    # switched on only for the stacked update.
    stack = [obj.modifiers.new("deform%d" % k, "SIMPLE_DEFORM") for k in range(args.stack)]
    for m in stack:
        m.deform_axis = "Z"
        m.angle = angle
        m.show_viewport = False
    modifier = stack[0]
    modifier.show_viewport = True
    # The idle case's group: one vertex at weight 0, so that the mesh has its deform-weight
    # layer (without one, Blender ignores the group and warps every vertex) and every weight is 0.
    idle_group = obj.vertex_groups.new(name="idle")
    idle_group.add([0], 0.0, "REPLACE")
    samples = {k: [] for k in ("blender_twist", "blender_bend", "blender_idle", "blender_none",
                               "blender_twist_stack", "blender_bend_stack",
                               "warpkit_twist_f64", "warpkit_twist_f32", "warpkit_bend_f64", "warpkit_bend_f32")}
    for r in range(args.rounds):
        for b in range(args.blender_repeats):
            jitter = 1e-4 * (r * args.blender_repeats + b + 1)
            modifier.show_viewport = True
            for kind, method, value in (("twist", "TWIST", angle + jitter), ("bend", "BEND", angle - jitter)):
                modifier.deform_method = method
                samples["blender_" + kind].append(evaluation_ms(obj, modifier, value, True))
            modifier.deform_method = "TWIST"
            modifier.vertex_group = "idle"
            samples["blender_idle"].append(evaluation_ms(obj, modifier, angle + 3 * jitter, False))
            modifier.vertex_group = ""
            modifier.show_viewport = False
            samples["blender_none"].append(evaluation_ms(obj, modifier, angle + 2 * jitter, False))
            for kind, method, value in (("twist", "TWIST", angle + 4 * jitter), ("bend", "BEND", angle - 4 * jitter)):
                for m in stack:
                    m.deform_method = method
                    m.show_viewport = True
                samples["blender_%s_stack" % kind].append(evaluation_ms(obj, modifier, value, True))
            for m in stack[1:]:
                m.show_viewport = False
        for kind in ("twist", "bend"):
            samples["warpkit_%s_f64" % kind].append(warpkit_ms(args.warpkit, rigs[kind], mesh, args.repeat, False))
            samples["warpkit_%s_f32" % kind].append(warpkit_ms(args.warpkit, rigs[kind], mesh, args.repeat, True))

    shutil.rmtree(work)
    med = {k: statistics.median(v) for k, v in samples.items()}
    result = {"vertices": vertices, "rounds": args.rounds, "blender_samples": len(samples["blender_idle"]),
              "blender": bpy.app.version_string,
              "median_ms": med, "samples_ms": samples}
    # Blender 3.4 has no per-modifier timing in Python (Modifier.execution_time came later). Two
    # cross-checks of the claimed figure (below): the update with the modifier minus the idle
    # update of the same sample (the same modifier, mesh copy and vertex loop, warping no
    # vertex), the median of the paired differences with its 95 % interval; and the update
    # minus the disabled one, an upper bound (the mesh copy is in it).
    idle = samples["blender_idle"]
    # The claimed figure: one modifier's share of the stacked update, (stack − single) / (stack − 1)
    # paired within the sample; its ratios to warpkit are `ratios` (median) and `lower_ratios`
    # (the interval's lower end). The idle difference's ratios are kept beside them.
    result["stack"] = args.stack
    ratios, lower_ratios, idle_ratios = {}, {}, {}
    for kind in ("twist", "bend"):
        paired = [w - i for w, i in zip(samples["blender_" + kind], idle)]
        modifier_ms = statistics.median(paired)
        interval = median_interval(paired)
        result["blender_%s_modifier_ms" % kind] = modifier_ms
        result["blender_%s_modifier_interval_ms" % kind] = interval
        result["blender_%s_upper_bound_ms" % kind] = med["blender_" + kind] - med["blender_none"]
        shares = [(k - w) / (args.stack - 1) for k, w in zip(samples["blender_%s_stack" % kind],
                                                             samples["blender_" + kind])]
        stacked_ms = statistics.median(shares)
        stacked_interval = median_interval(shares)
        result["blender_%s_stacked_ms" % kind] = stacked_ms
        result["blender_%s_stacked_interval_ms" % kind] = stacked_interval
        for precision in ("f64", "f32"):
            name = "blender_%s_over_warpkit_%s" % (kind, precision)
            warpkit = med["warpkit_%s_%s" % (kind, precision)]
            if modifier_ms > 0:
                idle_ratios[name] = modifier_ms / warpkit
            if stacked_ms > 0:
                ratios[name] = stacked_ms / warpkit
            if stacked_interval and stacked_interval[0] > 0:
                lower_ratios[name] = stacked_interval[0] / warpkit
        print("SimpleDeform %s: warp %.2f ms (update minus idle, %d paired samples), 95%% interval %s" % (
            kind, modifier_ms, len(paired), "[%.2f, %.2f] ms" % interval if interval else "none"))
        print("SimpleDeform %s: one of %d stacked modifiers %.2f ms, 95%% interval %s" % (
            kind, args.stack, stacked_ms, "[%.2f, %.2f] ms" % stacked_interval if stacked_interval else "none"))
    result["lower_ratios"] = lower_ratios
    result["ratios"] = ratios
    result["idle_ratios"] = idle_ratios
    result["targets"] = {"float32": 5.0, "float64": 3.0}
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w") as f:
        json.dump(result, f, indent=2)
    print(json.dumps({"vertices": vertices, "median_ms": med, "ratios": ratios, "lower_ratios": lower_ratios,
                      "modifier_ms": {k: result["blender_%s_modifier_ms" % k] for k in ("twist", "bend")},
                      "stacked_ms": {k: result["blender_%s_stacked_ms" % k] for k in ("twist", "bend")},
                      "upper_bound_ms": {k: result["blender_%s_upper_bound_ms" % k] for k in ("twist", "bend")}},
                     indent=2))


main()
