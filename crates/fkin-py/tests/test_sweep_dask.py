"""The Dask design sweep of examples/python gives the single-process numbers."""

from __future__ import annotations

import importlib.util
import os
import sys
import warnings

from conftest import REPO

EXAMPLES = REPO / "examples" / "python"


def test_dask_local_cluster_sweep_equals_the_single_process_run() -> None:
    # Worker processes import the example module by name.
    os.environ["PYTHONPATH"] = os.pathsep.join(filter(None, [str(EXAMPLES), os.environ.get("PYTHONPATH")]))
    sys.path.insert(0, str(EXAMPLES))
    spec = importlib.util.spec_from_file_location("sweep_dask", EXAMPLES / "sweep_dask.py")
    assert spec is not None and spec.loader is not None
    sweep = importlib.util.module_from_spec(spec)
    sys.modules["sweep_dask"] = sweep
    spec.loader.exec_module(sweep)
    single = sweep.sweep_single(samples=20_000, seed=7)
    distributed = sweep.sweep_dask(samples=20_000, seed=7, workers=3)
    assert len(single) == 9
    assert distributed == single
    # Longer links reach further and sweep more volume.
    by = {(r.a2, r.d4): r for r in single}
    assert by[(0.48, 0.48)].reach > by[(0.38, 0.38)].reach
    assert by[(0.48, 0.48)].voxel_volume > by[(0.38, 0.38)].voxel_volume
    # At the example's own 10^6 samples a design's volume is settled: no
    # such warning (with 2 cm voxels every design warned, 3 samples a voxel).
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        nominal = sweep.evaluate(0.4318, 0.4331, 1_000_000, 0)
    unsettled = [str(w.message) for w in caught if "not settled" in str(w.message)]
    assert not unsettled, unsettled
    assert 2.9 < nominal.voxel_volume < 3.3
