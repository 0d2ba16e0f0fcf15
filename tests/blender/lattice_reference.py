# Blender 3.4's Lattice modifier as an independent reference for warpkit's lattice deformer
# (docs/lattice.md, "Blender as a reference"). Run by ctest (tests/CMakeLists.txt) as
#   blender -b --factory-startup --python-exit-code 1 --python lattice_reference.py -- WARPKIT DIR
# For each interpolation Blender has (linear, cardinal, catmull_rom, bspline) it builds a
# deformed lattice and a cloud of vertices in and around it, applies the modifier, then runs
# `warpkit deform` with the same lattice on the same vertices and compares the positions.
# Inputs are float32-exact (multiples of powers of two), so both programs see the same numbers;
# Blender computes in float32, warpkit in double, and the difference is Blender's rounding.
import json
import os
import random
import subprocess
import sys

import bpy

# Largest accepted difference, relative to the lattice's size (its longest edge): float32's
# epsilon is 1.19e-7; Blender sums 64 weighted displacements and maps each point into and out of
# the lattice object's space in float32, a few dozen roundings of numbers of the lattice's size.
# 2e-6 leaves a factor of ~3 over the largest difference seen, 6.4e-7 (docs/lattice.md).
RELATIVE_TOLERANCE = 2e-6

KINDS = {"linear": "KEY_LINEAR", "cardinal": "KEY_CARDINAL",
         "catmull_rom": "KEY_CATMULL_ROM", "bspline": "KEY_BSPLINE"}
DIVISIONS = (4, 3, 5)
SCALE = (0.5, 0.75, 0.375)       # the lattice object's scale: the cells' sizes along x, y, z
LOCATION = (0.25, -0.125, 0.5)   # the lattice object's location
VERTICES = 400


def exact(x, step):
    """x rounded to a multiple of step (a power of two): exact in float32 and in text."""
    return round(x / step) * step


def world(local):
    return [SCALE[a] * local[a] + LOCATION[a] for a in range(3)]


def main():
    argv = sys.argv[sys.argv.index("--") + 1:]
    warpkit, workdir = argv[0], argv[1]
    os.makedirs(workdir, exist_ok=True)
    rng = random.Random(14)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene

    lattice = bpy.data.lattices.new("lattice")
    lattice.points_u, lattice.points_v, lattice.points_w = DIVISIONS
    lattice_object = bpy.data.objects.new("lattice", lattice)
    lattice_object.location = LOCATION
    lattice_object.scale = SCALE
    scene.collection.objects.link(lattice_object)
    rest = [list(p.co) for p in lattice.points]  # local, i fastest (Blender's order too)
    for p in lattice.points:
        p.co_deform = [c + exact(rng.uniform(-0.3, 0.3), 1 / 1024) for c in p.co]
    deformed = [world(list(p.co_deform)) for p in lattice.points]

    lo = world(rest[0])
    hi = world(rest[-1])
    # Vertices in the box and up to 30% of its size beyond it (the clamped taps outside).
    vertices = [[exact(rng.uniform(lo[a] - 0.3 * (hi[a] - lo[a]), hi[a] + 0.3 * (hi[a] - lo[a])),
                       1 / 4096) for a in range(3)] for _ in range(VERTICES)]
    mesh = bpy.data.meshes.new("points")
    mesh.from_pydata(vertices, [], [])
    mesh_object = bpy.data.objects.new("points", mesh)
    scene.collection.objects.link(mesh_object)
    modifier = mesh_object.modifiers.new("lattice", "LATTICE")
    modifier.object = lattice_object

    mesh_in = os.path.join(workdir, "points.obj")
    with open(mesh_in, "w") as f:
        f.writelines("v %r %r %r\n" % tuple(v) for v in vertices)
    size = max(hi[a] - lo[a] for a in range(3))
    failed = False
    for name, blender_kind in KINDS.items():
        lattice.interpolation_type_u = lattice.interpolation_type_v = blender_kind
        lattice.interpolation_type_w = blender_kind
        lattice.update_tag()
        bpy.context.view_layer.update()
        evaluated = mesh_object.evaluated_get(bpy.context.evaluated_depsgraph_get())
        reference = [list(v.co) for v in evaluated.to_mesh().vertices]
        evaluated.to_mesh_clear()

        rig = {"deformers": [{"type": "lattice", "origin": lo,
                              "axes": [[hi[0] - lo[0], 0, 0], [0, hi[1] - lo[1], 0],
                                       [0, 0, hi[2] - lo[2]]],
                              "divisions": list(DIVISIONS), "points": deformed,
                              "interpolation": name}]}
        rig_path = os.path.join(workdir, "lattice_%s.json" % name)
        out_path = os.path.join(workdir, "deformed_%s.obj" % name)
        with open(rig_path, "w") as f:
            json.dump(rig, f)
        subprocess.run([warpkit, "--quiet", "deform", rig_path, mesh_in, out_path], check=True)
        with open(out_path) as f:
            ours = [[float(t) for t in line.split()[1:4]] for line in f if line.startswith("v ")]
        assert len(ours) == len(reference) == VERTICES, (len(ours), len(reference))
        moved = max(max(abs(r[a] - v[a]) for a in range(3)) for r, v in zip(reference, vertices))
        worst, where = max((max(abs(o[a] - r[a]) for a in range(3)), i)
                           for i, (o, r) in enumerate(zip(ours, reference)))
        ok = worst <= RELATIVE_TOLERANCE * size and moved > 0.01 * size
        failed |= not ok
        print("lattice %-11s largest difference %.3g (%.3g of the lattice's size %g) at vertex %d;"
              " largest displacement %.3g%s" % (name, worst, worst / size, size, where, moved,
                                               "" if ok else "  FAILED"))
    if failed:
        raise SystemExit("warpkit's lattice differs from Blender's Lattice modifier")


main()
