"""warpkit.dask on a LocalCluster of two worker processes on 127.0.0.1 (docs/scale-out.md):
frames equal `warpkit animate`'s files byte for byte, a worker killed mid-run still gives every
frame and no partial file, chunked points equal rig.apply bit for bit. Every wait is bounded."""

import json
import logging
import os
from pathlib import Path

import numpy as np
import pytest

import warpkit
from conftest import ROOT, cube_points, run_cli

pytestmark = pytest.mark.filterwarnings("ignore:make_current is deprecated:DeprecationWarning")

distributed = pytest.importorskip("distributed")
da = pytest.importorskip("dask.array")
import warpkit.dask as wdask  # noqa: E402

# Seconds any one wait may take: far above the few seconds each takes on a busy 2-core machine,
# so a hang fails the test instead of the CI job.
WAIT_S = 90
MESH = str(ROOT / "examples/meshes/ellipsoid.obj")
FRAMES = range(1, 25)  # `--frames 1:24`
FPS = 30

# A twist winding up (rebinding the wires stage after it every frame) and a wire whose middle
# point is pulled out and back: a rig with a bound stage and tracks of numbers and of points.
ANIMATED_RIG = json.dumps({"deformers": [
    {"type": "twist", "axis": "z", "rate": {"keys": [[0, 0], [0.8, 0.6]], "interp": "smooth"}},
    {"type": "wires", "wires": [{
        "radius": 0.8,
        "reference": {"type": "bspline", "degree": 3,
                      "points": [[0, 0, -2], [0, 0, -0.7], [0, 0, 0.7], [0, 0, 2]]},
        "deformed": {"type": "bspline", "degree": 3, "points": [
            [0, 0, -2],
            {"keys": [[0, [0, 0, -0.7]], [0.5, [0.5, 0.1, -0.7]], [0.8, [0.2, 0, -0.7]]]},
            [{"keys": [[0, 0], [0.8, 0.4]]}, 0, 0.7],
            [0, 0, 2]]}}]}]})


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """(client, armed): two worker processes, one thread each; `armed` is the file whose
    presence makes the next worker to write a frame kill itself (warpkit.dask's test hook)."""
    armed = tmp_path_factory.mktemp("hook") / "kill-armed"
    with distributed.LocalCluster(
            n_workers=2, processes=True, host="127.0.0.1", threads_per_worker=1,
            dashboard_address=None, silence_logs=logging.CRITICAL,
            env={wdask._KILL_HOOK: str(armed)}) as local, \
            distributed.Client(local, timeout=WAIT_S) as client:
        client.wait_for_workers(2, timeout=WAIT_S)
        yield client, armed


@pytest.fixture(scope="module")
def rig_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("rig") / "pull.json"
    path.write_text(ANIMATED_RIG)
    return path


@pytest.fixture(scope="module")
def cli_frames(tmp_path_factory, rig_path):
    """{name: bytes} of `warpkit animate RIG ellipsoid.obj DIR/frame_%04d.obj --frames 1:24`."""
    out = tmp_path_factory.mktemp("cli")
    result = run_cli("animate", str(rig_path), MESH, str(out / "frame_%04d.obj"),
                     "--frames", "1:24", "--fps", str(FPS))
    assert result.returncode == 0, result.stderr
    return {p.name: p.read_bytes() for p in out.iterdir()}


def frame_names():
    return [f"frame_{f:04d}.obj" for f in FRAMES]


def test_frames_equal_warpkit_animate_byte_for_byte(cluster, rig_path, cli_frames, tmp_path):
    client, _ = cluster
    assert sorted(cli_frames) == frame_names()
    assert cli_frames["frame_0001.obj"] != cli_frames["frame_0024.obj"]  # the rig does move
    paths = wdask.animate(warpkit.read_animated_rig(str(rig_path)), MESH, FRAMES,
                          str(tmp_path / "frame_%04d.obj"), client, fps=FPS, timeout=WAIT_S)
    assert paths == [str(tmp_path / n) for n in frame_names()]
    assert sorted(os.listdir(tmp_path)) == frame_names()
    for name in frame_names():
        assert (tmp_path / name).read_bytes() == cli_frames[name], name


def test_a_worker_killed_mid_run_still_gives_every_frame_and_no_partial_file(
        cluster, rig_path, cli_frames, tmp_path):
    client, armed = cluster
    out = tmp_path / "out"
    out.mkdir()
    armed.write_text("")
    paths = wdask.animate(warpkit.read_animated_rig(str(rig_path)), MESH, FRAMES,
                          str(out / "frame_%04d.obj"), client, fps=FPS, partitions=2,
                          timeout=WAIT_S)
    # A worker killed itself after its first frame, its partition half done, and Dask ran
    # that partition again elsewhere.
    assert not armed.exists() and Path(f"{armed}.fired").exists()
    assert paths == [str(out / n) for n in frame_names()]
    assert sorted(os.listdir(out)) == frame_names()  # no temporary .NAME.warpkit-* file left
    for name in frame_names():
        assert (out / name).read_bytes() == cli_frames[name], name
    client.wait_for_workers(2, timeout=WAIT_S)  # the nanny restarted it


def test_a_worker_error_reaches_the_client_with_its_file(cluster, rig_path, tmp_path):
    client, _ = cluster
    missing = str(tmp_path / "no_such_mesh.obj")
    with pytest.raises(warpkit.InputError) as error:
        wdask.animate(warpkit.read_animated_rig(str(rig_path)), missing, FRAMES,
                      str(tmp_path / "f_%d.obj"), client, timeout=WAIT_S)
    assert error.value.file == missing and "cannot open" in str(error.value)
    assert os.listdir(tmp_path) == []


def test_bad_arguments_fail_before_any_task(cluster, rig_path, tmp_path):
    client, _ = cluster
    rig = warpkit.read_animated_rig(str(rig_path))
    with pytest.raises(warpkit.InputError, match="frame number"):
        wdask.animate(rig, MESH, FRAMES, str(tmp_path / "frame.obj"), client)
    with pytest.raises(warpkit.InputError, match="frame_1.xyz"):
        wdask.animate(rig, MESH, FRAMES, str(tmp_path / "frame_%d.xyz"), client)
    with pytest.raises(ValueError, match="twice"):
        wdask.animate(rig, MESH, [1, 2, 1], str(tmp_path / "f_%d.obj"), client)
    with pytest.raises(TypeError, match="AnimatedRig"):
        wdask.animate(ANIMATED_RIG, MESH, FRAMES, str(tmp_path / "f_%d.obj"), client)
    assert wdask.animate(rig, MESH, [], str(tmp_path / "f_%d.obj"), client) == []
    assert os.listdir(tmp_path) == []
    (tmp_path / "in_1.obj").symlink_to(MESH)  # frame 1 would overwrite the mesh
    with pytest.raises(warpkit.InputError, match="is also an input"):
        wdask.animate(rig, MESH, FRAMES, str(tmp_path / "in_%d.obj"), client)


GLOBAL_RIG = json.dumps({"deformers": [
    {"type": "twist", "axis": "z", "rate": 0.7},
    {"type": "taper", "axis": "z", "rate": 0.2},
    {"type": "bend", "axis": "z", "toward": "x", "rate": 0.3}]})


@pytest.mark.parametrize("rig_json", [GLOBAL_RIG, "wire"], ids=["global", "wire"])
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_chunked_points_equal_unchunked_bit_for_bit(cluster, wire_rig, rig_json, dtype):
    client, _ = cluster
    rig = wire_rig if rig_json == "wire" else warpkit.Rig.from_json(rig_json)
    points = cube_points(10_007, dtype=dtype)
    whole = rig.apply(points)
    assert not np.array_equal(whole, points)
    # Rows in uneven chunks (not multiples of a vector width), and columns split: rechunked.
    for chunks in [(1013, 3), (4096, 1)]:
        moved = wdask.deform_points(rig, da.from_array(points, chunks=chunks))
        assert moved.dtype == dtype and moved.shape == points.shape
        result = client.compute(moved).result(timeout=WAIT_S)
        assert result.dtype == dtype
        differ = np.flatnonzero((result.view(np.uint8) != whole.view(np.uint8)).any(axis=1))
        assert differ.size == 0, f"chunks {chunks}: point {differ[:1]} differs"


def test_deform_points_refuses_what_is_not_an_n_by_3_dask_array(wire_rig):
    with pytest.raises(TypeError, match="dask array"):
        wdask.deform_points(wire_rig, cube_points(10))
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        wdask.deform_points(wire_rig, da.zeros((10, 2), chunks=5))
    with pytest.raises(TypeError, match="int64"):
        wdask.deform_points(wire_rig, da.zeros((10, 3), dtype=np.int64, chunks=5))
    with pytest.raises(TypeError, match="rig.at"):
        wdask.deform_points(warpkit.AnimatedRig.from_json(ANIMATED_RIG), da.zeros((10, 3)))
