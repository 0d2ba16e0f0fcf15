"""The picture in docs/blender.md, made headless: a UV sphere deformed live by one Bézier wire
(grey reference, orange deformed curve), rendered with Cycles on the CPU.

    PYTHONPATH=build/release/python blender -b --factory-startup --python blender/screenshot.py -- docs/images/blender_wires.png
"""

import math
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import warpkit_blender  # noqa: E402

out = os.path.abspath(sys.argv[sys.argv.index("--") + 1] if "--" in sys.argv else "blender_wires.png")
bpy.ops.wm.read_factory_settings(use_empty=True)
warpkit_blender.register()

bpy.ops.mesh.primitive_uv_sphere_add(segments=96, ring_count=48, radius=1.0)
sphere = bpy.context.active_object
bpy.ops.object.shade_smooth()
skin = bpy.data.materials.new("Sphere")
skin.use_nodes = True
skin.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (0.45, 0.55, 0.75, 1)
sphere.data.materials.append(skin)


def bezier(name, lift, colour):
    cu = bpy.data.curves.new(name, 'CURVE')
    cu.dimensions = '3D'
    cu.bevel_depth = 0.02
    sp = cu.splines.new('BEZIER')
    sp.bezier_points.add(2)
    for i, bp in enumerate(sp.bezier_points):
        x = -1.3 + 1.3 * i
        bp.handle_left_type = bp.handle_right_type = 'FREE'
        y, z = (0.3 * lift, 1.05 + lift) if i == 1 else (0.0, 0.85)
        bp.co, bp.handle_left, bp.handle_right = (x, y, z), (x - 0.45, y, z), (x + 0.45, y, z)
    mat = bpy.data.materials.new(name)
    mat.diffuse_color = colour
    mat.use_nodes = True
    mat.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = colour
    cu.materials.append(mat)
    o = bpy.data.objects.new(name, cu)
    bpy.context.scene.collection.objects.link(o)
    return o


ref = bezier("Reference", 0.0, (0.5, 0.5, 0.5, 1))
dfm = bezier("Deformed", 0.55, (1.0, 0.45, 0.05, 1))
bpy.context.view_layer.objects.active = sphere
bpy.ops.object.warpkit_wires_add(reference=ref.name, deformed=dfm.name, radius=0.7)
bpy.ops.object.warpkit_bind()

bpy.ops.object.camera_add(location=(3.2, -4.6, 3.0))
camera = bpy.context.active_object
target = bpy.data.objects.new("Target", None)
target.location = (0.0, 0.0, 0.35)
bpy.context.scene.collection.objects.link(target)
camera.constraints.new('TRACK_TO').target = target
bpy.context.scene.camera = camera
bpy.ops.object.light_add(type='SUN', rotation=(math.radians(40), math.radians(20), math.radians(-30)))
bpy.context.active_object.data.energy = 3.0
world = bpy.data.worlds.new("World")
world.color = (0.3, 0.3, 0.33)
bpy.context.scene.world = world

scene = bpy.context.scene
scene.render.engine = 'CYCLES'
scene.cycles.device = 'CPU'
scene.cycles.samples = 32
scene.cycles.use_denoising = False  # Debian builds Cycles without OpenImageDenoise
scene.render.resolution_x, scene.render.resolution_y = 480, 360
scene.render.filepath = out
bpy.ops.render.render(write_still=True)
print(f"wrote {out}")
