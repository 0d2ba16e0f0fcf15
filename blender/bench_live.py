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
from warpkit_blender import live  # noqa: E402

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

handler, update, frames = [], [], []
bp = dfm.data.splines[0].bezier_points[1]
for f in range(FRAMES):
    z = 0.4 + 0.01 * (f % 10)
    t0 = time.perf_counter()
    bp.co = (0.0, 0.0, z)
    bpy.context.view_layer.update()          # handler: foreach_get … deform … foreach_set
    t1 = time.perf_counter()
    bpy.context.view_layer.update()          # Blender evaluates the mesh with the new key
    t2 = time.perf_counter()
    frames.append(1e3 * (t2 - t0))
    handler.append(1e3 * (t1 - t0))
    update.append(1e3 * (t2 - t1))
e = live.entry(obj)
assert e is not None and list(e.binding.rebound_stages) == [], "a frame rebound the wire"
print(f"frame (edit + handler + depsgraph), median of {FRAMES}: {statistics.median(frames):.1f} ms "
      f"(handler {statistics.median(handler):.1f} ms, mesh evaluation {statistics.median(update):.1f} ms); "
      f"target 40 ms")
