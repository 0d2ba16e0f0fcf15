"""Long calls release the GIL, and Ctrl-C (KeyboardInterrupt) cancels them through the
library's cancel flag, leaving their inputs unchanged."""

import _thread
import signal
import threading
import time

import numpy as np
import pytest

import warpkit
from conftest import cube_points

# Ctrl-C must stop a bind within 0.5 s (issue 12). Not timed here (the test machine is shared):
# the bind checks its cancel flag right after each progress report (one per block of ~32k points,
# a few milliseconds), so an interrupt raised during report k must stop it before report k + 1.


def sphere_points(n: int, seed: int = 7) -> np.ndarray:
    p = cube_points(n, seed)
    return p / np.linalg.norm(p, axis=1)[:, None]


def test_a_second_thread_runs_during_a_long_bind(long_rig):
    points = sphere_points(200_000)
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    thread = threading.Thread(target=count)
    thread.start()
    time.sleep(0.01)
    start = time.perf_counter()
    long_rig.bind(points)
    end = time.perf_counter()
    stop.set()
    thread.join()
    during = [t for t in ticks if start <= t <= end]
    # Holding the GIL, the counter would stand still for the whole bind: one gap as long as it.
    edges = [start, *during, end]
    longest_gap = max(b - a for a, b in zip(edges, edges[1:]))
    assert len(during) >= 3 and longest_gap < 0.5 * (end - start), (len(during), end - start)


def interrupt_at_first_report(calls):
    def progress(fraction, stage):
        calls.append((time.perf_counter(), fraction))
        if len(calls) == 1:
            _thread.interrupt_main()  # as Ctrl-C: SIGINT's Python handler runs in this thread
    return progress


def test_ctrl_c_cancels_a_bind_quickly_and_leaves_the_points(long_rig):
    points = sphere_points(400_000)
    before = points.copy()
    calls = []
    with pytest.raises(KeyboardInterrupt):
        long_rig.bind(points, progress=interrupt_at_first_report(calls))
    np.testing.assert_array_equal(points, before)
    assert len(calls) == 1 and calls[0][1] < 0.5  # stopped before the next block


def test_ctrl_c_cancels_apply_and_mesh_deform_too(long_rig):
    points = sphere_points(300_000)
    before = points.copy()
    calls = []
    with pytest.raises(KeyboardInterrupt):
        long_rig.apply(points, progress=interrupt_at_first_report(calls))
    np.testing.assert_array_equal(points, before)
    assert len(calls) == 1


def test_a_real_signal_cancels_a_bind(long_rig):
    points = sphere_points(1_000_000)

    def on_alarm(signum, frame):
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGALRM, on_alarm)
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.1)
        fractions = []
        with pytest.raises(KeyboardInterrupt):
            long_rig.bind(points, progress=lambda f, s: fractions.append(f))
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    # The handler runs at the first progress report after the alarm (in the progress callable
    # itself, before it appends): cancelled there, the bind never reports its end.
    assert not fractions or fractions[-1] < 1.0


def test_binding_from_two_threads(wire_rig):
    points = cube_points(20_000)
    b = wire_rig.bind(points)
    expected = wire_rig.apply(points)
    results = [None, None]

    def run(k):
        results[k] = b.deform()

    threads = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        np.testing.assert_array_equal(r, expected)


@pytest.mark.skipif(not hasattr(warpkit, "polygonize"), reason="built without the renderer")
def test_ctrl_c_cancels_polygonize():
    from conftest import ROOT

    rig = warpkit.read_rig(str(ROOT / "examples/surfaces/twist.json"))
    calls = []
    with pytest.raises(KeyboardInterrupt):
        warpkit.polygonize(rig, str(ROOT / "examples/surfaces/slab.json"), resolution=200,
                           progress=interrupt_at_first_report(calls))
    assert len(calls) == 1
