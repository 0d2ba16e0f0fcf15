"""The Wires setup stored on a mesh object, and the rigs built from it and from operator
parameters (plain dicts in the rig format, docs/rig-format.md; the warpkit module parses them).

Stored as custom properties through a PropertyGroup (`Object.warpkit`): saved with the .blend
file, shown in the Object properties panel, editable from Python.
"""

import json

import bpy

from . import convert

FALLOFFS = [("smooth", "Smooth", "(1 − x²)²"),
            ("smoothstep", "Smoothstep", "1 − 3x² + 2x³"),
            ("wyvill", "Wyvill", "1 − (22/9)x² + (17/9)x⁴ − (4/9)x⁶")]
BLENDS = [("biased", "Biased", "Singh & Fiume: displacements weighted by |Δp|^m"),
          ("sum", "Sum", "displacements added"),
          ("max", "Max", "summed, shortened to the largest displacement (Houdini)")]
AXES = [("x", "X", ""), ("y", "Y", ""), ("z", "Z", "")]

STAGE_NAME = "wires"        # the stage's name in the rig (rig["wires"])
LIVE_KEY = "warpkit wires"  # the shape key the binding and the live preview write


def _is_curve(_self, obj):
    return obj.type == 'CURVE'


def _changed(self, context):
    # A parameter edited in the panel: the live preview follows (through the same binding;
    # warpkit rebinds only the stages whose bind inputs changed).
    from . import live
    obj = self.id_data
    if isinstance(obj, bpy.types.Object):
        live.refresh(obj)


class WarpkitWire(bpy.types.PropertyGroup):
    reference: bpy.props.PointerProperty(type=bpy.types.Object, poll=_is_curve,
                                         name="Reference", description="R: where the wire was drawn",
                                         update=_changed)
    deformed: bpy.props.PointerProperty(type=bpy.types.Object, poll=_is_curve,
                                        name="Deformed", description="W: the wire moved",
                                        update=_changed)
    radius: bpy.props.FloatProperty(name="Radius", default=1.0, min=1e-9, soft_max=10.0,
                                    description="r: radius of influence, object units",
                                    update=_changed)
    scale: bpy.props.FloatProperty(name="Scale", default=1.0, soft_min=0.0, soft_max=4.0,
                                   description="s: offsets from the wire scaled by 1 + (s − 1)·F",
                                   update=_changed)
    rotation: bpy.props.FloatProperty(name="Rotation", default=1.0, min=0.0, max=1.0,
                                      description="ρ: 0 translates only, 1 turns R's tangent onto W's",
                                      update=_changed)
    falloff: bpy.props.EnumProperty(name="Falloff", items=FALLOFFS, default="smooth",
                                    update=_changed)
    twist_keys: bpy.props.StringProperty(
        name="Twist keys", default="",
        description="τ(t) along the wire as rig KEYS, e.g. [[0, 0], [1, 6.283]] (radians at "
                    "arc-length fractions); empty: none", update=_changed)


class WarpkitSettings(bpy.types.PropertyGroup):
    wires: bpy.props.CollectionProperty(type=WarpkitWire)
    blend: bpy.props.EnumProperty(name="Blend", items=BLENDS, default="biased", update=_changed)
    localization: bpy.props.FloatProperty(name="Localization", default=1.0, min=1e-6,
                                          soft_max=16.0, description="m of the biased blend",
                                          update=_changed)
    live: bpy.props.BoolProperty(name="Live preview", default=True,
                                 description="Re-deform while the deformed curves are edited")


def wire_dict(obj, wire, index):
    """One wire of `obj`'s setup as a rig wire (curves in `obj`'s local coordinates)."""
    if wire.reference is None or wire.deformed is None:
        raise convert.SetupError(f"{obj.name}: wire {index} has no "
                                 f"{'reference' if wire.reference is None else 'deformed'} curve")
    w = {"reference": convert.curve_object_curve(wire.reference, obj),
         "deformed": convert.curve_object_curve(wire.deformed, obj),
         "radius": wire.radius}
    if wire.scale != 1.0:
        w["scale"] = wire.scale
    if wire.rotation != 1.0:
        w["rotation"] = wire.rotation
    if wire.falloff != "smooth":
        w["falloff"] = wire.falloff
    if wire.twist_keys.strip():
        try:
            w["twist_keys"] = json.loads(wire.twist_keys)
        except ValueError as e:
            raise convert.SetupError(f"{obj.name}: wire {index} twist keys: not JSON ({e})")
    return w


def wires_rig(obj):
    """The rig of `obj`'s Wires setup: one `wires` stage named "wires"."""
    s = obj.warpkit
    if len(s.wires) == 0:
        raise convert.SetupError(f"{obj.name}: no wires (add one with Add Wire)")
    stage = {"type": "wires", "name": STAGE_NAME,
             "wires": [wire_dict(obj, w, i) for i, w in enumerate(s.wires)]}
    if s.blend != "biased":
        stage["blend"] = s.blend
    if s.localization != 1.0:
        stage["localization"] = s.localization
    return {"deformers": [stage]}


def deformed_points(obj, index):
    """The deformed curve of wire `index` of `obj`, as the (K, 3) control points its rig CURVE
    has (what `set_deformed` takes)."""
    wire = obj.warpkit.wires[index]
    return convert.curve_object_curve(wire.deformed, obj)["points"]


def parse(obj, rig):
    """A rig dict built from the scene, parsed by warpkit exactly like a rig file; its messages
    name the mesh object where the CLI would name the file (`Sphere: deformers[0]…`)."""
    from . import wk
    return wk.module().Rig.from_json(json.dumps(rig), source_name=obj.name)


def register():
    bpy.utils.register_class(WarpkitWire)
    bpy.utils.register_class(WarpkitSettings)
    bpy.types.Object.warpkit = bpy.props.PointerProperty(type=WarpkitSettings)


def unregister():
    del bpy.types.Object.warpkit
    bpy.utils.unregister_class(WarpkitSettings)
    bpy.utils.unregister_class(WarpkitWire)
