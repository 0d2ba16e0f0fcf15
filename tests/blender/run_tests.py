"""Tests of the Blender add-on, run inside Blender:

    WARPKIT_CLI=build/release/apps/warpkit/warpkit PYTHONPATH=build/release/python \
        blender -b --factory-startup --python tests/blender/run_tests.py

Each result is checked against something outside the add-on: `warpkit deform` (the CLI) on
meshes exported by Blender's own PLY exporter, Blender's own curve evaluation, the CLI's error
lines. Exits non-zero on any failure (ctest: blender.addon)."""

import json
import os
import subprocess
import sys
import tempfile
import traceback

import addon_utils
import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "blender"))
CLI = os.environ.get("WARPKIT_CLI", os.path.join(REPO, "build/release/apps/warpkit/warpkit"))
TMP = tempfile.mkdtemp(prefix="warpkit_blender_")

# Tolerances (named, with their reasons):
# The add-on and the CLI deform the same float32 positions in float64 and round to float32;
# Blender's shape-key mix (basis + 1·(key − basis)) adds at most a float32 rounding or two.
EXACT = 1e-6        # × bounding-box diagonal: the bound for add-on vs CLI
# Blender evaluates curves in float32; our float64 evaluation of the converted curve agrees to a
# few float32 ulps of the coordinates (≈ 1e-7 relative; 1e-5 absolute on unit-size curves).
CURVE_EVAL = 1e-5

import warpkit_blender  # noqa: E402
from warpkit_blender import convert  # noqa: E402


# --- helpers ------------------------------------------------------------------------------

def reset():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    addon_utils.enable("io_mesh_ply", default_set=True)


def export_ply(obj, path):
    """Blender's own PLY exporter, exactly: binary float32, no axis conversion (forward Y, up
    Z), no modifiers, no normals/UVs/colours. Returns the exported vertex order (Blender vertex
    index of each PLY vertex: the exporter emits vertices in face-loop order, first use)."""
    bpy.ops.object.select_all(action='DESELECT')
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj
    bpy.ops.export_mesh.ply(filepath=path, use_ascii=False, use_selection=True,
                            use_mesh_modifiers=False, use_normals=False, use_uv_coords=False,
                            use_colors=False, axis_forward='Y', axis_up='Z')
    order, seen = [], set()
    for poly in obj.data.polygons:
        for v in poly.vertices:
            if v not in seen:
                seen.add(v)
                order.append(v)
    return np.array(order)


def read_ply_positions(path):
    """x, y, z of a binary little-endian PLY whose vertex element holds exactly three floats."""
    data = open(path, "rb").read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode("ascii").split("\n")
    assert "format binary_little_endian 1.0" in header, header
    n = int(next(h for h in header if h.startswith("element vertex")).split()[2])
    props = []
    for h in header[header.index(next(h for h in header if h.startswith("element vertex"))) + 1:]:
        if not h.startswith("property"):
            break
        props.append(h)
    assert props == ["property float x", "property float y", "property float z"], props
    return np.frombuffer(data, dtype="<f4", count=3 * n, offset=end).reshape(n, 3).astype(np.float64)


def cli(*args, ok=True):
    r = subprocess.run([CLI, "-q", *args], capture_output=True, text=True)
    if ok and r.returncode != 0:
        raise AssertionError(f"warpkit {' '.join(args)} failed: {r.stderr}")
    return r


def cli_deform(rig_path, obj, name):
    ply = os.path.join(TMP, name + ".ply")
    out = os.path.join(TMP, name + "_out.ply")
    order = export_ply(obj, ply)
    cli("deform", rig_path, ply, out)
    positions = np.empty((len(obj.data.vertices), 3))
    positions[order] = read_ply_positions(out)
    return positions


def key_positions(obj, name):
    key = obj.data.shape_keys.key_blocks[name]
    buf = np.empty(3 * len(key.data), dtype=np.float32)
    key.data.foreach_get("co", buf)
    return buf.reshape(-1, 3).astype(np.float64)


def shown_positions(obj):
    """The positions Blender shows: the evaluated mesh (shape keys mixed)."""
    dg = bpy.context.evaluated_depsgraph_get()
    ev = obj.evaluated_get(dg)
    me = ev.to_mesh()
    buf = np.empty(3 * len(me.vertices), dtype=np.float32)
    me.vertices.foreach_get("co", buf)
    ev.to_mesh_clear()
    return buf.reshape(-1, 3).astype(np.float64)


def mesh_state(obj):
    """Everything an operator might change on a mesh object: positions, shape keys, setup."""
    me = obj.data
    buf = np.empty(3 * len(me.vertices), dtype=np.float32)
    me.vertices.foreach_get("co", buf)
    keys = [] if me.shape_keys is None else [
        (k.name, k.value, tuple(c for d in k.data for c in d.co)) for k in me.shape_keys.key_blocks]
    return (buf.tobytes(), keys, len(obj.warpkit.wires))


def assert_close(actual, expected, what):
    diag = float(np.linalg.norm(expected.max(axis=0) - expected.min(axis=0)))
    err = np.linalg.norm(actual - expected, axis=1)
    i = int(np.argmax(err))
    assert err[i] <= EXACT * diag, (
        f"{what}: vertex {i} off by {err[i]:.3g} ({err[i] / diag:.3g} of the diagonal): "
        f"{actual[i]} vs {expected[i]}")


def write(name, text):
    path = os.path.join(TMP, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def operator_error(call):
    """Runs an operator that must fail; returns its error line (Blender raises the ERROR report
    as RuntimeError("Error: …") when an operator is called from Python)."""
    try:
        call()
    except RuntimeError as e:
        msg = str(e).strip()
        assert msg.startswith("Error: "), msg
        return msg[len("Error: "):]
    raise AssertionError("the operator did not report an error")


def uv_sphere(name="Sphere", location=(0, 0, 0)):
    bpy.ops.mesh.primitive_uv_sphere_add(segments=32, ring_count=16, radius=1.0, location=location)
    obj = bpy.context.active_object
    obj.name = name
    return obj


def bezier_curve(name, points, handles):
    """A curve object with one Bézier spline: points[i] with left/right handles handles[i]."""
    cu = bpy.data.curves.new(name, 'CURVE')
    cu.dimensions = '3D'
    sp = cu.splines.new('BEZIER')
    sp.bezier_points.add(len(points) - 1)
    for bp, p, (hl, hr) in zip(sp.bezier_points, points, handles):
        bp.handle_left_type = bp.handle_right_type = 'FREE'
        bp.co, bp.handle_left, bp.handle_right = p, hl, hr
    obj = bpy.data.objects.new(name, cu)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def wire_curves(offset=(0.0, 0.0, 0.0)):
    """A reference Bézier wire through the sphere and a deformed copy pulled up in the middle."""
    pts = [(-1.2, 0.0, 0.7), (0.0, 0.1, 0.9), (1.2, 0.0, 0.7)]
    hs = [((-1.6, 0, 0.7), (-0.8, 0, 0.8)), ((-0.4, 0.1, 0.9), (0.4, 0.1, 0.9)),
          ((0.8, 0, 0.8), (1.6, 0, 0.7))]
    ref = bezier_curve("WireRef", pts, hs)
    up = np.array([0.0, 0.3, 0.5]) + np.array(offset)
    dpts = [tuple(np.array(p) + up * (i == 1)) for i, p in enumerate(pts)]
    dhs = [tuple(tuple(np.array(h) + up * (i == 1)) for h in pair) for i, pair in enumerate(hs)]
    dfm = bezier_curve("WireDef", dpts, dhs)
    return ref, dfm


# --- independent curve evaluation (for the conversion test) -------------------------------

def de_boor(curve, u):
    """A rig CURVE evaluated by the textbook Cox–de Boor recursion in homogeneous coordinates
    (NURBS Book A2.2/A4.1), independent of warpkit and of Blender."""
    pts = np.array(curve["points"], dtype=np.float64)
    if curve["type"] == "bezier":
        p = len(pts) - 1
        knots = [0.0] * (p + 1) + [1.0] * (p + 1)
    else:
        p = curve.get("degree", 3)
        knots = curve["knots"]
    w = np.array(curve.get("weights", [1.0] * len(pts)))
    n = len(pts)

    def basis(i, k, t):
        if k == 0:
            last = knots[i + 1] == knots[n] and t == knots[n]
            return 1.0 if (knots[i] <= t < knots[i + 1]) or (last and knots[i] < knots[i + 1]) else 0.0
        a = 0.0 if knots[i + k] == knots[i] else (t - knots[i]) / (knots[i + k] - knots[i]) * basis(i, k - 1, t)
        b = 0.0 if knots[i + k + 1] == knots[i + 1] else (knots[i + k + 1] - t) / (knots[i + k + 1] - knots[i + 1]) * basis(i + 1, k - 1, t)
        return a + b
    nb = np.array([basis(i, p, u) for i in range(n)]) * w
    return (nb @ pts) / nb.sum()


def domain(curve):
    if curve["type"] == "bezier":
        return 0.0, 1.0
    p, k = curve.get("degree", 3), curve["knots"]
    return k[p], k[len(curve["points"])]


def blender_curve_points(obj):
    dg = bpy.context.evaluated_depsgraph_get()
    ev = obj.evaluated_get(dg)
    me = ev.to_mesh()
    pts = np.array([tuple(v.co) for v in me.vertices])
    ev.to_mesh_clear()
    return pts


# --- tests --------------------------------------------------------------------------------

def test_twist_matches_cli():
    reset()
    obj = uv_sphere()
    rig = write("twist.json", json.dumps({"deformers": [
        {"type": "twist", "axis": "z", "origin": [0.1, 0, 0], "rate": 1.3, "range": [-0.8, 0.9]}]}))
    expected = cli_deform(rig, obj, "twist_sphere")
    bpy.ops.object.warpkit_apply_rig(filepath=rig, as_shape_key=True)
    assert obj.data.shape_keys.key_blocks.keys() == ["Basis", "twist"], obj.data.shape_keys.key_blocks.keys()
    assert_close(key_positions(obj, "twist"), expected, "twist shape key vs warpkit deform")
    assert_close(shown_positions(obj), expected, "twist as Blender shows it vs warpkit deform")
    # The global-warp operator with the same parameters gives the same key.
    bpy.ops.object.warpkit_twist(axis='z', origin=(0.1, 0, 0), rate=1.3, use_range=True,
                                 range=(-0.8, 0.9))
    assert_close(key_positions(obj, "twist"), expected, "warpkit_twist operator vs warpkit deform")
    # Into the mesh itself (as_shape_key=False) on a second sphere.
    obj2 = uv_sphere("Sphere2")
    bpy.ops.object.warpkit_apply_rig(filepath=rig, as_shape_key=False)
    assert obj2.data.shape_keys is None
    buf = np.empty(3 * len(obj2.data.vertices), dtype=np.float32)
    obj2.data.vertices.foreach_get("co", buf)
    assert_close(buf.reshape(-1, 3).astype(np.float64), expected, "twist into the mesh")


def test_global_warp_operators_match_cli():
    reset()
    cases = [("taper", dict(axis='y', rate=-0.3, use_range=True, range=(-1, 1)),
              {"type": "taper", "axis": "y", "rate": -0.3, "range": [-1, 1]}),
             ("bend", dict(axis='z', toward='x', rate=0.6),
              {"type": "bend", "axis": "z", "toward": "x", "rate": 0.6}),
             ("shear", dict(axis='z', direction='y', rate=0.4, origin=(0, 0, 0.5)),
              {"type": "shear", "axis": "z", "direction": "y", "rate": 0.4, "origin": [0, 0, 0.5]})]
    for kind, params, stage in cases:
        obj = uv_sphere(f"S_{kind}")
        rig = write(f"{kind}.json", json.dumps({"deformers": [stage]}))
        expected = cli_deform(rig, obj, f"{kind}_sphere")
        getattr(bpy.ops.object, f"warpkit_{kind}")(**params)
        assert_close(key_positions(obj, kind), expected, f"warpkit_{kind} vs warpkit deform")


def test_path_operator_matches_cli():
    reset()
    bpy.ops.mesh.primitive_cylinder_add(vertices=16, radius=0.2, depth=2.0, rotation=(0, 1.5707963267948966, 0))
    obj = bpy.context.active_object
    bpy.ops.object.transform_apply(rotation=True)
    path = bezier_curve("PathCurve", [(-1, 0, 0), (1, 0.5, 0.5)],
                        [((-1.5, 0, 0), (0, 0, 0)), ((0.5, 0.5, 0), (1.5, 0.5, 1))])
    curve = convert.curve_object_curve(path, obj)
    rig = write("path.json", json.dumps({"deformers": [
        {"type": "path", "curve": curve, "axis": "x", "origin": [-1, 0, 0],
         "twist_keys": [[0, 0], [1, 1.0]]}]}))
    expected = cli_deform(rig, obj, "path_cylinder")
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    bpy.ops.object.warpkit_path(curve="PathCurve", axis='x', origin=(-1, 0, 0),
                                twist_keys="[[0, 0], [1, 1.0]]")
    assert_close(key_positions(obj, "path"), expected, "warpkit_path vs warpkit deform")


def test_curve_conversion_matches_blender_evaluation():
    """Bézier (open, cyclic), NURBS (endpoint, Bézier flag, cyclic, rational) and poly splines,
    converted to rig CURVEs, evaluated independently, lie where Blender's own evaluation puts
    them (the evaluated curve's vertices, at Blender's uniform parameters)."""
    reset()
    mesh = uv_sphere()
    rng = np.random.default_rng(7)
    cases = []
    for cyclic in (False, True):
        obj = bezier_curve(f"Bez{cyclic}", [tuple(rng.normal(size=3)) for _ in range(4)],
                           [(tuple(rng.normal(size=3)), tuple(rng.normal(size=3))) for _ in range(4)])
        obj.data.splines[0].use_cyclic_u = cyclic
        cases.append(obj)
    for order, endpoint, bez, cyclic, n in [(4, False, False, False, 6), (4, True, False, False, 6),
                                           (3, False, True, False, 5), (4, False, False, True, 6),
                                           (5, True, False, False, 7), (2, False, False, True, 5),
                                           (3, True, True, False, 7)]:
        cu = bpy.data.curves.new(f"N{order}{endpoint}{bez}{cyclic}", 'CURVE')
        cu.dimensions = '3D'
        sp = cu.splines.new('NURBS')
        sp.points.add(n - 1)
        for i, p in enumerate(sp.points):
            p.co = (*rng.normal(size=3), float(rng.uniform(0.5, 2.0)))
        sp.order_u, sp.use_endpoint_u, sp.use_bezier_u, sp.use_cyclic_u = order, endpoint, bez, cyclic
        obj = bpy.data.objects.new(cu.name, cu)
        bpy.context.scene.collection.objects.link(obj)
        cases.append(obj)
    for cyclic in (False, True):
        cu = bpy.data.curves.new(f"Poly{cyclic}", 'CURVE')
        cu.dimensions = '3D'
        sp = cu.splines.new('POLY')
        sp.points.add(4)
        for p in sp.points:
            p.co = (*rng.normal(size=3), 1.0)
        sp.use_cyclic_u = cyclic
        obj = bpy.data.objects.new(cu.name, cu)
        bpy.context.scene.collection.objects.link(obj)
        cases.append(obj)
    # A transform on the curve object is carried into the mesh's local coordinates.
    cases[0].location = (0.5, -0.2, 0.3)
    cases[0].rotation_euler = (0.3, 0.2, 0.1)
    mesh.scale = (2.0, 1.0, 1.0)
    bpy.context.view_layer.update()
    for obj in cases:
        curve = convert.curve_object_curve(obj, mesh)
        blender = blender_curve_points(obj)
        to_mesh_local = np.linalg.solve(np.array(mesh.matrix_world), np.array(obj.matrix_world))
        blender = blender @ to_mesh_local[:3, :3].T + to_mesh_local[:3, 3]
        sp = obj.data.splines[0]
        count = len(blender)
        if sp.type == 'POLY':
            params = np.arange(len(sp.points), dtype=float)
            assert curve["type"] == "polyline" and curve.get("closed", False) == sp.use_cyclic_u
            ours = np.array(curve["points"])[params.astype(int)]
        else:
            closed = sp.use_cyclic_u
            lo, hi = domain(curve)
            params = lo + (hi - lo) * np.arange(count) / (count - (0 if closed else 1))
            ours = np.array([de_boor(curve, u) for u in params])
        err = np.abs(ours - blender).max()
        assert err <= CURVE_EVAL, f"{obj.name}: converted curve off Blender's by {err:.3g}"


def setup_wires():
    obj = uv_sphere()
    ref, dfm = wire_curves()
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.warpkit_wires_add(reference=ref.name, deformed=dfm.name, radius=0.7,
                                     scale=1.2, rotation=0.8, falloff='smoothstep')
    return obj, ref, dfm


def test_wires_export_matches_cli():
    reset()
    obj, ref, dfm = setup_wires()
    w = obj.warpkit.wires[0]
    assert (w.reference, w.deformed, round(w.radius, 6), w.falloff) == (ref, dfm, 0.7, "smoothstep")
    bpy.ops.object.warpkit_bind()
    shown = key_positions(obj, "warpkit wires")
    rest = convert.rest_positions(obj)
    assert np.abs(shown - rest).max() > 0.05, "the wire moved nothing"
    rig = os.path.join(TMP, "wires.json")
    bpy.ops.object.warpkit_export_rig(filepath=rig)
    exported = json.load(open(rig))
    assert exported["deformers"][0]["type"] == "wires", exported
    expected = cli_deform(rig, obj, "wires_sphere")
    assert_close(shown, expected, "wires live key vs exported rig through warpkit deform")
    assert_close(shown_positions(obj), expected, "wires as shown vs warpkit deform")
    bpy.ops.object.warpkit_bake()
    assert_close(key_positions(obj, "warpkit bake"), expected, "baked key vs warpkit deform")


def test_editing_deformed_curve_updates_shape_key():
    reset()
    obj, ref, dfm = setup_wires()
    bpy.ops.object.warpkit_bind()
    from warpkit_blender import live
    binding = live.entry(obj).binding
    before = key_positions(obj, "warpkit wires")
    bp = dfm.data.splines[0].bezier_points[1]
    bp.co = (bp.co[0], bp.co[1] - 0.5, bp.co[2] + 0.2)       # an edit, as in the viewport
    bp.handle_left = (bp.handle_left[0], bp.handle_left[1] - 0.5, bp.handle_left[2] + 0.2)
    bpy.context.view_layer.update()                          # runs the depsgraph handler
    after = key_positions(obj, "warpkit wires")
    assert np.abs(after - before).max() > 0.01, "the shape key did not follow the curve"
    assert live.entry(obj).binding is binding, "the edit made a new binding"
    assert list(binding.rebound_stages) == [], f"the edit rebound {list(binding.rebound_stages)}"
    rig = os.path.join(TMP, "wires_edited.json")
    bpy.ops.object.warpkit_export_rig(filepath=rig)
    assert_close(after, cli_deform(rig, obj, "wires_edited"), "after the edit vs warpkit deform")
    # Moving the deformed curve object (its transform) is an edit of W too.
    dfm.location = (0.0, 0.0, 0.15)
    bpy.context.view_layer.update()
    moved = key_positions(obj, "warpkit wires")
    assert np.abs(moved - after).max() > 0.01, "the shape key did not follow the moved curve"
    bpy.ops.object.warpkit_export_rig(filepath=rig)
    assert_close(moved, cli_deform(rig, obj, "wires_moved"), "after the move vs warpkit deform")
    # An edit in the curve's Edit Mode (Blender's edit copy of the splines) is followed too.
    bpy.ops.object.select_all(action='DESELECT')
    dfm.select_set(True)
    bpy.context.view_layer.objects.active = dfm
    bpy.ops.object.mode_set(mode='EDIT')
    bp = dfm.data.splines[0].bezier_points[1]
    bp.co = (bp.co[0] + 0.2, bp.co[1], bp.co[2] + 0.1)
    bpy.context.view_layer.update()
    edited = key_positions(obj, "warpkit wires")
    assert np.abs(edited - moved).max() > 0.01, "the shape key did not follow the Edit Mode edit"
    bpy.ops.object.mode_set(mode='OBJECT')
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.warpkit_export_rig(filepath=rig)
    assert_close(edited, cli_deform(rig, obj, "wires_editmode"), "after the Edit Mode edit vs warpkit deform")
    assert live.entry(obj).binding is binding, "an edit made a new binding"
    assert list(binding.rebound_stages) == [], f"an edit rebound {list(binding.rebound_stages)}"


def test_bad_inputs_report_and_change_nothing():
    reset()
    sphere = uv_sphere()
    ply = os.path.join(TMP, "bad_sphere.ply")
    export_ply(sphere, ply)
    before = mesh_state(sphere)

    def cli_line(rig_path):
        r = cli("deform", rig_path, ply, os.path.join(TMP, "never.ply"), ok=False)
        assert r.returncode == 1, r
        return r.stderr.strip()

    # A missing rig file and a malformed one: the CLI's exact line.
    for name, text in (("missing.json", None),
                       ("malformed.json", '{"deformers": [{"type": "twist", "axis": "z", "rate": "fast"}]}'),
                       ("syntax.json", '{"deformers": [}'),
                       ("unknown.json", '{"deformers": [{"type": "twirl"}]}')):
        path = os.path.join(TMP, name) if text is None else write(name, text)
        msg = operator_error(lambda: bpy.ops.object.warpkit_apply_rig(filepath=path))
        assert msg == cli_line(path), f"{name}: add-on says {msg!r}, CLI {cli_line(path)!r}"
        assert mesh_state(sphere) == before, f"{name}: the mesh changed"

    # A Wires setup whose deformed curve has too few points: the rig parser's message, the same
    # the CLI gives for the rig the setup would export.
    ref, _ = wire_curves()
    short = bezier_curve("Short", [(0, 0, 0)], [((-0.1, 0, 0), (0.1, 0, 0))])
    bpy.context.view_layer.objects.active = sphere
    msg = operator_error(lambda: bpy.ops.object.warpkit_wires_add(reference=ref.name, deformed=short.name))
    from warpkit_blender import setup as wsetup
    sphere.warpkit.wires.add()
    sphere.warpkit.wires[0].reference, sphere.warpkit.wires[0].deformed = ref, short
    rig_path = write("short.json", json.dumps(wsetup.wires_rig(sphere)))
    sphere.warpkit.wires.remove(0)
    expected = cli_line(rig_path)
    assert msg.split(": ", 1)[1] == expected.split(": ", 1)[1], (msg, expected)
    assert mesh_state(sphere) == before, "too few points: the mesh changed"
    # A poly and a NURBS curve with too few points.
    for kind, count in (('POLY', 1), ('NURBS', 1)):
        cu = bpy.data.curves.new(f"Few{kind}", 'CURVE')
        sp = cu.splines.new(kind)
        sp.points.add(count - 1)
        few = bpy.data.objects.new(cu.name, cu)
        bpy.context.scene.collection.objects.link(few)
        operator_error(lambda: bpy.ops.object.warpkit_wires_add(reference=few.name, deformed=few.name))
        operator_error(lambda: bpy.ops.object.warpkit_path(curve=few.name))
        assert mesh_state(sphere) == before, f"{kind} with too few points: the mesh changed"
    # Bind and bake without wires, export to a directory that does not exist.
    for call in (bpy.ops.object.warpkit_bind, bpy.ops.object.warpkit_bake,
                 lambda: bpy.ops.object.warpkit_export_rig(filepath=os.path.join(TMP, "no/dir.json"))):
        operator_error(call)
        assert mesh_state(sphere) == before, "no wires: the mesh changed"

    # A mesh without vertices: the CLI's warning line, here an error.
    empty = bpy.data.objects.new("Empty", bpy.data.meshes.new("Empty"))
    bpy.context.scene.collection.objects.link(empty)
    bpy.ops.object.select_all(action='DESELECT')
    empty.select_set(True)
    bpy.context.view_layer.objects.active = empty
    twist = write("ok_twist.json", '{"deformers": [{"type": "twist", "axis": "z", "rate": 1}]}')
    msg = operator_error(lambda: bpy.ops.object.warpkit_apply_rig(filepath=twist))
    empty_ply = os.path.join(TMP, "empty.ply")
    with open(empty_ply, "wb") as f:
        f.write(b"ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\n"
                b"property float y\nproperty float z\nend_header\n")
    r = subprocess.run([CLI, "deform", twist, empty_ply, os.path.join(TMP, "empty_out.ply")],
                       capture_output=True, text=True)
    cli_warning = r.stderr.strip().split("warpkit: warning: ", 1)[1]
    assert msg.split(": ", 1)[1] == cli_warning.split(": ", 1)[1], (msg, cli_warning)
    assert msg == "Empty: the mesh has no vertices", msg
    ref2, dfm2 = wire_curves()
    empty.warpkit.wires.add()
    empty.warpkit.wires[0].reference, empty.warpkit.wires[0].deformed = ref2, dfm2
    assert operator_error(bpy.ops.object.warpkit_bind) == msg
    assert operator_error(bpy.ops.object.warpkit_bake) == msg
    assert empty.data.shape_keys is None and len(empty.data.vertices) == 0


ZIP_CHECK = """
import addon_utils, bpy, os, sys
bpy.ops.preferences.addon_install(filepath=sys.argv[-1])
addon_utils.enable("warpkit_blender", default_set=True)
import warpkit
assert os.path.realpath(warpkit.__file__).startswith(os.path.realpath(os.environ["BLENDER_USER_SCRIPTS"])), warpkit.__file__
bpy.ops.mesh.primitive_uv_sphere_add()
bpy.ops.object.warpkit_twist(axis='z', rate=1.0)
assert bpy.context.active_object.data.shape_keys.key_blocks.keys() == ["Basis", "twist"]
print("ZIP OK")
"""


def test_zip_installs():
    """`make blender-addon`'s zip installs through Preferences ▸ Add-ons ▸ Install (the same
    operator), enables, and runs on the module it carries (no PYTHONPATH), in a fresh Blender
    with its own user scripts folder."""
    zip_path = os.environ.get("WARPKIT_BLENDER_ZIP")
    if not zip_path:
        print("SKIP test_zip_installs (WARPKIT_BLENDER_ZIP not set)")
        return
    assert os.path.isfile(zip_path), f"{zip_path}: no zip (make blender-addon)"
    env = dict(os.environ, BLENDER_USER_SCRIPTS=os.path.join(TMP, "user_scripts"))
    env.pop("PYTHONPATH", None)
    r = subprocess.run([bpy.app.binary_path, "-b", "--factory-startup", "--python-exit-code", "1",
                        "--python-expr", ZIP_CHECK, "--", zip_path],
                       capture_output=True, text=True, env=env, timeout=120)
    assert r.returncode == 0 and "ZIP OK" in r.stdout, r.stdout[-2000:] + r.stderr[-2000:]


TESTS = [v for k, v in list(globals().items()) if k.startswith("test_")]
# `blender … --python run_tests.py -- NAME…` runs only the tests whose names contain a NAME.
_ONLY = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
if _ONLY:
    TESTS = [t for t in TESTS if any(o in t.__name__ for o in _ONLY)]


def main():
    warpkit_blender.register()
    failures = 0
    for test in TESTS:
        try:
            test()
            print(f"PASS {test.__name__}")
        except Exception:  # noqa: BLE001 - every failure is reported and counted
            failures += 1
            print(f"FAIL {test.__name__}")
            traceback.print_exc()
    print(f"{len(TESTS) - failures}/{len(TESTS)} passed")
    sys.stdout.flush()
    os._exit(1 if failures else 0)  # Blender's own exit code would be 0


if __name__ == "__main__":
    main()
