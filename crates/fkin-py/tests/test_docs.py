"""The README's Python example and the examples/python scripts run and print what they say."""

from __future__ import annotations

import contextlib
import io
import re
import runpy
import sys

from conftest import REPO


def test_readme_python_example_prints_the_puma560_reference_numbers() -> None:
    readme = (REPO / "README.md").read_text()
    section = readme.split("## Python\n", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.S)
    assert code is not None
    lines = code.group(1).strip().splitlines()
    assert len(lines) <= 10
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code.group(1), "README.md", "exec"), {})
    printed = out.getvalue().splitlines()
    assert printed[0].split() == ["[", "0.4521", "0.1491", "-0.4331]"]
    assert printed[1].split() == ["[", "0.254108", "0.175344", "-0.212739]"]
    assert printed[2] == "(100000, 4, 4) (100000, 6, 6)"


def test_numpy_example_agrees_with_fkin() -> None:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        runpy.run_path(str(REPO / "examples/python/dh_numpy_vs_fkin.py"), run_name="__main__")
    text = out.getvalue()
    assert "numpy, q:       [ 0.254108  0.175344 -0.212739]" in text
    assert "fkin,  q:       [ 0.254108  0.175344 -0.212739]" in text
    worst = float(re.search(r"largest difference from numpy (\S+)", text).group(1))  # type: ignore[union-attr]
    assert worst < 1e-12


def test_workspace_example_counts_the_same_voxels_by_hand(tmp_path: object) -> None:
    out = io.StringIO()
    argv = sys.argv
    sys.argv = ["workspace_batched.py"]
    try:
        with contextlib.redirect_stdout(out):
            runpy.run_path(str(REPO / "examples/python/workspace_batched.py"), run_name="__main__")
    finally:
        sys.argv = argv
    text = out.getvalue()
    volume = re.search(r"^voxel \S+ m: volume (\S+) m\^3 \(interior", text, re.M)
    by_hand = re.search(r"by hand: \d+ voxels of \S+ m -> (\S+) m\^3", text)
    assert volume is not None and by_hand is not None
    assert volume.group(1) == by_hand.group(1)
