# Type stub of warpkit.dask (docs/scale-out.md).
from typing import Any, Iterable, List, Optional, Union

from . import AnimatedRig, Rig

def animate(rig: Union[AnimatedRig, Rig], mesh_path: str, frames: Iterable[int],
            out_pattern: str, client: Any, fps: float = 24.0, partitions: Optional[int] = None,
            timeout: Optional[float] = None) -> List[str]:
    """The paths written (absolute), in the order of frames."""
def deform_points(rig: Rig, points: Any) -> Any:
    """(N, 3) dask array of the dtype of points (a dask.array.Array)."""
