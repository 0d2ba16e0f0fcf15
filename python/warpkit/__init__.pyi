# Type stub of the warpkit package (the compiled module's API with shapes; docs/python.md).
from typing import Any, Callable, Iterator, List, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

from ._errors import Cancelled as Cancelled, Error as Error, InputError as InputError
from ._errors import LossError as LossError
from ._stages import Stage as Stage

__version__: str

Progress = Callable[[float, str], None]
"""progress(fraction in [0, 1], stage name), called from the calling thread."""
Points = npt.ArrayLike
"""An (N, 3) float64 or float32 array, any strides."""

class Rig:
    """An ordered stack of deformer stages (docs/rig-format.md)."""
    def __init__(self) -> None: ...
    @staticmethod
    def from_json(text: str, source_name: str = "<rig>") -> Rig: ...
    def to_json(self) -> str: ...
    def __len__(self) -> int: ...
    def __getitem__(self, key: Union[int, str]) -> Stage: ...
    def __iter__(self) -> Iterator[Stage]: ...
    @property
    def source_name(self) -> str: ...
    def copy(self) -> Rig: ...
    def apply(self, points: Points, out: Optional[np.ndarray] = None,
              progress: Optional[Progress] = None) -> np.ndarray:
        """(N, 3) of the dtype of points (or out itself)."""
    def jacobian(self, points: Points) -> npt.NDArray[np.float64]:
        """(N, 3, 3) float64, J[i, r, c] = dD_r/dp_c."""
    def inverse(self, points: Points) -> Tuple[np.ndarray, npt.NDArray[np.bool_]]:
        """((N, 3) preimages, NaN where none; (N,) bool has_preimage)."""
    def bind(self, points: Points, progress: Optional[Progress] = None) -> Binding: ...

class Binding:
    """A rig bound to points: deform() after each edit of the rig."""
    def deform(self, out: Optional[np.ndarray] = None,
               progress: Optional[Progress] = None) -> np.ndarray:
        """(N, 3) of the dtype of the bound points (or out itself)."""
    def jacobian(self) -> npt.NDArray[np.float64]:
        """(N, 3, 3) float64 at the bound points."""
    @property
    def rebound_stages(self) -> List[int]: ...
    @property
    def rest(self) -> npt.NDArray[np.float64]:
        """(N, 3) float64 copy of the bound points."""
    @property
    def rig(self) -> Rig: ...
    def __len__(self) -> int: ...

class Mesh:
    """A polygon mesh kept losslessly (docs/mesh-formats.md)."""
    @property
    def positions(self) -> npt.NDArray[np.float64]:
        """(V, 3) float64, a writable view of the mesh's storage."""
    @property
    def normals(self) -> Optional[npt.NDArray[np.float64]]:
        """(M, 3) float64 copy of the file's normals, or None."""
    def triangles(self) -> npt.NDArray[np.int64]:
        """(T, 3) int64, faces fan-triangulated."""
    @property
    def vertex_count(self) -> int: ...
    @property
    def face_count(self) -> int: ...
    @property
    def format(self) -> str: ...
    @property
    def encoding(self) -> str: ...
    @property
    def source_name(self) -> str: ...
    def copy(self) -> Mesh: ...
    def deform(self, rig: Rig, progress: Optional[Progress] = None) -> None: ...
    def refine(self, rig: Rig, tolerance: float = 0.0, relative_tolerance: float = 0.0,
               max_depth: int = 16, progress: Optional[Progress] = None) -> Mesh: ...
    def to_bytes(self, format: Optional[str] = None) -> bytes: ...

class AnimatedRig:
    """A keyframed rig (docs/animation.md): at(time) is the static Rig at a time."""
    @staticmethod
    def from_json(text: str, source_name: str = "<rig>") -> AnimatedRig: ...
    def at(self, time: float) -> Rig: ...
    def to_json(self) -> str:
        """The JSON text it was parsed from, tracks included."""
    @property
    def tracks(self) -> List[str]: ...
    @property
    def animated(self) -> bool: ...
    @property
    def first_key_time(self) -> float: ...
    @property
    def last_key_time(self) -> float: ...
    @property
    def source_name(self) -> str: ...

class MeshAnimator:
    """A mesh bound once to an animated rig, written frame after frame as `warpkit animate`."""
    def __init__(self, rig: AnimatedRig, mesh: Mesh, bind_time: float = 0.0,
                 progress: Optional[Progress] = None) -> None: ...
    def write_frame(self, frame: int, pattern: str, fps: float = 24.0,
                    progress: Optional[Progress] = None) -> str:
        """The path written, frame_path(pattern, frame)."""
    @property
    def rest(self) -> Mesh: ...

def read_animated_rig(path: str) -> AnimatedRig: ...
def frame_path(pattern: str, frame: int) -> str: ...
def read_rig(path: str) -> Rig: ...
def read_mesh(path: str) -> Mesh: ...
def parse_mesh(data: bytes, format: str, source_name: str = "<mesh>") -> Mesh: ...
def write_mesh(mesh: Mesh, path: str, progress: Optional[Progress] = None) -> None: ...
class Scene:
    """An implicit scene (docs/implicit.md)."""
    @staticmethod
    def from_json(text: str, source_name: str = "<scene>") -> Scene: ...

def read_scene(path: str) -> Scene: ...
def polygonize(rig: Rig, scene: Union[Scene, str], resolution: int = 64, mode: str = "field",
               progress: Optional[Progress] = None
               ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.int64]]:
    """(V, 3) float64 vertices, (F, 3) int64 triangles of the warped implicit scene."""
def render(rig: Rig, obj: Union[Mesh, Scene, str], size: Tuple[int, int] = (800, 600),
           view: Union[str, Tuple[float, float]] = "iso", compare: bool = False,
           draw_rig: bool = True, influence: bool = False, wire_frame: bool = False,
           resolution: int = 96, progress: Optional[Progress] = None) -> npt.NDArray[np.uint8]:
    """(H, W, 3) uint8 picture (W doubled with compare=True)."""
