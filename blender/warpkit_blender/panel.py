"""The Object properties panel (Wires setup, Bind / Bake / Export, live preview) and the
Object menu entries of the global warps."""

import bpy

from . import live, wk


class WARPKIT_PT_wires(bpy.types.Panel):
    bl_label = "warpkit Wires"
    bl_space_type = 'PROPERTIES'
    bl_region_type = 'WINDOW'
    bl_context = "object"

    @classmethod
    def poll(cls, context):
        return context.object is not None and context.object.type == 'MESH'

    def draw(self, context):
        layout = self.layout
        obj = context.object
        s = obj.warpkit
        if wk.warpkit is None:
            layout.label(text=wk.IMPORT_ERROR, icon='ERROR')
        row = layout.row()
        row.prop(s, "blend")
        row.prop(s, "localization")
        for i, w in enumerate(s.wires):
            box = layout.box()
            head = box.row()
            head.label(text=f"Wire {i}")
            head.operator("object.warpkit_wire_remove", text="", icon='X').index = i
            box.prop(w, "reference")
            box.prop(w, "deformed")
            row = box.row()
            row.prop(w, "radius")
            row.prop(w, "scale")
            row = box.row()
            row.prop(w, "rotation")
            row.prop(w, "falloff", text="")
            box.prop(w, "twist_keys")
        layout.operator("object.warpkit_wires_add", icon='ADD')
        row = layout.row()
        row.operator("object.warpkit_bind")
        row.operator("object.warpkit_bake")
        row.operator("object.warpkit_export_rig", text="Export Rig")
        e = live.entry(obj)
        row = layout.row()
        row.prop(s, "live")
        row.label(text="bound" if e is not None else "not bound",
                  icon='LINKED' if e is not None else 'UNLINKED')
        if e is not None and e.error:
            layout.label(text=e.error, icon='ERROR')


class WARPKIT_MT_warps(bpy.types.Menu):
    bl_label = "warpkit"
    bl_idname = "WARPKIT_MT_warps"

    def draw(self, context):
        layout = self.layout
        layout.operator("object.warpkit_apply_rig", text="Apply Rig File…")
        for kind in ("twist", "taper", "bend", "shear", "path"):
            layout.operator(f"object.warpkit_{kind}", text=kind.capitalize())


def _menu(self, context):
    self.layout.menu(WARPKIT_MT_warps.bl_idname)


classes = (WARPKIT_PT_wires, WARPKIT_MT_warps)


def register():
    bpy.types.VIEW3D_MT_object.append(_menu)


def unregister():
    bpy.types.VIEW3D_MT_object.remove(_menu)
