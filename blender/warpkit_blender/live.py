"""Live preview: one binding per mesh object, made by `object.warpkit_bind`, re-deformed by a
depsgraph handler whenever a deformed curve of the object's wires changes. The reference
curves are taken at bind time (Singh & Fiume: R is fixed when the wire is bound); moving a
deformed curve only re-evaluates W at the parameters found then, through `set_deformed` and
`Binding.deform` — no rebind. Bindings live in this Blender session (they are not saved in the
.blend file: Bind again after reopening it)."""

import bpy
import numpy as np
from bpy.app.handlers import persistent

from . import convert, setup, wk


class Live:
    """A bound mesh object: its rig (the Wires stage), the binding and reusable buffers."""

    def __init__(self, obj, rig, binding, count):
        self.name = obj.name
        self.pointer = obj.as_pointer()
        self.rig = rig
        self.binding = binding
        self.count = count
        self.out64 = np.empty((count, 3), dtype=np.float64)
        self.out32 = np.empty(3 * count, dtype=np.float32)
        self.error = ""
        self.structure = structure(obj)

    def deform_and_write(self, obj):
        """Re-deform through the binding and write the live shape key (foreach_set)."""
        self.binding.deform(out=self.out64)
        self.out32[:] = self.out64.reshape(-1)
        keys = obj.data.shape_keys
        key = keys.key_blocks.get(setup.LIVE_KEY) if keys is not None else None
        if key is None:
            convert.write_positions(obj, self.out64, setup.LIVE_KEY)
        else:
            key.data.foreach_set("co", self.out32)
            obj.data.update()


def structure(obj):
    """What a binding cannot follow by stage properties: the wires' curve objects and twist
    keys. When it changes, refresh() binds again."""
    return [(w.reference.name if w.reference else None, w.deformed.name if w.deformed else None,
             w.twist_keys) for w in obj.warpkit.wires]


_live = {}   # object name → Live
_busy = False


def bind(obj):
    """Binds `obj`'s Wires setup on its rest positions, writes the live shape key and keeps
    the binding. Raises before changing anything on bad input."""
    rig = setup.parse(obj, setup.wires_rig(obj))
    rest = convert.rest_positions(obj)
    binding = rig.bind(rest)
    entry = Live(obj, rig, binding, len(rest))
    entry.binding.deform(out=entry.out64)
    _live.pop(obj.name, None)
    convert.write_positions(obj, entry.out64, setup.LIVE_KEY)
    _live[obj.name] = entry
    return entry


def entry(obj):
    """The binding of `obj`, or None. A binding of another object of the same name (a file
    was loaded) or of a mesh whose vertex count changed since is dropped (Bind again)."""
    e = _live.get(obj.name)
    if e is not None and (e.pointer != obj.as_pointer() or len(obj.data.vertices) != e.count):
        _live.pop(obj.name, None)
        return None
    return e


def current(obj):
    """The binding of `obj` if it still matches the setup (the same curves and twist keys)."""
    e = entry(obj)
    return e if e is not None and e.structure == structure(obj) else None


def unbind(obj):
    _live.pop(obj.name, None)


def push_deformed(obj, e):
    """Copies the deformed curves of `obj`'s wires into the bound rig (set_deformed)."""
    stage = e.rig[setup.STAGE_NAME]
    for i in range(len(obj.warpkit.wires)):
        stage.set_deformed(i, np.asarray(setup.deformed_points(obj, i), dtype=np.float64))


def push_parameters(obj, e):
    """Copies radius, scale, rotation, falloff, twist keys, blend and localization from the
    panel into the bound rig's stage (the module validates them like the rig parser and
    rebinds only what the binding depends on)."""
    stage = e.rig[setup.STAGE_NAME]
    s = obj.warpkit
    for i, w in enumerate(s.wires):
        d = setup.wire_dict(obj, w, i)
        target = stage.wires[i]
        target.radius = d["radius"]
        target.scale = d.get("scale", 1.0)
        target.rotation = d.get("rotation", 1.0)
        target.falloff = d.get("falloff", "smooth")
    stage.blend = s.blend
    stage.localization = s.localization


def refresh(obj):
    """Re-deform a bound object after a change in its panel; errors go to the panel's status
    line (the previous shape stays)."""
    global _busy
    e = entry(obj)
    if e is None or _busy:
        return
    _busy = True
    try:
        if structure(obj) != e.structure:
            e = bind(obj)
        else:
            push_parameters(obj, e)
            push_deformed(obj, e)
            e.deform_and_write(obj)
        e.error = ""
    except (convert.SetupError,) + wk.input_error_types() as err:
        e.error = str(err).strip()
    finally:
        _busy = False


def _changed_ids(depsgraph):
    names = set()
    for u in depsgraph.updates:
        idb = u.id.original if u.id.original is not None else u.id
        if isinstance(idb, (bpy.types.Object, bpy.types.Curve)) and (
                u.is_updated_geometry or u.is_updated_transform):
            names.add((type(idb).__name__ == "Object", idb.name))
    return names


@persistent
def on_depsgraph_update(scene, depsgraph):
    """Re-deforms every bound object one of whose deformed curves changed (its points or its
    transform)."""
    global _busy
    if _busy or not _live:
        return
    changed = _changed_ids(depsgraph)
    if not changed:
        return
    _busy = True
    try:
        for name, e in list(_live.items()):
            obj = bpy.data.objects.get(name)
            if obj is None or obj.type != 'MESH' or entry(obj) is not e:
                _live.pop(name, None)
                continue
            if not obj.warpkit.live or e.structure != structure(obj):
                continue
            hit = any(w.deformed is not None and ((True, w.deformed.name) in changed or
                                                  (False, w.deformed.data.name) in changed)
                      for w in obj.warpkit.wires)
            if not hit:
                continue
            try:
                push_deformed(obj, e)
                e.deform_and_write(obj)
                e.error = ""
            except (convert.SetupError,) + wk.input_error_types() as err:
                e.error = str(err).strip()
    finally:
        _busy = False


@persistent
def on_load(_file):
    _live.clear()  # bindings belong to the objects of the file they were made in


def register():
    if on_depsgraph_update not in bpy.app.handlers.depsgraph_update_post:
        bpy.app.handlers.depsgraph_update_post.append(on_depsgraph_update)
    for handlers in (bpy.app.handlers.load_pre, bpy.app.handlers.load_factory_startup_post):
        if on_load not in handlers:
            handlers.append(on_load)


def unregister():
    if on_depsgraph_update in bpy.app.handlers.depsgraph_update_post:
        bpy.app.handlers.depsgraph_update_post.remove(on_depsgraph_update)
    for handlers in (bpy.app.handlers.load_pre, bpy.app.handlers.load_factory_startup_post):
        if on_load in handlers:
            handlers.remove(on_load)
    _live.clear()
