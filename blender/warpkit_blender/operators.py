"""The operators (their idnames are the add-on's contract, docs/blender.md). Each one builds
or reads a rig, runs it through the warpkit module on every target mesh first and writes only
when all succeeded: on bad input it reports the error line (the CLI's message for the same rig)
and leaves every mesh as it was."""

import json
import os

import bpy

from . import convert, live, setup, wk


def _errors():
    return (convert.SetupError, OSError) + wk.input_error_types()


def _fail(op, err):
    # One line, as the CLI prints it (Blender would show only the first line anyway).
    op.report({'ERROR'}, " ".join(str(err).split("\n")).strip())
    return {'CANCELLED'}


def _selected_meshes(context):
    objs = [o for o in context.selected_objects if o.type == 'MESH']
    if not objs and context.active_object is not None and context.active_object.type == 'MESH':
        objs = [context.active_object]
    return objs


def _active_mesh(op, context):
    obj = context.active_object
    if obj is None or obj.type != 'MESH':
        op.report({'ERROR'}, "the active object is not a mesh")
        return None
    return obj


def apply_rig(op, context, make_rig, key_name, as_shape_key):
    """Applies the rig `make_rig(obj)` returns (a warpkit Rig) to every selected mesh, in each
    object's local coordinates: all are deformed before any is written."""
    objs = _selected_meshes(context)
    if not objs:
        op.report({'ERROR'}, "no mesh object selected")
        return {'CANCELLED'}
    if context.mode != 'OBJECT':
        bpy.ops.object.mode_set(mode='OBJECT')
    try:
        results = [(o, make_rig(o).apply(convert.rest_positions(o))) for o in objs]
    except _errors() as err:
        return _fail(op, err)
    for o, positions in results:
        convert.write_positions(o, positions, key_name if as_shape_key else None)
    return {'FINISHED'}


class WARPKIT_OT_apply_rig(bpy.types.Operator):
    """Apply a warpkit rig file to the selected meshes (a shape key named after the rig)"""
    bl_idname = "object.warpkit_apply_rig"
    bl_label = "Apply warpkit Rig"
    bl_options = {'REGISTER', 'UNDO'}

    filepath: bpy.props.StringProperty(name="Rig", subtype='FILE_PATH',
                                       description="rig JSON file (docs/rig-format.md)")
    filter_glob: bpy.props.StringProperty(default="*.json", options={'HIDDEN'})
    as_shape_key: bpy.props.BoolProperty(
        name="As shape key", default=True,
        description="Write a shape key named after the rig (replacing one of that name); "
                    "off: move the mesh's vertices")

    def invoke(self, context, event):
        context.window_manager.fileselect_add(self)
        return {'RUNNING_MODAL'}

    def execute(self, context):
        try:
            rig = wk.module().read_rig(self.filepath)
        except _errors() as err:
            return _fail(self, err)
        name = os.path.splitext(os.path.basename(self.filepath))[0] or "warpkit"
        return apply_rig(self, context, lambda _o: rig, name, self.as_shape_key)


class WARPKIT_OT_wires_add(bpy.types.Operator):
    """Add a wire (a reference and a deformed curve object) to the active mesh's Wires setup"""
    bl_idname = "object.warpkit_wires_add"
    bl_label = "Add Wire"
    bl_options = {'REGISTER', 'UNDO'}

    reference: bpy.props.StringProperty(name="Reference", description="curve object R")
    deformed: bpy.props.StringProperty(name="Deformed", description="curve object W")
    radius: bpy.props.FloatProperty(name="Radius", default=1.0, min=1e-9)
    scale: bpy.props.FloatProperty(name="Scale", default=1.0)
    rotation: bpy.props.FloatProperty(name="Rotation", default=1.0, min=0.0, max=1.0)
    falloff: bpy.props.EnumProperty(name="Falloff", items=setup.FALLOFFS, default="smooth")
    twist_keys: bpy.props.StringProperty(name="Twist keys", default="")

    def invoke(self, context, event):
        return context.window_manager.invoke_props_dialog(self)

    def draw(self, context):
        layout = self.layout
        layout.prop_search(self, "reference", bpy.data, "objects")
        layout.prop_search(self, "deformed", bpy.data, "objects")
        for name in ("radius", "scale", "rotation", "falloff", "twist_keys"):
            layout.prop(self, name)

    def execute(self, context):
        obj = _active_mesh(self, context)
        if obj is None:
            return {'CANCELLED'}
        curves = []
        for role, name in (("reference", self.reference), ("deformed", self.deformed)):
            c = bpy.data.objects.get(name)
            if c is None:
                self.report({'ERROR'}, f"no object named \"{name}\" (the {role} curve)")
                return {'CANCELLED'}
            if c.type != 'CURVE':
                self.report({'ERROR'}, f"{name}: not a curve object (type {c.type})")
                return {'CANCELLED'}
            curves.append(c)
        s = obj.warpkit
        w = s.wires.add()
        w.reference, w.deformed = curves
        w.radius, w.scale, w.rotation = self.radius, self.scale, self.rotation
        w.falloff, w.twist_keys = self.falloff, self.twist_keys
        try:  # the whole setup must parse, exactly as the exported rig would
            setup.parse(obj, setup.wires_rig(obj))
        except _errors() as err:
            s.wires.remove(len(s.wires) - 1)
            return _fail(self, err)
        live.unbind(obj)
        return {'FINISHED'}


class WARPKIT_OT_wire_remove(bpy.types.Operator):
    """Remove a wire from the active mesh's Wires setup"""
    bl_idname = "object.warpkit_wire_remove"
    bl_label = "Remove Wire"
    bl_options = {'REGISTER', 'UNDO'}

    index: bpy.props.IntProperty(min=0)

    def execute(self, context):
        obj = _active_mesh(self, context)
        if obj is None:
            return {'CANCELLED'}
        if self.index >= len(obj.warpkit.wires):
            self.report({'ERROR'}, f"{obj.name}: no wire {self.index}")
            return {'CANCELLED'}
        obj.warpkit.wires.remove(self.index)
        live.unbind(obj)
        return {'FINISHED'}


class WARPKIT_OT_bind(bpy.types.Operator):
    """Bind the active mesh to its wires (closest points on the reference curves, once) and
    show the deformation as a live shape key"""
    bl_idname = "object.warpkit_bind"
    bl_label = "Bind"
    bl_options = {'REGISTER', 'UNDO'}

    def execute(self, context):
        obj = _active_mesh(self, context)
        if obj is None:
            return {'CANCELLED'}
        if context.mode != 'OBJECT':
            bpy.ops.object.mode_set(mode='OBJECT')
        try:
            live.bind(obj)
        except _errors() as err:
            return _fail(self, err)
        return {'FINISHED'}


def _current_rig(obj):
    """The rig the add-on shows for `obj`: the bound one (with the deformed curves as they are
    now), else one built from the setup."""
    e = live.current(obj)
    if e is not None:
        live.push_deformed(obj, e)
        return e.rig
    return setup.parse(obj, setup.wires_rig(obj))


class WARPKIT_OT_bake(bpy.types.Operator):
    """Write the Wires deformation of the active mesh into a new shape key"""
    bl_idname = "object.warpkit_bake"
    bl_label = "Bake"
    bl_options = {'REGISTER', 'UNDO'}

    name: bpy.props.StringProperty(name="Shape key", default="warpkit bake")

    def execute(self, context):
        obj = _active_mesh(self, context)
        if obj is None:
            return {'CANCELLED'}
        try:
            e = live.current(obj)
            if e is not None:
                live.push_deformed(obj, e)
                positions = e.binding.deform()
            else:
                positions = _current_rig(obj).apply(convert.rest_positions(obj))
        except _errors() as err:
            return _fail(self, err)
        convert.add_shape_key(obj, positions, self.name)
        return {'FINISHED'}


class WARPKIT_OT_export_rig(bpy.types.Operator):
    """Write the active mesh's Wires setup as a rig file (canonical form, the mesh's local
    coordinates)"""
    bl_idname = "object.warpkit_export_rig"
    bl_label = "Export warpkit Rig"

    filepath: bpy.props.StringProperty(name="Rig", subtype='FILE_PATH')
    filter_glob: bpy.props.StringProperty(default="*.json", options={'HIDDEN'})

    def invoke(self, context, event):
        if not self.filepath:
            self.filepath = bpy.path.ensure_ext(context.active_object.name, ".json")
        context.window_manager.fileselect_add(self)
        return {'RUNNING_MODAL'}

    def execute(self, context):
        obj = _active_mesh(self, context)
        if obj is None:
            return {'CANCELLED'}
        try:
            text = _current_rig(obj).to_json()
            with open(bpy.path.abspath(self.filepath), "w", encoding="utf-8") as f:
                f.write(text)
        except _errors() as err:
            return _fail(self, err)
        return {'FINISHED'}


# --- global warps: one operator each, its properties the rig's fields ---------------------

def _range_props(cls):
    cls.__annotations__["use_range"] = bpy.props.BoolProperty(
        name="Limit range", default=False, description="off: the unbounded range")
    cls.__annotations__["range"] = bpy.props.FloatVectorProperty(
        name="Range", size=2, default=(-1.0, 1.0), description="[lo, hi] of the axis coordinate")


class _GlobalWarp:
    bl_options = {'REGISTER', 'UNDO'}
    warp_type = ""

    def stage(self, obj):
        d = {"type": self.warp_type, "axis": self.axis, "origin": list(self.origin),
             "rate": self.rate}
        if self.use_range:
            d["range"] = list(self.range)
        return d

    def execute(self, context):
        def make(obj):
            return setup.parse(obj, {"deformers": [self.stage(obj)]})
        return apply_rig(self, context, make, self.warp_type, self.as_shape_key)


def _warp_operator(kind, label, doc, rate_doc, extra=None):
    ann = {
        "axis": bpy.props.EnumProperty(name="Axis", items=setup.AXES, default="z"),
        "origin": bpy.props.FloatVectorProperty(name="Origin", size=3, subtype='TRANSLATION'),
        "rate": bpy.props.FloatProperty(name="Rate", default=0.5, description=rate_doc),
        "as_shape_key": bpy.props.BoolProperty(name="As shape key", default=True),
    }
    ann.update(extra or {})
    cls = type(f"WARPKIT_OT_{kind}", (_GlobalWarp, bpy.types.Operator),
               {"bl_idname": f"object.warpkit_{kind}", "bl_label": label, "__doc__": doc,
                "warp_type": kind, "__annotations__": ann})
    _range_props(cls)
    return cls


WARPKIT_OT_twist = _warp_operator("twist", "warpkit Twist", "Barr's twist of the selected meshes",
                                  "k, radians per unit: θ = k·a")
WARPKIT_OT_taper = _warp_operator("taper", "warpkit Taper", "Barr's taper of the selected meshes",
                                  "k per unit: s = 1 + k·a")
WARPKIT_OT_bend = _warp_operator(
    "bend", "warpkit Bend", "Barr's bend of the selected meshes", "k: curvature, 1 / units",
    {"toward": bpy.props.EnumProperty(name="Toward", items=setup.AXES, default="x",
                                      description="side of the centre of curvature for k > 0")})
WARPKIT_OT_shear = _warp_operator(
    "shear", "warpkit Shear", "Shear of the selected meshes", "k (dimensionless)",
    {"direction": bpy.props.EnumProperty(name="Direction", items=setup.AXES, default="x",
                                         description="the coordinate that moves")})


def _bend_stage(self, obj):
    return dict(_GlobalWarp.stage(self, obj), toward=self.toward)


def _shear_stage(self, obj):
    return dict(_GlobalWarp.stage(self, obj), direction=self.direction)


WARPKIT_OT_bend.stage = _bend_stage
WARPKIT_OT_shear.stage = _shear_stage


def _keys(obj, text, field):
    if not text.strip():
        return None
    try:
        return json.loads(text)
    except ValueError as e:
        raise convert.SetupError(f"{field}: not JSON ({e})")


class WARPKIT_OT_path(bpy.types.Operator):
    """Lay the selected meshes along a curve object (the path deformer)"""
    bl_idname = "object.warpkit_path"
    bl_label = "warpkit Path"
    bl_options = {'REGISTER', 'UNDO'}

    curve: bpy.props.StringProperty(name="Curve", description="curve object C")
    axis: bpy.props.EnumProperty(name="Axis", items=setup.AXES, default="x",
                                 description="the object axis laid along the curve")
    origin: bpy.props.FloatVectorProperty(name="Origin", size=3, subtype='TRANSLATION')
    mode: bpy.props.EnumProperty(name="Mode", default="keep_length",
                                 items=[("keep_length", "Keep length", "σ = offset + stretch·α"),
                                        ("fit", "Fit", "[lo, hi] spans stretch·L")])
    range: bpy.props.FloatVectorProperty(name="Range (fit)", size=2, default=(0.0, 1.0))
    offset: bpy.props.FloatProperty(name="Offset", default=0.0)
    stretch: bpy.props.FloatProperty(name="Stretch", default=1.0)
    use_up: bpy.props.BoolProperty(name="Up vector", default=False, description="off: e_b")
    up: bpy.props.FloatVectorProperty(name="Up", size=3, default=(0.0, 0.0, 1.0))
    frame: bpy.props.EnumProperty(name="Frame", default="rmf",
                                  items=[("rmf", "Rotation-minimising", "never flips"),
                                         ("frenet", "Frenet", "N along the curvature"),
                                         ("up", "Up", "Blender's rule")])
    twist_keys: bpy.props.StringProperty(name="Twist keys", default="")
    scale_keys: bpy.props.StringProperty(name="Scale keys", default="")
    volume: bpy.props.EnumProperty(name="Volume", default="none",
                                   items=[("none", "None", ""), ("keep", "Keep", "")])
    as_shape_key: bpy.props.BoolProperty(name="As shape key", default=True)

    def invoke(self, context, event):
        return context.window_manager.invoke_props_dialog(self)

    def draw(self, context):
        layout = self.layout
        layout.prop_search(self, "curve", bpy.data, "objects")
        for name in ("axis", "origin", "mode", "range", "offset", "stretch", "frame", "use_up",
                     "up", "twist_keys", "scale_keys", "volume", "as_shape_key"):
            layout.prop(self, name)

    def stage(self, obj):
        c = bpy.data.objects.get(self.curve)
        if c is None:
            raise convert.SetupError(f"no object named \"{self.curve}\" (the path curve)")
        d = {"type": "path", "curve": convert.curve_object_curve(c, obj), "axis": self.axis,
             "origin": list(self.origin), "mode": self.mode, "offset": self.offset,
             "stretch": self.stretch, "frame": self.frame, "volume": self.volume}
        if self.mode == "fit":
            d["range"] = list(self.range)
        if self.use_up:
            d["up"] = list(self.up)
        for field in ("twist_keys", "scale_keys"):
            keys = _keys(obj, getattr(self, field), field)
            if keys is not None:
                d[field] = keys
        return d

    def execute(self, context):
        def make(obj):
            return setup.parse(obj, {"deformers": [self.stage(obj)]})
        return apply_rig(self, context, make, "path", self.as_shape_key)


classes = (WARPKIT_OT_apply_rig, WARPKIT_OT_wires_add, WARPKIT_OT_wire_remove, WARPKIT_OT_bind,
           WARPKIT_OT_bake, WARPKIT_OT_export_rig, WARPKIT_OT_twist, WARPKIT_OT_taper,
           WARPKIT_OT_bend, WARPKIT_OT_shear, WARPKIT_OT_path)
