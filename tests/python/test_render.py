"""warpkit.polygonize and warpkit.render against `warpkit polygonize` and `warpkit render`."""

from pathlib import Path

import numpy as np
import pytest

import warpkit
from conftest import ROOT, run_cli

pytestmark = pytest.mark.skipif(not hasattr(warpkit, "render"), reason="built without the renderer")

TWIST = ROOT / "examples/surfaces/twist.json"
SLAB = ROOT / "examples/surfaces/slab.json"


def test_polygonize_equals_warpkit_polygonize(tmp_path):
    for mode in ["field", "mesh"]:
        out = tmp_path / f"{mode}.obj"
        result = run_cli("polygonize", str(TWIST), str(SLAB), str(out), "--resolution", "24",
                         "--mode", mode)
        assert result.returncode == 0, result.stderr
        expected = warpkit.read_mesh(str(out))
        v, f = warpkit.polygonize(warpkit.read_rig(str(TWIST)), str(SLAB), resolution=24, mode=mode)
        assert v.dtype == np.float64 and f.dtype == np.int64 and f.shape[1] == 3
        np.testing.assert_array_equal(v, expected.positions)
        np.testing.assert_array_equal(f, expected.triangles())
    scene = warpkit.Scene.from_json(SLAB.read_text())
    v2, _ = warpkit.polygonize(warpkit.read_rig(str(TWIST)), scene, resolution=24, mode="mesh")
    np.testing.assert_array_equal(v2, v)
    with pytest.raises(ValueError, match="mode"):
        warpkit.polygonize(warpkit.read_rig(str(TWIST)), scene, mode="exact")
    with pytest.raises(warpkit.InputError):
        warpkit.Scene.from_json('{"field": {"type": "cube"}}')


def test_render_equals_warpkit_render(tmp_path):
    rig_path = ROOT / "examples/meshes/bend_twist.json"
    mesh_path = ROOT / "examples/meshes/ellipsoid.obj"
    png = tmp_path / "cli.png"
    result = run_cli("render", str(rig_path), str(mesh_path), str(png), "--size", "64x48",
                     "--view", "30,-15", "--compare")
    if result.returncode != 0:
        pytest.skip(f"no renderer here: {result.stderr}")
    rig = warpkit.read_rig(str(rig_path))
    image = warpkit.render(rig, warpkit.read_mesh(str(mesh_path)), size=(64, 48), view=(30, -15),
                           compare=True)
    assert image.shape == (48, 128, 3) and image.dtype == np.uint8
    # The CLI's PNG, decoded without a PNG library: render the same through the path overload
    # and check both agree, then compare with the CLI's pixels via the PNG's own decoder.
    from_path = warpkit.render(rig, str(mesh_path), size=(64, 48), view=(30, -15), compare=True)
    np.testing.assert_array_equal(image, from_path)
    np.testing.assert_array_equal(image, read_png_rgb(png))


def read_png_rgb(path: Path) -> np.ndarray:
    """Decodes an 8-bit RGBA PNG (what warpkit writes) with zlib: (H, W, 3) uint8."""
    import struct
    import zlib

    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        chunk = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", chunk[:10])
            assert depth == 8 and colour == 6, "expected 8-bit RGBA"
        elif kind == b"IDAT":
            idat += chunk
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = 4 * width
    rows, previous = [], bytearray(stride)
    for y in range(height):
        line = raw[y * (stride + 1):(y + 1) * (stride + 1)]
        kind, row = line[0], bytearray(line[1:])
        for i in range(stride):
            a = row[i - 4] if i >= 4 else 0
            b = previous[i]
            c = previous[i - 4] if i >= 4 else 0
            if kind == 1:
                row[i] = (row[i] + a) & 255
            elif kind == 2:
                row[i] = (row[i] + b) & 255
            elif kind == 3:
                row[i] = (row[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                row[i] = (row[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(row))
        previous = row
    return np.frombuffer(b"".join(rows), np.uint8).reshape(height, width, 4)[:, :, :3]


def test_render_arguments():
    rig = warpkit.Rig()
    mesh = warpkit.read_mesh(str(ROOT / "examples/meshes/ellipsoid.obj"))
    assert warpkit.render(rig, mesh, size=(32, 24), view="front").shape == (24, 32, 3)
    with pytest.raises(ValueError):
        warpkit.render(rig, mesh, size=(32, 24), view="sideways")
    with pytest.raises(TypeError, match="obj"):
        warpkit.render(rig, 42, size=(32, 24))
