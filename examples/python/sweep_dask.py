"""A Puma 560 design sweep on Dask: link length a2 x forearm length d4, the
reachable workspace of each variant by Monte Carlo (10^6 samples each, fixed
seeds), one task per design, on a LocalCluster of worker processes or on a
real cluster (--scheduler tcp://HOST:8786).

    python examples/python/sweep_dask.py                 # 4 worker processes here
    python examples/python/sweep_dask.py --single        # the same sweep in this process
    python examples/python/sweep_dask.py --scheduler tcp://10.0.0.5:8786

Every task is a pure function of its design and seed, so the numbers are the
same whichever worker runs it, and the same as the single-process run.
"""

from __future__ import annotations

import argparse
import math
from dataclasses import dataclass
from typing import Optional

import fkin

# Craig's modified-DH Puma 560: (alpha_{i-1}, a_{i-1}, d_i); a2 is row 3's a, d4 row 4's d.
PUMA560_MDH = [
    (0.0, 0.0, 0.0),
    (-math.pi / 2, 0.0, 0.0),
    (0.0, 0.4318, 0.1491),
    (-math.pi / 2, 0.0203, 0.4331),
    (math.pi / 2, 0.0, 0.0),
    (-math.pi / 2, 0.0, 0.0),
]
A2 = [0.38, 0.4318, 0.48]
D4 = [0.38, 0.4331, 0.48]


@dataclass(frozen=True)
class Result:
    """The workspace of one design."""

    a2: float
    d4: float
    seed: int
    samples: int
    voxel_volume: float
    interior_volume: float
    reach: float


def puma(a2: float, d4: float) -> fkin.Robot:
    """The Puma 560 with link length a2 and forearm length d4 (metres)."""
    rows = [list(r) for r in PUMA560_MDH]
    rows[2][1] = a2
    rows[3][2] = d4
    return fkin.DH([tuple(r) for r in rows], convention="modified", name=f"puma a2={a2} d4={d4}")


def evaluate(a2: float, d4: float, samples: int, seed: int) -> Result:
    """One task: a fixed 5 cm voxel (the Puma's default; at 10^6 samples a
    finer one holds too few samples a voxel for a settled volume), one thread
    (the cluster gives the parallelism)."""
    w = puma(a2, d4).workspace(samples=samples, voxel=0.05, seed=seed, hull=False, points=False, threads=1)
    # A volume (None only for a planar workspace, which has an area).
    assert w.voxel_volume is not None and w.interior_volume is not None
    return Result(a2, d4, seed, w.samples, w.voxel_volume, w.interior_volume, w.reach[1])


def designs(seed: int) -> list[tuple[float, float, int]]:
    """Every (a2, d4) pair, each with its own seed."""
    return [(a2, d4, seed + i) for i, (a2, d4) in enumerate((a, d) for a in A2 for d in D4)]


def sweep_single(samples: int, seed: int = 0) -> list[Result]:
    """The sweep in this process, one design after another."""
    return [evaluate(a2, d4, samples, s) for a2, d4, s in designs(seed)]


def sweep_dask(samples: int, seed: int = 0, workers: int = 4, scheduler: Optional[str] = None) -> list[Result]:
    """The sweep as Dask tasks: on `scheduler`, or on a LocalCluster of `workers` processes."""
    from dask.distributed import Client, LocalCluster

    # (distributed's constructors and gather/close carry no type annotations.)
    if scheduler is None:
        cluster = LocalCluster(  # type: ignore[no-untyped-call]
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None
        )
        client = Client(cluster)  # type: ignore[no-untyped-call]
    else:
        cluster = None
        client = Client(scheduler)  # type: ignore[no-untyped-call]
    try:
        futures = [client.submit(evaluate, a2, d4, samples, s, pure=True) for a2, d4, s in designs(seed)]
        results: list[Result] = client.gather(futures)  # type: ignore[no-untyped-call]
        return results
    finally:
        client.close()  # type: ignore[no-untyped-call]
        if cluster is not None:
            cluster.close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--samples", type=int, default=1_000_000, help="samples per design")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--workers", type=int, default=4, help="LocalCluster worker processes")
    parser.add_argument("--scheduler", help="address of a running Dask scheduler")
    parser.add_argument("--single", action="store_true", help="run in this process, without Dask")
    args = parser.parse_args()
    if args.single:
        results = sweep_single(args.samples, args.seed)
    else:
        results = sweep_dask(args.samples, args.seed, args.workers, args.scheduler)
    print(f"{'a2 (m)':>8} {'d4 (m)':>8} {'volume (m^3)':>13} {'interior':>10} {'reach (m)':>10}")
    for r in results:
        print(f"{r.a2:8.4f} {r.d4:8.4f} {r.voxel_volume:13.6f} {r.interior_volume:10.6f} {r.reach:10.4f}")


if __name__ == "__main__":
    main()
