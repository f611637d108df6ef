#!/usr/bin/env python3
"""fkin from Python side by side with Pinocchio and Robotics Toolbox, in one run.

    pip install ./crates/fkin-py pin example-robot-data roboticstoolbox-python
    python scripts/bench_python.py [--runs 7] [--batch 100000]

1. one `robot.fk(q)` call for the UR5 of example-robot-data (end-effector
   pose as a numpy 4x4) vs Pinocchio's `framesForwardKinematics` +
   `data.oMf[id].homogeneous`, both from Python;
2. batched `robot.fk(Q)` (Q: batch x 6, end-effector poses, one thread) vs
   the same Rust batch path timed inside Rust (no Python around it), vs
   Pinocchio's Python loop, vs Robotics Toolbox's `ets().eval(Q)` (its C
   path, on its standard-DH Puma 560 with fkin's copy of that table).

Each figure is the median over --runs runs (and the fastest run beside it:
the machine may be shared). Not run in CI.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import sysconfig
import time
from pathlib import Path
from typing import Callable

import numpy as np
import pinocchio as pin
import roboticstoolbox as rtb

import fkin
from fkin import _fkin


def per_call(f: Callable[[], object], calls: int, runs: int) -> tuple[float, float]:
    """Median and fastest seconds per call over `runs` runs of `calls` calls."""
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        for _ in range(calls):
            f()
        times.append((time.perf_counter() - start) / calls)
    return statistics.median(times), min(times)


def per_batch(f: Callable[[], object], runs: int) -> tuple[float, float]:
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return statistics.median(times), min(times)


def row(label: str, t: tuple[float, float], unit_n: int = 1) -> None:
    med, best = t[0] / unit_n, t[1] / unit_n
    print(f"| {label} | {med * 1e9:,.0f} ns | {best * 1e9:,.0f} ns |")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--batch", type=int, default=100_000)
    parser.add_argument("--calls", type=int, default=20_000)
    args = parser.parse_args()

    share = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share"
    urdf = share / "example-robot-data" / "robots" / "ur_description" / "urdf" / "ur5_robot.urdf"
    ur5 = fkin.load(urdf, package_dirs=[share])
    model = pin.buildModelFromUrdf(str(urdf))
    data = model.createData()
    tip = "tool0"
    fid = model.getFrameId(tip, pin.BODY)
    q = ur5.random(seed=1)
    qp = q.copy()  # all six UR5 joints are revolute: the same q layout in Pinocchio
    order = [model.joints[model.getJointId(n)].idx_q for n in ur5.joint_names]
    qp[order] = q
    pin.framesForwardKinematics(model, data, qp)
    assert np.allclose(ur5.fk(q, tip), data.oMf[fid].homogeneous, atol=1e-9)

    print(f"Python {platform.python_version()}, numpy {np.__version__}, Pinocchio {pin.__version__}, "
          f"Robotics Toolbox {rtb.__version__}, fkin {fkin.__version__}; {args.runs} runs, median (fastest)")
    print()
    print("| one end-effector pose from Python (ur5) | median | fastest |")
    print("|---|---|---|")
    t_fkin = per_call(lambda: ur5.fk(q, tip), args.calls, args.runs)

    def pin_one() -> object:
        pin.framesForwardKinematics(model, data, qp)
        return data.oMf[fid].homogeneous

    t_pin = per_call(pin_one, args.calls, args.runs)
    row("fkin `robot.fk(q, 'tool0')`", t_fkin)
    row("Pinocchio `framesForwardKinematics` + `oMf[id].homogeneous`", t_pin)
    print(f"\nratio fkin / Pinocchio: {t_fkin[0] / t_pin[0]:.2f} (median), {t_fkin[1] / t_pin[1]:.2f} (fastest)\n")

    n = args.batch
    Q = ur5.random(n, seed=2)
    Qp = np.empty_like(Q)
    Qp[:, order] = Q
    print(f"| batched end-effector poses, {n:,} x 6, one thread | per configuration, median | fastest |")
    print("|---|---|---|")
    out = np.empty((n, 4, 4))
    t_batch = per_batch(lambda: ur5.fk(Q, tip, out=out, threads=1), args.runs)
    t_new = per_batch(lambda: ur5.fk(Q, tip, threads=1), args.runs)
    rust = _fkin._bench_forward(ur5, Q, tip, args.runs)
    t_rust = (statistics.median(rust), min(rust))

    def pin_loop() -> object:
        res = np.empty((n, 4, 4))
        for i in range(n):
            pin.framesForwardKinematics(model, data, Qp[i])
            res[i] = data.oMf[fid].homogeneous
        return res

    t_pin_loop = per_batch(pin_loop, max(1, args.runs // 2))
    row("ur5: fkin `robot.fk(Q, out=...)`", t_batch, n)
    row("ur5: fkin `robot.fk(Q)` (new output array)", t_new, n)
    row("ur5: the Rust batch path, timed in Rust", t_rust, n)
    row("ur5: Pinocchio Python loop", t_pin_loop, n)
    puma_rtb = rtb.models.DH.Puma560()
    puma = fkin.robot("puma560-sdh")
    Qpuma = puma.random(n, seed=3)
    assert np.allclose(puma.fk(Qpuma[:100]), puma_rtb.ets().eval(Qpuma[:100]), atol=1e-9)
    ets = puma_rtb.ets()
    t_rtb = per_batch(lambda: ets.eval(Qpuma), args.runs)
    t_puma = per_batch(lambda: puma.fk(Qpuma, threads=1), args.runs)
    row("puma560-sdh: fkin `robot.fk(Q)`", t_puma, n)
    row("puma560-sdh: Robotics Toolbox `ets().eval(Q)`", t_rtb, n)
    print()
    print(f"binding overhead (robot.fk(Q, out=) / Rust path): {t_batch[0] / t_rust[0]:.2f} median, "
          f"{t_batch[1] / t_rust[1]:.2f} fastest")
    print(f"new output array: {t_new[0] / t_rust[0]:.2f} median")
    print(f"Pinocchio Python loop / fkin batch: {t_pin_loop[0] / t_new[0]:.1f}x")
    print(f"Robotics Toolbox ets().eval / fkin batch (Puma): {t_rtb[0] / t_puma[0]:.1f}x")


if __name__ == "__main__":
    main()
