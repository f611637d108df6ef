"""Results do not depend on the thread count, and batches release the GIL."""

from __future__ import annotations

import sys
import threading
import time

import numpy as np
import pytest

import fkin


def test_batches_are_identical_for_any_thread_count() -> None:
    for name in ("puma560", "panda"):
        robot = fkin.robot(name)
        Q = robot.random(5000, seed=9)
        fk1 = robot.fk(Q, threads=1)
        jac1 = robot.jacobian(Q, threads=1)
        pos1 = robot.positions(Q, frames="all", threads=1)
        man1 = robot.manipulability(Q, threads=1)
        for threads in (2, 3, None):
            assert np.array_equal(robot.fk(Q, threads=threads), fk1)
            assert np.array_equal(robot.jacobian(Q, threads=threads), jac1)
            assert np.array_equal(robot.positions(Q, frames="all", threads=threads), pos1)
            assert np.array_equal(robot.manipulability(Q, threads=threads), man1)
        # One row at a time gives the same numbers as the batch.
        for i in (0, 1234, 4999):
            assert np.array_equal(robot.fk(Q[i]), fk1[i])


def test_thread_counts_are_bounded_and_more_than_useful_costs_nothing() -> None:
    robot = fkin.robot("puma560")
    Q = robot.random(1000, seed=3)
    # Far more threads than chunks of rows: as many as are useful start.
    t0 = time.perf_counter()
    assert np.array_equal(robot.fk(Q, threads=1000), robot.fk(Q, threads=1))
    assert time.perf_counter() - t0 < 2.0
    for call in (lambda: robot.fk(Q, threads=10**6), lambda: robot.workspace(100, threads=5000)):
        try:
            call()
        except ValueError as e:
            assert "threads= must be at most 1024" in str(e), e
        else:
            raise AssertionError("an absurd thread count was accepted")


def test_results_too_large_for_memory_raise_memory_error() -> None:
    robot = fkin.robot("puma560")
    for call, words in (
        (lambda: robot.random(10**12), "cannot allocate the result of shape [1000000000000, 6]"),
        (lambda: robot.workspace(10**12), "points=False"),
    ):
        try:
            call()
        except MemoryError as e:
            assert words in str(e), e
        else:
            raise AssertionError("an impossible allocation was attempted")
    # More positions than the memory free now (where the system says how
    # much that is) is refused before the run, not after it has filled it.
    try:
        with open("/proc/meminfo") as f:
            avail = next(int(l.split()[1]) * 1024 for l in f if l.startswith("MemAvailable:"))
    except OSError:
        avail = None
    if avail is not None:
        try:
            robot.workspace(2 * avail // 24 + 1)
        except MemoryError as e:
            assert "more than this machine has free" in str(e), e
        else:
            raise AssertionError("more points than the free memory were accepted")
    try:
        robot.workspace(10**13, points=False)
    except ValueError as e:
        assert "samples= must be at most 10**12" in str(e), e
    else:
        raise AssertionError("10**13 samples were accepted")


def test_workspace_is_identical_for_any_thread_count() -> None:
    robot = fkin.robot("puma560")
    one = robot.workspace(samples=30000, voxel=0.05, seed=5, threads=1)
    two = robot.workspace(samples=30000, voxel=0.05, seed=5, threads=2)
    assert np.array_equal(one.points, two.points)
    assert (one.voxel_volume, one.interior_volume, one.hull_volume) == (two.voxel_volume, two.interior_volume, two.hull_volume)
    assert one.convergence == two.convergence


def test_batched_fk_releases_the_gil() -> None:
    robot = fkin.robot("panda")
    ticks = 0
    done = threading.Event()

    def count() -> None:
        nonlocal ticks
        while not done.is_set():
            ticks += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    time.sleep(0.01)
    # The batch grows until one call lasts long enough for the counting
    # thread to tick many times, so the test does not depend on how fast
    # the machine is.
    n = 100_000
    try:
        while True:
            Q = robot.random(n, seed=1)
            before = ticks
            start = time.perf_counter()
            robot.fk(Q, threads=1)
            elapsed = time.perf_counter() - start
            during = ticks - before
            if elapsed > 0.1 or n >= 3_200_000:
                break
            n *= 2
    finally:
        done.set()
        t.join()
    assert elapsed > 0.03, (n, elapsed)
    # A call that held the GIL would stop the counting thread for its whole
    # duration (a C call is not interrupted by the switch interval): at most
    # a tick or two would land. Free, it ticks about once a millisecond on an
    # idle machine, and 200 a second were seen on a loaded one, so the bound
    # asks for 50 a second: far above a held GIL, well below a free one.
    assert during >= max(10, int(elapsed * 50)), (during, elapsed)


def test_ctrl_c_interrupts_a_long_workspace_run_and_stops_its_work() -> None:
    import signal
    import subprocess
    import sys

    code = (
        # A process started from a shell without job control inherits
        # SIGINT ignored, and Python then installs no handler: restore it,
        # so the test measures fkin and not how it was launched.
        "import signal, time, fkin\n"
        "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        "r = fkin.robot('puma560')\n"
        "print('started', flush=True)\n"
        "t = time.perf_counter()\n"
        "try:\n"
        "    r.workspace(samples=10**10, voxel=0.05, hull=False, points=False)\n"
        "    print('finished')\n"
        "except KeyboardInterrupt:\n"
        "    print(f'interrupted after {time.perf_counter() - t:.2f} s', flush=True)\n"
        # CPU time of the whole process over a second of sleep: the sampling
        # threads, had they been left running, would add about a second each.
        "c = time.process_time()\n"
        "time.sleep(1.0)\n"
        "print(f'cpu {time.process_time() - c:.3f}', flush=True)\n"
    )
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    assert p.stdout is not None
    assert p.stdout.readline().strip() == "started"
    time.sleep(1.0)
    sent = time.perf_counter()
    p.send_signal(signal.SIGINT)
    # Never hang the suite: a run the signal did not stop is killed.
    watchdog = threading.Timer(20.0, p.kill)
    watchdog.start()
    try:
        interrupted = p.stdout.readline()
    finally:
        watchdog.cancel()
    assert interrupted.startswith("interrupted after"), interrupted
    assert time.perf_counter() - sent < 5.0
    out, _ = p.communicate(timeout=30)
    assert p.returncode == 0
    cpu = float(out.split()[1])
    assert cpu < 0.3, out


def test_a_long_workspace_run_says_how_long_it_will_take() -> None:
    import re
    import warnings

    r = fkin.robot("puma560")
    t = time.perf_counter()
    # As an error, the note also stops the run (as Ctrl-C does).
    with warnings.catch_warnings():
        warnings.simplefilter("error", UserWarning)
        try:
            r.workspace(samples=10**11, voxel=0.05, hull=False, points=False)
            raise AssertionError("a run of 10**11 samples finished")
        except UserWarning as w:
            note = str(w)
    elapsed = time.perf_counter() - t
    assert re.search(r"1e11 samples take about \d+ (minutes|hours) at the rate so far", note), note
    assert "KeyboardInterrupt" in note, note
    assert 2.0 <= elapsed < 10.0, elapsed
    # A short run says nothing of its time (its result's warnings, the
    # unlimited joints and the unsettled volume, are another matter).
    with warnings.catch_warnings():
        warnings.filterwarnings("error", message=".*samples take about", category=UserWarning)
        warnings.filterwarnings("ignore", message=".*(without limits|not settled)", category=UserWarning)
        r.workspace(samples=10**5, voxel=0.05, hull=False, points=False)


def test_negative_counts_and_seeds_name_their_parameter() -> None:
    robot = fkin.robot("puma560")
    Q = robot.random(3)
    for call, name in (
        (lambda: robot.random(-1), "n="),
        (lambda: robot.random(3, seed=-1), "seed="),
        (lambda: robot.workspace(-5), "samples="),
        (lambda: robot.workspace(100, seed=-2), "seed="),
        (lambda: robot.fk(Q, threads=-1), "threads="),
    ):
        try:
            call()
        except ValueError as e:
            assert str(e).startswith(name), e
        else:
            raise AssertionError(f"a negative {name} was accepted")


def _parallel_work_in_a_child(_: int) -> tuple[float, float]:
    import warnings

    robot = fkin.robot("ur5")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        w = robot.workspace(20000, voxel=0.05, points=False)
    return float(robot.fk(np.zeros((100000, 6)))[:, 0, 3].sum()), w.voxel_volume


@pytest.mark.skipif(sys.platform != "linux", reason="fork is the default start method on Linux only")
def test_a_forked_process_runs_batches_and_workspaces_after_its_parent_did() -> None:
    # The parent starts its thread pools first; a child forked from it has
    # none of their threads ("fork" is multiprocessing's default on Linux).
    import multiprocessing
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        here = _parallel_work_in_a_child(0)
    with multiprocessing.get_context("fork").Pool(2) as pool:
        there = pool.map_async(_parallel_work_in_a_child, range(2)).get(timeout=60)
    assert there == [here, here]


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="counts threads in /proc")
def test_a_scan_over_thread_counts_leaves_a_bounded_number_of_threads() -> None:
    import os

    def threads_now() -> int:
        return len(os.listdir("/proc/self/task"))

    robot = fkin.robot("ur5")
    Q = robot.random(64 * 256, seed=1)
    for n in range(2, 41):
        robot.fk(Q, threads=n)
    # Kept pools: the 4 most recent sizes, at most 37 + 38 + 39 + 40 threads
    # (a pool per size ever asked for held 819). Dropped pools' threads
    # end soon after; allow them a moment.
    deadline = time.monotonic() + 5.0
    while threads_now() > 200 and time.monotonic() < deadline:
        time.sleep(0.05)
    assert threads_now() <= 200, threads_now()
