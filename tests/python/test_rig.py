"""warpkit.Rig against the CLI and against closed forms: parsing and writing, stage properties
through the rig parser, apply/jacobian/inverse, bind/deform, arrays in and out, errors."""

import json
import math

import numpy as np
import pytest

import warpkit
from conftest import ROOT, cube_points, example_rigs, run_cli, wire_rig_json

# float32 in -> float32 out: issue 9's bound, 2^-22 of the bounding-box diagonal of the
# float64 result (the float64 result rounded to float32 is within 2^-24 of each coordinate's
# magnitude, well inside it for points near the origin).
FLOAT32_BOUND = 2.0 ** -22
# Central differences with step h on smooth warps of unit-size data: truncation O(h^2 |D'''|)
# plus rounding O(eps / h); 1e-6 covers both for h = 1e-5.
DIFFERENCE_TOLERANCE = 1e-6


def diagonal(points: np.ndarray) -> float:
    return float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))


# --- parsing, writing, stages --------------------------------------------------------------

def test_read_rig_and_to_json_equal_the_cli_canonical_writer(tmp_path):
    for name, text in example_rigs():
        path = tmp_path / "rig.json"
        path.write_text(text)
        rig = warpkit.read_rig(str(path))
        out = tmp_path / "canonical.json"
        result = run_cli("rig", "format", str(path), str(out))
        if result.returncode != 0:
            pytest.skip(f"`warpkit rig format` unavailable: {result.stderr}")
        assert rig.to_json() == out.read_text(), name
        assert warpkit.Rig.from_json(rig.to_json()).to_json() == rig.to_json(), name


def test_len_indexing_and_names(wire_rig):
    assert len(wire_rig) == 2
    assert wire_rig[0].type == "twist" and wire_rig[-1].type == "wires"
    assert wire_rig["w"].index == 1 and wire_rig["spin"].name == "spin"
    assert [s.type for s in wire_rig] == ["twist", "wires"]
    with pytest.raises(KeyError, match="nope"):
        wire_rig["nope"]
    with pytest.raises(IndexError):
        wire_rig[2]
    with pytest.raises(TypeError):
        wire_rig[1.0]


def test_stage_properties_read_the_rig_file_values(wire_rig):
    assert wire_rig["spin"].rate == 0.5
    assert wire_rig["spin"].axis == "z"
    wire = wire_rig["w"].wires[0]
    assert wire.radius == 0.6
    assert wire.reference.type == "bspline"
    np.testing.assert_array_equal(wire.reference.points[3], [0.0, 0.0, 1.0])
    assert len(wire_rig["w"].wires) == 1
    assert wire_rig["w"].radius == 0.6  # single-wire shortcut
    assert wire_rig["w"].enabled is True


def test_setting_a_property_changes_the_deformation_as_the_same_rig_file_does(wire_rig):
    points = cube_points(500)
    wire_rig["spin"].rate = 0.8
    wire_rig["w"].wires[0].radius = 0.2
    expected = json.loads(wire_rig_json())
    expected["deformers"][0]["rate"] = 0.8
    expected["deformers"][1]["wires"][0]["radius"] = 0.2
    from_file = warpkit.Rig.from_json(json.dumps(expected))
    np.testing.assert_array_equal(wire_rig.apply(points), from_file.apply(points))
    assert wire_rig.to_json() == from_file.to_json()
    wire_rig["w"].radius = 0.3  # the shortcut writes the wire
    assert wire_rig["w"].wires[0].radius == 0.3


def test_a_bad_value_gets_the_rig_file_message_and_changes_nothing(wire_rig, tmp_path):
    before = wire_rig.to_json()
    with pytest.raises(warpkit.InputError) as caught:
        wire_rig["w"].wires[0].radius = -1
    bad = json.loads(wire_rig_json())
    bad["deformers"][1]["wires"][0]["radius"] = -1
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(bad))
    result = run_cli("rig", "check", str(path))
    assert result.returncode == 1
    # Same message as the file's, the file name being the rig's ("<rig>" from from_json).
    assert str(caught.value) == result.stderr.strip().replace(str(path), "<rig>")
    assert caught.value.path == "deformers[1].wires[0].radius"
    assert caught.value.file == "<rig>" and caught.value.line is None
    assert isinstance(caught.value, ValueError)
    assert wire_rig.to_json() == before
    with pytest.raises(warpkit.InputError, match="deformers\\[0\\].axis"):
        wire_rig["spin"].axis = "w"
    with pytest.raises(warpkit.InputError, match="unknown field"):
        wire_rig["spin"].speed = 1.0
    assert wire_rig.to_json() == before


def test_enabled_and_name_are_settable(wire_rig):
    points = cube_points(100)
    wire_rig["spin"].enabled = False
    only_wire = warpkit.Rig.from_json(json.dumps(
        {"deformers": [json.loads(wire_rig_json())["deformers"][1]]}))
    np.testing.assert_array_equal(wire_rig.apply(points), only_wire.apply(points))
    wire_rig["spin"].name = "turn"
    assert wire_rig["turn"].enabled is False
    with pytest.raises(warpkit.InputError, match="already the name"):
        wire_rig["turn"].name = "w"


def test_set_deformed_equals_the_rig_with_those_points_and_keeps_the_binding(wire_rig):
    points = cube_points(2000)
    b = wire_rig.bind(points)
    moved = np.array([[0.0, 0.0, -1.0], [-0.3, 0.2, -0.3], [0.1, -0.2, 0.3], [0.0, 0.0, 1.0]])
    wire_rig["w"].set_deformed(0, moved)
    after = b.deform()
    assert b.rebound_stages == []  # R did not move: no rebind
    expected = json.loads(wire_rig_json())
    expected["deformers"][1]["wires"][0]["deformed"]["points"] = moved.tolist()
    np.testing.assert_array_equal(after, warpkit.Rig.from_json(json.dumps(expected)).apply(points))
    with pytest.raises(warpkit.InputError):
        wire_rig["w"].set_deformed(0, moved[:3])  # not the reference's structure
    with pytest.raises(ValueError, match="points"):
        wire_rig["w"].set_deformed(0, moved.ravel())


# --- apply against the CLI, float32, zero copy ---------------------------------------------

def test_apply_equals_warpkit_deform_bit_for_bit_on_every_example_rig(cli_deforms):
    checked = 0
    for run in cli_deforms:
        rig = warpkit.read_rig(run.rig_path)
        positions = warpkit.read_mesh(run.mesh_path).positions
        if run.returncode != 0:
            # The CLI refuses this rig on this mesh (a stage undefined there): so does Python.
            with pytest.raises(warpkit.InputError) as caught:
                warpkit.read_mesh(run.mesh_path).deform(rig)
            assert str(caught.value) == run.stderr, run.name
            continue
        expected = warpkit.read_mesh(run.out_path).positions
        moved = rig.apply(positions)
        if run.mesh_path.endswith(".ply"):  # stores float32: the CLI writes the rounded values
            moved = moved.astype(np.float32).astype(np.float64)
        np.testing.assert_array_equal(moved, expected, err_msg=run.name)
        checked += 1
    assert checked >= 20


def test_float32_in_float32_out_within_the_bound(wire_rig):
    for rig in [wire_rig, warpkit.read_rig(str(ROOT / "examples/meshes/bend_twist.json"))]:
        p32 = cube_points(3000, dtype=np.float32)
        result = rig.apply(p32)
        assert result.dtype == np.float32 and result.shape == p32.shape
        reference = rig.apply(p32.astype(np.float64))
        error = np.abs(result.astype(np.float64) - reference).max()
        assert error <= FLOAT32_BOUND * diagonal(reference)
        # C-contiguous float32 goes block by block, other layouts through one float64 buffer:
        # both are the float64 result rounded once.
        np.testing.assert_array_equal(result, reference.astype(np.float32))
        np.testing.assert_array_equal(rig.apply(np.asfortranarray(p32)), result)
        out32 = np.empty_like(p32)
        assert rig.apply(p32, out=out32) is out32
        np.testing.assert_array_equal(out32, result)
        inplace = p32.copy()
        assert rig.apply(inplace, out=inplace) is inplace
        np.testing.assert_array_equal(inplace, result)


def test_float32_of_one_global_warp_is_float32_arithmetic_within_the_bound():
    # A rig of one global warp hands C-contiguous float32 to the warp's float32 loop, which
    # computes in float32 (its angle in float64; docs/performance.md); other layouts go through
    # float64 and are rounded once. Both are within the bound of the float64 result, in place too.
    for text in ['{"deformers": [{"type": "twist", "axis": "z", "rate": 3.7}]}',
                 '{"deformers": [{"type": "bend", "axis": "y", "toward": "x", "rate": 0.6}]}',
                 '{"deformers": [{"type": "shear", "axis": "z", "direction": "x", "rate": 0.4}]}']:
        rig = warpkit.Rig.from_json(text)
        p32 = cube_points(5003, dtype=np.float32)  # not a multiple of any vector width
        reference = rig.apply(p32.astype(np.float64))
        bound = FLOAT32_BOUND * diagonal(reference)
        for result in (rig.apply(p32), rig.apply(np.asfortranarray(p32))):
            assert result.dtype == np.float32
            assert np.abs(result.astype(np.float64) - reference).max() <= bound, text
        inplace = p32.copy()
        assert rig.apply(inplace, out=inplace) is inplace
        np.testing.assert_array_equal(inplace, rig.apply(p32))


def test_out_is_written_without_a_copy(wire_rig):
    points = cube_points(1000)
    expected = wire_rig.apply(points)
    out = np.empty_like(points)
    result = wire_rig.apply(points, out=out)
    assert result is out and np.shares_memory(result, out)
    np.testing.assert_array_equal(out, expected)
    # out may be points: in place.
    inplace = points.copy()
    assert wire_rig.apply(inplace, out=inplace) is inplace
    np.testing.assert_array_equal(inplace, expected)
    # A float32 out, a strided out and strided points get the same numbers.
    out32 = np.empty(points.shape, np.float32)
    assert wire_rig.apply(points, out=out32) is out32
    np.testing.assert_array_equal(out32, expected.astype(np.float32))
    wide = np.zeros((1000, 6))
    strided = wide[:, ::2]
    wide[:, ::2] = points
    assert wire_rig.apply(strided, out=strided) is strided
    np.testing.assert_array_equal(strided, expected)
    np.testing.assert_array_equal(wire_rig.apply(np.asfortranarray(points)), expected)


def test_out_overlapping_points_partially_reads_the_points_first():
    rig = warpkit.read_rig(str(ROOT / "examples/meshes/bend_twist.json"))
    buffer = cube_points(101)
    expected = rig.apply(buffer[:100])
    result = rig.apply(buffer[:100], out=buffer[1:])
    np.testing.assert_array_equal(result, expected)


def test_wrong_shapes_and_dtypes_name_the_argument(wire_rig):
    with pytest.raises(ValueError, match="points: expected an \\(N, 3\\) array, got shape \\(4, 2\\)"):
        wire_rig.apply(np.zeros((4, 2)))
    with pytest.raises(ValueError, match="points"):
        wire_rig.apply(np.zeros(3))
    with pytest.raises(TypeError, match="points: expected a float64 or float32 array, got dtype int64"):
        wire_rig.apply(np.zeros((4, 3), dtype=np.int64))
    with pytest.raises(TypeError, match="points"):
        wire_rig.apply("not points")
    with pytest.raises(TypeError, match="points"):
        wire_rig.apply(None)
    with pytest.raises(ValueError, match="out: expected 4 rows"):
        wire_rig.apply(np.zeros((4, 3)), out=np.zeros((5, 3)))
    with pytest.raises(TypeError, match="out: expected a float64 or float32 array"):
        wire_rig.apply(np.zeros((4, 3)), out=np.zeros((4, 3), dtype=np.int32))
    with pytest.raises(TypeError, match="out: expected a numpy array"):
        wire_rig.apply(np.zeros((4, 3)), out=[[0, 0, 0]] * 4)
    frozen = np.zeros((4, 3))
    frozen.flags.writeable = False
    with pytest.raises(ValueError, match="out: the array is read-only"):
        wire_rig.apply(np.zeros((4, 3)), out=frozen)
    with pytest.raises(ValueError, match="points"):
        wire_rig.bind(np.zeros((4, 4)))
    assert wire_rig.apply(np.zeros((0, 3))).shape == (0, 3)


# --- jacobian, inverse --------------------------------------------------------------------

def test_jacobian_layout_against_central_differences(wire_rig):
    points = cube_points(50, seed=3) * 0.5
    j = wire_rig.jacobian(points)
    assert j.shape == (50, 3, 3) and j.dtype == np.float64
    h = 1e-5
    for c in range(3):
        step = np.zeros(3)
        step[c] = h
        column = (wire_rig.apply(points + step) - wire_rig.apply(points - step)) / (2 * h)
        # J[i, r, c] = dD_r/dp_c: column c of each matrix.
        np.testing.assert_allclose(j[:, :, c], column, atol=DIFFERENCE_TOLERANCE)
    np.testing.assert_array_equal(wire_rig.bind(points).jacobian(), j)


def test_inverse_round_trip_and_mask():
    rig = warpkit.Rig.from_json('{"deformers": [{"type": "twist", "axis": "z", "rate": 1.1},'
                                ' {"type": "taper", "axis": "z", "rate": -0.4, "range": [-1, 1]}]}')
    points = cube_points(200)
    q, has = rig.inverse(rig.apply(points))
    assert has.dtype == np.bool_ and has.shape == (200,) and has.all()
    # Newton-free closed forms: round trip to rounding (1e-12 of unit-size data).
    np.testing.assert_allclose(q, points, atol=1e-12)
    taper = warpkit.Rig.from_json('{"deformers": [{"type": "taper", "axis": "z", "rate": -1,'
                                  ' "range": [0, 2]}]}')
    q, has = taper.inverse(np.array([[0.5, 0.0, 1.5], [0.1, 0.0, 0.1]]))
    # scale 1 - z is 0 at z = 1 and negative beyond: no preimage for the first point there.
    direct = taper.apply(q[has])
    np.testing.assert_allclose(direct, np.array([[0.5, 0.0, 1.5], [0.1, 0.0, 0.1]])[has], atol=1e-12)
    assert np.isnan(q[~has]).all()


# --- bind / deform ------------------------------------------------------------------------

def test_bind_deform_reflects_edits_and_rebinds_only_what_changed(wire_rig):
    points = cube_points(3000)
    b = wire_rig.bind(points)
    assert len(b) == 3000 and b.rebound_stages == [1]
    np.testing.assert_array_equal(b.deform(), wire_rig.apply(points))
    assert b.rebound_stages == []
    wire_rig["w"].wires[0].scale = 1.5  # deform-time parameter: no rebind
    np.testing.assert_array_equal(b.deform(), wire_rig.apply(points))
    assert b.rebound_stages == []
    wire_rig["spin"].rate = 0.9  # changes the wire stage's input: rebind it
    np.testing.assert_array_equal(b.deform(), wire_rig.apply(points))
    assert b.rebound_stages == [1]
    wire_rig["w"].radius = 0.4  # bind-time parameter
    out = np.empty_like(points)
    assert b.deform(out=out) is out
    np.testing.assert_array_equal(out, wire_rig.apply(points))
    assert b.rebound_stages == [1]
    b32 = wire_rig.bind(points.astype(np.float32))
    assert b32.deform().dtype == np.float32


def test_progress_is_reported_from_this_thread(long_rig):
    import threading

    calls = []
    main = threading.get_ident()
    points = cube_points(100_000, seed=5)
    points /= np.linalg.norm(points, axis=1)[:, None]
    long_rig.bind(points, progress=lambda f, stage: calls.append((f, stage, threading.get_ident())))
    assert calls and all(t == main and stage == "binding" for _, stage, t in calls)
    fractions = [f for f, _, _ in calls]
    assert fractions == sorted(fractions) and fractions[-1] == 1.0


def test_an_exception_in_the_progress_callback_cancels_and_propagates(long_rig):
    points = cube_points(100_000, seed=6)

    def fail(fraction, stage):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        long_rig.bind(points, progress=fail)


def test_read_rig_errors_carry_file_and_path(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text('{"deformers": [{"type": "twist", "axis": "z", "rate": "fast"}]}')
    with pytest.raises(warpkit.InputError) as caught:
        warpkit.read_rig(str(path))
    assert caught.value.file == str(path)
    assert caught.value.path == "deformers[0].rate"
    assert str(caught.value) == run_cli("rig", "check", str(path)).stderr.strip()
    path.write_text('{"deformers": [\n  {"type": "twist",, }]}')
    with pytest.raises(warpkit.InputError) as caught:
        warpkit.read_rig(str(path))
    assert caught.value.line == 2 and caught.value.path is None
    with pytest.raises(warpkit.InputError, match="nowhere.json"):
        warpkit.read_rig(str(tmp_path / "nowhere.json"))
    with pytest.raises(warpkit.InputError) as caught:
        warpkit.Rig.from_json('{"deformers": [{"type": "spin"}]}')
    assert caught.value.file == "<rig>" and caught.value.path == "deformers[0].type"


def test_rig_copy_is_independent(wire_rig):
    copy = wire_rig.copy()
    copy["spin"].rate = 2.0
    assert wire_rig["spin"].rate == 0.5 and copy["spin"].rate == 2.0
    assert math.isclose(warpkit.Rig().apply(np.ones((1, 3)))[0, 0], 1.0)


def test_the_stage_level_shortcut_is_only_for_a_single_wire(long_rig):
    assert len(long_rig[0].wires) == 8
    with pytest.raises(AttributeError):
        long_rig[0].radius
    assert long_rig[0].wires[7].radius == 0.13
    assert "wires" in long_rig[0].field_names() and "wires" in dir(long_rig[0])
    assert long_rig[0]["wires"][0]["radius"] == 0.13
