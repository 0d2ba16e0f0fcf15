"""Benchmark (not a test) of the live preview: one frame of a 100k-vertex mesh with one wire
(docs/performance.md, "Blender live preview"). Each frame does what the depsgraph handler does
when the deformed curve moves: read the curve (foreach_get), set_deformed, deform through the
binding, write the shape key (foreach_set) and tag the mesh; then Blender's depsgraph evaluates
the mesh. Times are the median of 50 frames.

    PYTHONPATH=build/release/python blender -b --factory-startup --python blender/bench_live.py
"""

import os
import statistics
import sys
import time

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import warpkit_blender  # noqa: E402
from warpkit_blender import live, setup  # noqa: E402

FRAMES = 50

bpy.ops.wm.read_factory_settings(use_empty=True)
warpkit_blender.register()
# 100k vertices: a UV sphere of 400 segments × 251 rings (100,002 vertices).
bpy.ops.mesh.primitive_uv_sphere_add(segments=400, ring_count=251, radius=1.0)
obj = bpy.context.active_object
print(f"vertices: {len(obj.data.vertices)}")


def bezier(name, lift):
    cu = bpy.data.curves.new(name, 'CURVE')
    cu.dimensions = '3D'
    sp = cu.splines.new('BEZIER')
    sp.bezier_points.add(2)
    for i, bp in enumerate(sp.bezier_points):
        x = -1.2 + 1.2 * i
        bp.handle_left_type = bp.handle_right_type = 'FREE'
        z = lift if i == 1 else 0.0
        bp.co, bp.handle_left, bp.handle_right = (x, 0, z), (x - 0.4, 0, z), (x + 0.4, 0, z)
    o = bpy.data.objects.new(name, cu)
    bpy.context.scene.collection.objects.link(o)
    return o


ref, dfm = bezier("Ref", 0.0), bezier("Def", 0.4)
bpy.context.view_layer.objects.active = obj
bpy.ops.object.warpkit_wires_add(reference=ref.name, deformed=dfm.name, radius=0.6)
t0 = time.perf_counter()
bpy.ops.object.warpkit_bind()
print(f"bind (incl. first deform and key write): {1e3 * (time.perf_counter() - t0):.1f} ms")

frames = []
bp = dfm.data.splines[0].bezier_points[1]
for f in range(FRAMES):
    z = 0.4 + 0.01 * (f % 10)
    t0 = time.perf_counter()
    bp.co = (0.0, 0.0, z)
    # One depsgraph update: the curve, then the handler (foreach_get … deform … foreach_set,
    # tagging the mesh), then Blender's second pass evaluating the mesh with the new key.
    bpy.context.view_layer.update()
    frames.append(1e3 * (time.perf_counter() - t0))
e = live.entry(obj)
assert e is not None, "the binding was dropped"


def median_ms(step, n=FRAMES):
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        step()
        times.append(1e3 * (time.perf_counter() - t0))
    return statistics.median(times)


key = obj.data.shape_keys.key_blocks[setup.LIVE_KEY]
points = setup.deformed_points(obj, 0)
parts = {
    "read the curve (foreach_get)": lambda: setup.deformed_points(obj, 0),
    "set_deformed": lambda: e.rig[setup.STAGE_NAME].set_deformed(0, points),
    "Binding.deform": lambda: e.binding.deform(out=e.out64),
    "float64 -> float32": lambda: e.out32.__setitem__(slice(None), e.out64.reshape(-1)),
    "foreach_set of the shape key": lambda: key.data.foreach_set("co", e.out32),
    "mesh evaluation (mesh.update + view_layer.update)":
        lambda: (obj.data.update(), bpy.context.view_layer.update()),
}
print(f"frame (edit + depsgraph update incl. handler and mesh evaluation), median of {FRAMES}: "
      f"{statistics.median(frames):.1f} ms; target 40 ms")
for name, step in parts.items():
    print(f"  {name}: {median_ms(step):.2f} ms")
assert list(e.binding.rebound_stages) == [], "a frame rebound the wire"
