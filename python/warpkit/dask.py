"""warpkit on a Dask cluster (docs/scale-out.md): the frames of an animation spread over the
workers of a ``dask.distributed`` cluster, and point clouds larger than one machine's memory
deformed chunk by chunk.

What crosses the network is the rig's JSON text, frame numbers, paths and, for
``deform_points``, the point chunks themselves; never a mesh: each worker reads ``mesh_path``
from a file system every worker shares, and writes its frames there.

Needs Debian's ``python3-dask`` and ``python3-distributed``; ``import warpkit`` itself does not.
"""

import numbers
import os
import signal
import time
from functools import lru_cache
from typing import Iterable, List, Optional, Sequence, Union

import numpy as np

from . import _warpkit
from ._errors import InputError

__all__ = ["animate", "deform_points"]

# The test hook of tests/python/test_dask.py (docs/scale-out.md, "Testing"): with this variable
# naming a file, the first worker process to rename that file away kills itself (SIGKILL) right
# after writing a frame, as a machine lost mid-run would.
_KILL_HOOK = "WARPKIT_TEST_DASK_KILL"


def _kill_if_armed() -> None:
    armed = os.environ.get(_KILL_HOOK)
    if not armed:
        return
    try:
        os.rename(armed, armed + ".fired")  # atomic: exactly one process wins
    except OSError:
        return
    os.kill(os.getpid(), signal.SIGKILL)


def _animate_partition(text: str, source_name: str, mesh_path: str, frames: Sequence[int],
                       pattern: str, fps: float) -> List[str]:
    """On a worker: one bind for the partition, then its frames written one by one, each by
    MeshAnimator.write_frame (what `warpkit animate` calls)."""
    rig = _warpkit.AnimatedRig.from_json(text, source_name)
    animator = _warpkit.MeshAnimator(rig, _warpkit.read_mesh(mesh_path), frames[0] / fps)
    written = []
    for frame in frames:
        written.append(animator.write_frame(frame, pattern, fps))
        _kill_if_armed()
    return written


def _rig_text(rig) -> tuple:
    if isinstance(rig, (_warpkit.AnimatedRig, _warpkit.Rig)):
        return rig.to_json(), rig.source_name
    raise TypeError(f"rig: expected a warpkit.AnimatedRig or warpkit.Rig, got {type(rig).__name__}")


def _frame_list(frames: Iterable[int]) -> List[int]:
    result = []
    for k, f in enumerate(frames):
        if isinstance(f, (bool, np.bool_)) or not isinstance(f, (int, np.integer)):
            raise TypeError(f"frames[{k}]: expected a whole frame number, got {f!r}")
        result.append(int(f))
    if len(set(result)) != len(result):
        raise ValueError("frames: a frame number appears twice (two tasks would write one file)")
    return result


def _worker_count(client) -> int:
    return max(1, len(client.scheduler_info().get("workers", {})))


def animate(rig: Union["_warpkit.AnimatedRig", "_warpkit.Rig"], mesh_path: str,
            frames: Iterable[int], out_pattern: str, client, fps: float = 24.0,
            partitions: Optional[int] = None, timeout: Optional[float] = None) -> List[str]:
    """Writes the frames of an animation on the workers of a ``dask.distributed`` cluster,
    each file exactly what ``warpkit animate RIG MESH OUT_PATTERN --fps FPS`` writes for it.

    The frames are cut into ``partitions`` runs of consecutive frames (default: one per worker
    the scheduler knows now); each run is one task that reads the mesh, binds the rig once and
    writes its frames atomically (a complete file or none). A task whose worker dies is run
    again by Dask on another worker (up to ``distributed.scheduler.allowed-failures`` times);
    it rewrites the whole run, each file again complete and the same bytes.

    :param rig: a warpkit.AnimatedRig (or a static warpkit.Rig); its JSON text is what is sent.
    :param mesh_path: the rest mesh, a path every worker reads (made absolute here).
    :param frames: whole frame numbers (a ``range``, a list), each at time ``frame / fps``.
    :param out_pattern: a path with one printf-style frame number (``out/frame_%04d.obj``),
        made absolute here; its directory must exist and be shared by the workers.
    :param client: a ``distributed.Client``.
    :param partitions: how many tasks (at most one per frame); more than the workers balances
        uneven frames and loses less work to a dead worker, at one bind per task.
    :param timeout: seconds to wait for all frames (None: no limit); past it a
        ``TimeoutError`` is raised and the tasks are cancelled.
    :returns: the paths written, in the order of ``frames``.
    :raises InputError: a bad rig, pattern or extension (here, before any task), or a task's
        error (a frame where a stage is undefined names it); the other tasks are cancelled and
        the frames they completed stay.
    """
    import distributed

    text, source_name = _rig_text(rig)
    _warpkit.AnimatedRig.from_json(text, source_name)  # a bad rig fails here, not on a worker
    frame_list = _frame_list(frames)
    if isinstance(fps, bool) or not (isinstance(fps, numbers.Real) and np.isfinite(fps) and fps > 0):
        raise ValueError(f"fps: must be a finite number > 0, got {fps!r}")
    if not frame_list:
        return []
    mesh_path = os.path.abspath(mesh_path)
    out_pattern = os.path.abspath(out_pattern)
    inputs = [p for p in (mesh_path, source_name) if os.path.exists(p)]
    for f in frame_list:  # as `warpkit animate` does before any work
        path = _warpkit.frame_path(out_pattern, f)
        _warpkit._check_frame_path(path)
        for source in inputs:
            if os.path.exists(path) and os.path.samefile(path, source):
                raise InputError(
                    f"{path}: is also an input ({source}); warpkit never overwrites its inputs, "
                    "write to another file", file=path)
    if partitions is None:
        partitions = _worker_count(client)
    if isinstance(partitions, bool) or not isinstance(partitions, int) or partitions < 1:
        raise ValueError(f"partitions: must be a whole number >= 1, got {partitions!r}")
    runs = [list(r) for r in np.array_split(np.array(frame_list, dtype=np.int64),
                                            min(partitions, len(frame_list)))]
    token = os.urandom(8).hex()  # a fresh key per call: the frames are written again
    futures = [
        client.submit(_animate_partition, text, source_name, mesh_path, [int(f) for f in run],
                      out_pattern, float(fps), key=f"warpkit-animate-{token}-{k}")
        for k, run in enumerate(runs)
    ]
    try:
        # Until every task is done, or the first fails (its exception raised here).
        deadline = None if timeout is None else time.monotonic() + timeout
        pending = set(futures)
        while pending:
            left = None if deadline is None else max(0.0, deadline - time.monotonic())
            done, pending = distributed.wait(pending, timeout=left, return_when="FIRST_COMPLETED")
            for future in done:
                if future.status != "finished":
                    future.result()
        results = client.gather(futures)
    except BaseException:
        client.cancel(futures)
        raise
    return [path for run in results for path in run]


@lru_cache(maxsize=8)
def _parsed_rig(text: str, source_name: str) -> "_warpkit.Rig":
    """On a worker: the rig of a JSON text, parsed once for all the chunks it deforms."""
    return _warpkit.Rig.from_json(text, source_name)


def _deform_block(block: np.ndarray, text: str, source_name: str) -> np.ndarray:
    return _parsed_rig(text, source_name).apply(block)


def deform_points(rig: "_warpkit.Rig", points):
    """An (N, 3) dask array deformed by ``rig`` chunk by chunk (``map_blocks``): lazily, each
    chunk of rows on whichever worker holds it, so N may exceed one machine's memory.

    Every deformer's result at a point depends on that point and the rig only (a bound stage
    binds each point on its own), so the result equals ``rig.apply`` on the whole array bit
    for bit, whatever the chunks.

    :param rig: a static warpkit.Rig (for an AnimatedRig, ``rig.at(time)``); its JSON text is
        what is sent with each chunk's task.
    :param points: a dask array of shape (N, 3), float64 or float32. Chunks split along the
        columns are merged first (``rechunk({1: 3})``), so every block holds whole points.
    :returns: a dask array (N, 3) of the dtype of ``points``, chunked as its rows.
    :raises TypeError: ``points`` is not a dask array, or its dtype is not float64/float32.
    :raises ValueError: ``points`` is not (N, 3).
    """
    import dask.array as da

    if not isinstance(rig, _warpkit.Rig):
        raise TypeError(f"rig: expected a warpkit.Rig, got {type(rig).__name__}"
                        + (" (use rig.at(time))" if isinstance(rig, _warpkit.AnimatedRig) else ""))
    if not isinstance(points, da.Array):
        raise TypeError(f"points: expected a dask array, got {type(points).__name__} "
                        "(rig.apply deforms a numpy array)")
    if points.ndim != 2 or points.shape[1] != 3:
        raise ValueError(f"points: expected shape (N, 3), got {points.shape}")
    if points.dtype not in (np.float64, np.float32):
        raise TypeError(f"points: expected float64 or float32, got {points.dtype} "
                        "(convert with .astype(np.float64))")
    if len(points.chunks[1]) != 1:
        points = points.rechunk({1: 3})
    text = rig.to_json()
    return points.map_blocks(_deform_block, text, rig.source_name, dtype=points.dtype,
                             meta=np.empty((0, 3), dtype=points.dtype))
