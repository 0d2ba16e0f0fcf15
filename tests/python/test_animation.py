"""warpkit.AnimatedRig and MeshAnimator (io/animation.h from Python): the rig at a time is the
library's, and a frame written from Python is `warpkit animate`'s file byte for byte."""

import json
import warnings

import pytest

import warpkit
from conftest import ROOT, run_cli

MESH = str(ROOT / "examples/meshes/ellipsoid.obj")
RIG = json.dumps({"deformers": [
    {"type": "twist", "axis": "z", "rate": {"keys": [[0, 0], [1, 0.8]], "interp": "smooth"}},
    {"type": "wires", "wires": [{
        "radius": 0.8,
        "reference": {"type": "polyline", "points": [[0, 0, -2], [0, 0, 2]]},
        "deformed": {"type": "polyline", "points": [
            [0, 0, -2], {"keys": [[0, [0, 0, 2]], [1, [0.6, 0, 2]]]}]}}]}]})


def test_at_gives_the_static_rig_of_the_library():
    arig = warpkit.AnimatedRig.from_json(RIG, "pull.json")
    assert arig.animated and arig.source_name == "pull.json"
    assert arig.tracks == ["deformers[0].rate", "deformers[1].wires[0].deformed.points[1]"]
    assert (arig.first_key_time, arig.last_key_time) == (0.0, 1.0)
    assert warpkit.AnimatedRig.from_json(arig.to_json()).tracks == arig.tracks
    # Outside the keys a track is constant: the rig at t >= 1 is the last keys' static rig.
    last = json.loads(RIG)
    last["deformers"][0]["rate"] = 0.8
    last["deformers"][1]["wires"][0]["deformed"]["points"][1] = [0.6, 0, 2]
    assert arig.at(7.0).to_json() == warpkit.Rig.from_json(json.dumps(last)).to_json()
    assert arig.at(3.0).source_name == "pull.json"
    static = warpkit.AnimatedRig.from_json('{"deformers": [{"type": "twist", "axis": "z", "rate": 0.5}]}')
    assert not static.animated and static.tracks == []


def test_frames_written_from_python_equal_warpkit_animate(tmp_path):
    rig_path = tmp_path / "pull.json"
    rig_path.write_text(RIG)
    result = run_cli("animate", str(rig_path), MESH, str(tmp_path / "cli_%03d.obj"),
                     "--frames", "-2:20:11", "--fps", "12")
    assert result.returncode == 0, result.stderr
    animator = warpkit.MeshAnimator(warpkit.read_animated_rig(str(rig_path)),
                                    warpkit.read_mesh(MESH), bind_time=-2 / 12)
    for frame in (-2, 9, 20):
        path = animator.write_frame(frame, str(tmp_path / "py_%03d.obj"), fps=12)
        assert path == warpkit.frame_path(str(tmp_path / "py_%03d.obj"), frame)
        cli = tmp_path / warpkit.frame_path("cli_%03d.obj", frame)
        assert open(path, "rb").read() == cli.read_bytes(), frame


def test_errors_are_the_cli_s(tmp_path):
    missing = str(tmp_path / "missing.json")
    result = run_cli("animate", missing, MESH, str(tmp_path / "f_%d.obj"), "--frames", "0:1")
    with pytest.raises(warpkit.InputError) as error:
        warpkit.read_animated_rig(missing)
    assert result.returncode == 1 and str(error.value) in result.stderr
    with pytest.raises(warpkit.InputError, match=r"deformers\[0\]\.wires\[0\]\.reference\.degree: cannot be animated \(a whole number\)"):
        warpkit.AnimatedRig.from_json(json.dumps({"deformers": [{"type": "wires", "wires": [{
            "reference": {"type": "bspline", "degree": {"keys": [[0, 2], [1, 3]]},
                          "points": [[0, 0, 0], [1, 0, 0], [2, 0, 0]]},
            "deformed": {"type": "bspline", "degree": 2,
                         "points": [[0, 0, 0], [1, 0, 0], [2, 0, 0]]}}]}]}))
    # Taper scale 1 + k*z on the ellipsoid (z in [-2, 2]) is negative at z = -2 once k > 0.5.
    animator = warpkit.MeshAnimator(warpkit.AnimatedRig.from_json(json.dumps({"deformers": [
        {"type": "taper", "axis": "z", "rate": {"keys": [[0, 0], [1, 1]]}}]}), "taper.json"),
        warpkit.read_mesh(MESH))
    with pytest.raises(warpkit.InputError, match=r"\(at frame 9\)") as error:
        animator.write_frame(9, str(tmp_path / "t_%d.obj"), fps=10)
    assert error.value.file == "taper.json" and error.value.path == "deformers[0]"
    assert not (tmp_path / "t_9.obj").exists()
    with pytest.raises(ValueError, match="fps"):
        animator.write_frame(1, str(tmp_path / "t_%d.obj"), fps=0)
    with pytest.raises(warpkit.InputError, match="frame number"):
        animator.write_frame(1, str(tmp_path / "t.obj"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        animator.write_frame(2, str(tmp_path / "t_%d.obj"), fps=10)  # k = 0.2: no warning
