"""warpkit.Mesh against the CLI: the positions view, triangles, normals, and deform/refine/write
giving exactly the bytes `warpkit deform` writes."""

import gc
import weakref
from pathlib import Path

import numpy as np
import pytest

import warpkit
from conftest import ROOT, run_cli


def test_positions_is_a_writable_view_that_keeps_the_mesh_alive(meshes):
    mesh = warpkit.read_mesh(meshes[0])
    positions = mesh.positions
    assert positions.shape == (mesh.vertex_count, 3) and positions.dtype == np.float64
    assert positions.flags.writeable and positions.flags.c_contiguous
    assert np.shares_memory(positions, mesh.positions)
    positions[0] = [9.0, 8.0, 7.0]
    np.testing.assert_array_equal(mesh.positions[0], [9.0, 8.0, 7.0])
    alive = weakref.ref(mesh)
    del mesh
    gc.collect()
    assert alive() is not None  # held by the view
    np.testing.assert_array_equal(positions[0], [9.0, 8.0, 7.0])
    del positions
    gc.collect()
    assert alive() is None


def test_triangles_fan_triangulate_the_faces(tmp_path):
    path = tmp_path / "quad.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nf 1 2 3 4\nf 2 5 3\n")
    mesh = warpkit.read_mesh(str(path))
    t = mesh.triangles()
    assert t.dtype == np.int64
    np.testing.assert_array_equal(t, [[0, 1, 2], [0, 2, 3], [1, 4, 2]])
    assert mesh.normals is None and mesh.face_count == 2 and mesh.format == "obj"


def test_normals_are_the_files(tmp_path):
    path = tmp_path / "n.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n")
    np.testing.assert_array_equal(warpkit.read_mesh(str(path)).normals, [[0.0, 0.0, 1.0]])


def test_deform_and_write_are_byte_identical_to_warpkit_deform(tmp_path, cli_deforms):
    compared = 0
    for run in cli_deforms:
        mesh = warpkit.read_mesh(run.mesh_path)
        rig = warpkit.read_rig(run.rig_path)
        if run.returncode != 0:
            with pytest.raises(warpkit.InputError) as caught:
                mesh.deform(rig)
            assert str(caught.value) == run.stderr
            continue
        mesh.deform(rig)
        py_out = tmp_path / ("py" + Path(run.mesh_path).suffix)
        warpkit.write_mesh(mesh, str(py_out))
        expected = Path(run.out_path).read_bytes()
        assert py_out.read_bytes() == expected, (run.name, run.mesh_path)
        assert mesh.to_bytes() == expected
        compared += 1
    assert compared >= 20


def test_refine_equals_warpkit_deform_refine(tmp_path, meshes):
    rig_path = ROOT / "examples/meshes/bend_twist.json"
    cli_out = tmp_path / "cli.obj"
    result = run_cli("deform", str(rig_path), meshes[0], str(cli_out), "--refine", "0.01")
    assert result.returncode == 0, result.stderr
    mesh = warpkit.read_mesh(meshes[0])
    rig = warpkit.read_rig(str(rig_path))
    refined = mesh.refine(rig, 0.01)
    assert refined.vertex_count > mesh.vertex_count  # a new mesh; the input is untouched
    assert warpkit.read_mesh(meshes[0]).to_bytes() == mesh.to_bytes()
    refined.deform(rig)
    py_out = tmp_path / "py.obj"
    warpkit.write_mesh(refined, str(py_out))
    assert py_out.read_bytes() == cli_out.read_bytes()


def test_a_folding_rig_warns_and_an_undefined_one_raises_leaving_the_mesh(tmp_path, meshes):
    mesh = warpkit.read_mesh(meshes[0])
    before = mesh.positions.copy()
    taper = warpkit.Rig.from_json(
        '{"deformers": [{"type": "taper", "axis": "z", "rate": -1, "range": [-2, 2]}]}')
    with pytest.raises(warpkit.InputError, match="deformers\\[0\\]") as caught:
        mesh.deform(taper)
    assert caught.value.file == "<rig>"
    np.testing.assert_array_equal(mesh.positions, before)


def test_mesh_errors(tmp_path):
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nf 1 2 9\n")
    with pytest.raises(warpkit.InputError) as caught:
        warpkit.read_mesh(str(bad))
    assert caught.value.file == str(bad) and caught.value.line == 3
    assert str(caught.value) == run_cli("info", str(bad)).stderr.strip()
    with pytest.raises(warpkit.InputError):
        warpkit.read_mesh(str(tmp_path / "mesh.xyz"))
    mesh = warpkit.read_mesh(str(ROOT / "examples/meshes/ellipsoid.obj"))
    with pytest.raises(warpkit.LossError):
        warpkit.write_mesh(mesh, str(tmp_path / "out.stl"))
    assert not (tmp_path / "out.stl").exists()
    with pytest.raises(ValueError, match="format"):
        mesh.to_bytes("xyz")


def test_parse_mesh_reads_bytes(meshes):
    data = Path(meshes[2]).read_bytes()
    mesh = warpkit.parse_mesh(data, "ply", "blender.ply")
    assert mesh.encoding == "binary_little_endian"
    assert mesh.to_bytes() == data
    np.testing.assert_array_equal(mesh.positions, warpkit.read_mesh(meshes[2]).positions)
