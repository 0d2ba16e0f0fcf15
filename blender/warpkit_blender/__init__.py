"""warpkit for Blender: Wires (Singh & Fiume) and Barr's warps on meshes through the compiled
warpkit module. A thin layer: Blender data to rig JSON and numpy arrays and back; every
deformation is warpkit's own (docs/blender.md)."""

bl_info = {
    "name": "warpkit",
    "author": "warpkit",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "Properties > Object > warpkit Wires; 3D View > Object > warpkit",
    "description": "Wires deformer with live preview, Barr's twist/taper/bend, shear, path, "
                   "and warpkit rig files",
    "category": "Object",
}

import bpy  # noqa: E402

from . import live, operators, panel, setup  # noqa: E402


def register():
    setup.register()
    for cls in operators.classes + panel.classes:
        bpy.utils.register_class(cls)
    panel.register()
    live.register()


def unregister():
    live.unregister()
    panel.unregister()
    for cls in reversed(operators.classes + panel.classes):
        bpy.utils.unregister_class(cls)
    setup.unregister()
