"""Blender data to warpkit data: curves to rig CURVE objects, meshes to (N, 3) arrays.

No deformation math lives here: this module only re-expresses Blender's own curve definitions
(Bézier handles, NURBS order/weights/knot flags, poly points) as the rig format's CURVE
(docs/rig-format.md "CURVE"), exactly, and moves coordinates in and out of Blender in bulk.
"""

import numpy as np


class SetupError(ValueError):
    """A problem with the Blender scene itself (not a rig field): a missing object, a mesh
    without vertices, a curve with no spline. The message is one line."""


# --- meshes -------------------------------------------------------------------------------

def rest_positions(obj):
    """The undeformed vertex positions of mesh object `obj` in its local coordinates, (N, 3)
    float64: the basis (reference) shape key when the mesh has shape keys, else its vertices.
    \\throw SetupError for a mesh without vertices (the CLI's warning, here an error: there is
    nothing to deform)."""
    mesh = obj.data
    n = len(mesh.vertices)
    if n == 0:
        raise SetupError(f"{obj.name}: the mesh has no vertices")
    buf = np.empty(3 * n, dtype=np.float32)
    keys = mesh.shape_keys
    if keys is not None and keys.reference_key is not None:
        keys.reference_key.data.foreach_get("co", buf)
    else:
        mesh.vertices.foreach_get("co", buf)
    return buf.reshape(n, 3).astype(np.float64)


def write_positions(obj, positions, shape_key_name=None):
    """Writes (N, 3) positions into mesh object `obj`: into the shape key `shape_key_name`
    (created with a Basis first where the mesh has none, its value set to 1), or, with None,
    into the mesh's vertices (and its basis key, so the mesh shows them). Returns the key or
    None. Blender recomputes normals itself."""
    mesh = obj.data
    flat = np.ascontiguousarray(positions, dtype=np.float32).reshape(-1)
    if shape_key_name is None:
        mesh.vertices.foreach_set("co", flat)
        keys = mesh.shape_keys
        if keys is not None and keys.reference_key is not None:
            keys.reference_key.data.foreach_set("co", flat)
        mesh.update()
        return None
    keys = mesh.shape_keys
    if keys is None or keys.reference_key is None:
        obj.shape_key_add(name="Basis", from_mix=False)
        keys = mesh.shape_keys
    key = keys.key_blocks.get(shape_key_name)
    if key is None:
        key = obj.shape_key_add(name=shape_key_name, from_mix=False)
    key.data.foreach_set("co", flat)
    key.value = 1.0
    mesh.update()
    return key


def add_shape_key(obj, positions, name):
    """A new shape key (Blender makes the name unique: `name.001`…) holding `positions`."""
    mesh = obj.data
    if mesh.shape_keys is None:
        obj.shape_key_add(name="Basis", from_mix=False)
    key = obj.shape_key_add(name=name, from_mix=False)
    key.data.foreach_set("co", np.ascontiguousarray(positions, dtype=np.float32).reshape(-1))
    key.value = 1.0
    mesh.update()
    return key


# --- curves -------------------------------------------------------------------------------

def to_local(mesh_obj, curve_obj):
    """The affine map from `curve_obj`'s local coordinates to `mesh_obj`'s, as a (4, 4)
    float64 array. Affine maps carry Bézier and (rational) B-spline control points exactly: the
    transformed control points (weights unchanged) define the transformed curve."""
    m = np.array(mesh_obj.matrix_world, dtype=np.float64)
    c = np.array(curve_obj.matrix_world, dtype=np.float64)
    return np.linalg.solve(m, c)


def _transform(matrix, points):
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    return p @ matrix[:3, :3].T + matrix[:3, 3]


def _points_list(points):
    return [[float(x), float(y), float(z)] for x, y, z in points]


def nurbs_knots(points, order, endpoint, bezier, cyclic):
    """Blender's knot vector for a NURBS spline of `points` control points (Blender 3.4
    `bke::curves::nurbs::calculate_knots`, used by legacy curves too): inner knots repeated once
    (order − 1 times with the Bézier flag), the head repeated `order` times with the endpoint
    flag, and for cyclic splines `points + 2·order − 1` knots over the points followed by their
    first order − 1 again. Blender evaluates the spline on [knots[order − 1], knots[count]] with
    count = points (+ order − 1 when cyclic), the ordinary B-spline domain."""
    repeat_inner = order - 1 if bezier else 1
    head = (order - (1 if cyclic else 0)) if endpoint else (min(2, repeat_inner) if bezier else 1)
    tail = 2 * order - 1 if cyclic else (order if endpoint else 0)
    size = points + order + (order - 1 if cyclic else 0)
    knots = [0.0] * size
    current = 0.0
    offset = 1 if (endpoint and cyclic) else 0
    if offset:
        knots[0] = current
        current += 1.0
    r = head
    for i in range(offset, size - tail):
        knots[i] = current
        r -= 1
        if r == 0:
            current += 1.0
            r = repeat_inner
    tail_index = size - tail
    for i in range(tail):
        knots[tail_index + i] = current + (knots[i] - knots[0])
    return knots


def spline_curve(spline, matrix):
    """One Blender spline as a rig CURVE (a dict), its points mapped by the (4, 4) `matrix`:
    - BEZIER: each segment P_i, right handle of P_i, left handle of P_i+1, P_i+1 is one cubic
      Bézier span (a cyclic spline adds the segment from the last point back to the first).
      One segment is a rig `bezier` (parameter [0, 1]); more are a degree-3 `bspline` with every
      inner knot of multiplicity 3, knots 0, 0, 0, 0, 1, 1, 1, …, n, n, n, n (parameter [0, n]):
      the same piecewise cubic, C⁰ at the points like Blender's own.
    - NURBS: degree order − 1, Blender's knot vector (nurbs_knots), weights where any is not 1;
      a cyclic spline's first order − 1 points (and weights) repeated at the end, so the open
      B-spline with Blender's cyclic knots is Blender's curve.
    - POLY: a polyline (closed when cyclic).
    Too few points are not caught here: the rig parser reports them with its own message."""
    kind = spline.type
    if kind == 'BEZIER':
        bp = spline.bezier_points
        n = len(bp)
        co = np.empty(3 * n, dtype=np.float32)
        left = np.empty(3 * n, dtype=np.float32)
        right = np.empty(3 * n, dtype=np.float32)
        bp.foreach_get("co", co)
        bp.foreach_get("handle_left", left)
        bp.foreach_get("handle_right", right)
        co = _transform(matrix, co)
        left = _transform(matrix, left)
        right = _transform(matrix, right)
        if n < 2:
            return {"type": "bezier", "points": _points_list(co)}
        segments = n if spline.use_cyclic_u else n - 1
        pts = [co[0]]
        for i in range(segments):
            j = (i + 1) % n
            pts += [right[i], left[j], co[j]]
        if segments == 1:
            return {"type": "bezier", "points": _points_list(pts)}
        knots = [0.0] * 4
        for i in range(1, segments):
            knots += [float(i)] * 3
        knots += [float(segments)] * 4
        return {"type": "bspline", "degree": 3, "points": _points_list(pts), "knots": knots}
    pts4 = spline.points
    n = len(pts4)
    co = np.empty(4 * n, dtype=np.float32)
    pts4.foreach_get("co", co)
    co = co.reshape(n, 4).astype(np.float64)
    xyz = _transform(matrix, co[:, :3])
    if kind == 'POLY':
        curve = {"type": "polyline", "points": _points_list(xyz)}
        if spline.use_cyclic_u:
            curve["closed"] = True
        return curve
    if kind != 'NURBS':
        raise SetupError(f"unsupported spline type {kind}")
    order = int(spline.order_u)
    weights = co[:, 3].tolist()
    points = _points_list(xyz)
    cyclic = bool(spline.use_cyclic_u)
    if cyclic and n >= order:
        points += points[:order - 1]
        weights += weights[:order - 1]
    curve = {"type": "bspline", "degree": order - 1, "points": points,
             "knots": nurbs_knots(n, order, bool(spline.use_endpoint_u), bool(spline.use_bezier_u),
                                  cyclic)}
    if any(w != 1.0 for w in weights):
        curve["weights"] = weights
    return curve


def curve_object_curve(curve_obj, mesh_obj):
    """The rig CURVE of curve object `curve_obj` (its one spline) in `mesh_obj`'s local
    coordinates. \\throw SetupError when it is not a curve object or has not exactly one
    spline."""
    if curve_obj is None:
        raise SetupError("no curve object given")
    if curve_obj.type != 'CURVE':
        raise SetupError(f"{curve_obj.name}: not a curve object (type {curve_obj.type})")
    splines = curve_obj.data.splines
    if len(splines) != 1:
        raise SetupError(f"{curve_obj.name}: has {len(splines)} splines; a wire is one spline "
                         "(separate them into objects)")
    return spline_curve(splines[0], to_local(mesh_obj, curve_obj))
