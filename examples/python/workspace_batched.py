"""The reachable workspace of the Puma 560 two ways: fkin's Monte Carlo
analysis (volumes, hull, convergence, a PLY cloud), and a plain batched FK
of random configurations whose positions numpy bins into voxels.

    python examples/python/workspace_batched.py [out.ply]
"""

from __future__ import annotations

import sys

import numpy as np
import numpy.typing as npt

import fkin


def main() -> None:
    robot = fkin.robot("puma560")

    w = robot.workspace(samples=1_000_000, seed=0, dexterity=True)
    print(w)
    # A volume (None only for a planar workspace, which has an area).
    assert w.voxel_volume is not None and w.interior_volume is not None
    print(f"voxel {w.voxel} m: volume {w.voxel_volume:.4f} m^3 (interior {w.interior_volume:.4f}), hull {w.hull_volume}")
    print(f"dexterous volume {w.dexterous_volume} m^3 of {w.voxel_volume} m^3 reached")
    for samples, cells, volume, change in w.convergence:
        print(f"  {samples:>8} samples: {cells:>7} voxels, {volume:.4f} m^3, change {change}")
    if len(sys.argv) > 1:
        w.to_ply(sys.argv[1])
        print("wrote", sys.argv[1])

    # The same idea by hand: batched positions, then voxel counting in numpy.
    Q = robot.random(1_000_000, seed=0)
    P = robot.positions(Q)  # (N, 3), computed with the GIL released
    occupied = np.unique(np.floor(P / w.voxel).astype(np.int64), axis=0)
    print(f"by hand: {len(occupied)} voxels of {w.voxel} m -> {len(occupied) * w.voxel**3:.4f} m^3")

    # Every link pose as float32 (what a learning pipeline takes): the
    # float64 result rounded once, half the memory.
    poses: npt.NDArray[np.float32] = robot.fk(Q[:100_000], frames="all", dtype=np.float32)
    print(f"float32 poses {poses.shape}, {poses.nbytes / 1e6:.0f} MB")


if __name__ == "__main__":
    main()
