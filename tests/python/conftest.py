"""Shared fixtures of the Python tests: the CLI to compare with, the rigs of examples/ and docs/,
meshes (tests/data, examples/meshes, a binary float32 PLY written here), a long-binding rig."""

import json
import os
import re
import struct
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]


def cli_path() -> str:
    path = os.environ.get("WARPKIT_CLI", str(ROOT / "build/release/apps/warpkit/warpkit"))
    if not Path(path).exists():
        pytest.skip(f"the warpkit CLI is not built ({path})")
    return path


def run_cli(*args: str) -> subprocess.CompletedProcess:
    """`warpkit -q ARGS...`, its exit status and output kept."""
    return subprocess.run([cli_path(), "-q", *args], capture_output=True, text=True, timeout=120)


DEFORMER_TYPES = {"twist", "taper", "bend", "shear", "lattice", "wires", "points", "surface", "path"}


def has_track(value, field="") -> bool:
    """True when a rig's JSON holds a track ({"keys": ...} where a number or point is read:
    docs/animation.md); a `*_keys` field is keys along a curve, not a track."""
    if isinstance(value, dict):
        if "keys" in value and not field.endswith("_keys"):
            return True
        return any(has_track(v, k) for k, v in value.items())
    if isinstance(value, list):
        return any(has_track(v, field) for v in value)
    return False


def example_rigs():
    """(name, rig JSON text) for every static rig file of examples/ and bench/data/ and every
    static rig (or single deformer object, wrapped into a rig) in a ```json block of docs/*.md.
    Animated rigs (with tracks) are read by read_animated_rig only, and tested in C++."""
    rigs = []
    for path in sorted([*ROOT.glob("examples/**/*.json"), *ROOT.glob("bench/data/*.json")]):
        text = path.read_text()
        if '"deformers"' in text and not has_track(json.loads(text)):
            rigs.append((str(path.relative_to(ROOT)), text))
    for doc in sorted(ROOT.glob("docs/*.md")):
        blocks = re.findall(r"```json\n(.*?)```", doc.read_text(), re.S)
        for k, block in enumerate(blocks):
            try:
                value = json.loads(block)
            except ValueError:
                continue  # a sketch with "..." in it
            if has_track(value):
                continue
            if isinstance(value, dict) and "deformers" in value:
                rigs.append((f"{doc.name}[{k}]", block))
            elif isinstance(value, dict) and value.get("type") in DEFORMER_TYPES:
                rigs.append((f"{doc.name}[{k}]", json.dumps({"deformers": [value]})))
    return rigs


def write_binary_ply(path: Path, positions: np.ndarray, triangles: np.ndarray) -> None:
    """A binary little-endian PLY with float32 x y z and uchar/int faces (what Blender exports)."""
    header = (
        "ply\nformat binary_little_endian 1.0\ncomment written by the warpkit tests\n"
        f"element vertex {len(positions)}\nproperty float x\nproperty float y\nproperty float z\n"
        f"element face {len(triangles)}\nproperty list uchar int vertex_indices\nend_header\n")
    with open(path, "wb") as f:
        f.write(header.encode())
        f.write(positions.astype("<f4").tobytes())
        for t in triangles:
            f.write(struct.pack("<B3i", 3, *map(int, t)))


@pytest.fixture(scope="session")
def meshes(tmp_path_factory):
    """Paths of the test meshes: an OBJ with groups/materials, an OFF, a binary float32 PLY."""
    import warpkit

    tmp = tmp_path_factory.mktemp("meshes")
    obj = ROOT / "examples/meshes/ellipsoid.obj"
    source = warpkit.read_mesh(str(obj))
    ply = tmp / "ellipsoid_f32.ply"
    write_binary_ply(ply, source.positions * 0.7, source.triangles())
    return [str(obj), str(ROOT / "tests/data/elephant.off"), str(ply)]


def wire_rig_json(radius: float = 0.6) -> str:
    """One cubic B-spline wire along z through the unit cube, bent in x when deformed."""
    ref = [[0.0, 0.0, -1.0], [0.0, 0.0, -0.3], [0.0, 0.0, 0.3], [0.0, 0.0, 1.0]]
    deformed = [[0.0, 0.0, -1.0], [0.4, 0.0, -0.3], [0.4, 0.1, 0.3], [0.0, 0.0, 1.0]]
    return json.dumps({"deformers": [
        {"type": "twist", "name": "spin", "axis": "z", "rate": 0.5},
        {"type": "wires", "name": "w", "wires": [{
            "reference": {"type": "bspline", "degree": 3, "points": ref},
            "deformed": {"type": "bspline", "degree": 3, "points": deformed},
            "radius": radius}]}]})


@pytest.fixture
def wire_rig():
    import warpkit

    return warpkit.Rig.from_json(wire_rig_json())


def cube_points(n: int, seed: int = 1, dtype=np.float64) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-1.0, 1.0, size=(n, 3)).astype(dtype)


@pytest.fixture(scope="session")
def long_rig():
    """The 8-wire rig of the wires benchmark: its bind takes a while on many points."""
    import warpkit

    return warpkit.read_rig(str(ROOT / "bench/data/wires_1m.json"))


class CliDeform:
    """One `warpkit deform RIG MESH OUT` run: the rig file, the mesh, and what the CLI did."""

    def __init__(self, name, rig_path, mesh_path, out_path, result):
        self.name, self.rig_path, self.mesh_path, self.out_path = name, rig_path, mesh_path, out_path
        self.returncode, self.stderr = result.returncode, result.stderr.strip()


@pytest.fixture(scope="session")
def cli_deforms(tmp_path_factory, meshes):
    """`warpkit deform` of every example rig (and a wire rig) on every test mesh, run once."""
    tmp = tmp_path_factory.mktemp("cli")
    runs = []
    for k, (name, text) in enumerate([*example_rigs(), ("wire", wire_rig_json())]):
        rig_path = tmp / f"rig{k}.json"
        rig_path.write_text(text)
        for m, mesh_path in enumerate(meshes):
            out = tmp / f"out{k}_{m}{Path(mesh_path).suffix}"
            result = run_cli("deform", str(rig_path), mesh_path, str(out))
            runs.append(CliDeform(name, str(rig_path), mesh_path, str(out), result))
    return runs
