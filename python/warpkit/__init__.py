"""warpkit: space warps (Barr's global warps, Wires, point, surface, lattice and path
deformers) for numpy arrays and lossless polygon meshes (docs/python.md).

Arrays of points are (N, 3) float64 or float32; results keep the dtype. Long calls release the
GIL and stop on Ctrl-C (KeyboardInterrupt).
"""

from typing import Iterator, Union

from ._errors import Cancelled, Error, InputError, LossError
from ._stages import Stage
from ._warpkit import Binding, Mesh, Rig, __version__, parse_mesh, read_mesh, read_rig, write_mesh
from ._warpkit import AnimatedRig, MeshAnimator, frame_path, read_animated_rig

try:  # built with the renderer (OSMesa)
    from ._warpkit import Scene, polygonize, read_scene, render  # noqa: F401
except ImportError:  # pragma: no cover
    pass

__all__ = [
    "Binding", "Cancelled", "Error", "InputError", "LossError", "Mesh", "Rig", "Stage",
    "Scene", "parse_mesh", "polygonize", "read_mesh", "read_rig", "read_scene", "render",
    "write_mesh", "__version__",
    "AnimatedRig", "MeshAnimator", "frame_path", "read_animated_rig",
]
# warpkit.dask (docs/scale-out.md) is imported on its own: `import warpkit.dask`.


def _rig_getitem(self: Rig, key: Union[int, str]) -> Stage:
    """``rig[i]`` (negative counts from the end) or ``rig["name"]``: a Stage."""
    if isinstance(key, str):
        index = self._stage_index(key)
        if index is None:
            raise KeyError(f"the rig has no stage named {key!r}")
        return Stage(self, index)
    if isinstance(key, bool) or not isinstance(key, int):
        raise TypeError(f"rig index must be an int or a stage name, got {type(key).__name__}")
    n = len(self)
    if not -n <= key < n:
        raise IndexError(f"stage index {key} out of range (the rig has {n} stages)")
    return Stage(self, key + n if key < 0 else key)


def _rig_iter(self: Rig) -> Iterator[Stage]:
    return (Stage(self, i) for i in range(len(self)))


def _rig_repr(self: Rig) -> str:
    types = ", ".join(self._stage_type(i) for i in range(len(self)))
    return f"<warpkit.Rig {self.source_name}: [{types}]>"


Rig.__getitem__ = _rig_getitem
Rig.__iter__ = _rig_iter
Rig.__repr__ = _rig_repr
Rig.__copy__ = Rig.copy
