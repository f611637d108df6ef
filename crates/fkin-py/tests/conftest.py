"""Shared fixtures: the repository root and the URDFs of example-robot-data."""

from __future__ import annotations

import os
import shutil
import sysconfig
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]

# Craig's modified-DH Puma 560 (Introduction to Robotics, ch. 3): (alpha_{i-1}, a_{i-1}, d_i).
PUMA560_MDH = [
    (0.0, 0.0, 0.0),
    (-1.5707963267948966, 0.0, 0.0),
    (0.0, 0.4318, 0.1491),
    (-1.5707963267948966, 0.0203, 0.4331),
    (1.5707963267948966, 0.0, 0.0),
    (-1.5707963267948966, 0.0, 0.0),
]
Q_REF = [0.1, -0.5, 0.8, 0.2, 0.4, -0.3]


@pytest.fixture(scope="session")
def erd_share() -> Path:
    """example-robot-data's share folder (package:// URIs resolve against it)."""
    share = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share"
    robots = share / "example-robot-data" / "robots"
    assert robots.is_dir(), f"example-robot-data is not installed (no {robots}); pip install example-robot-data"
    return share


@pytest.fixture(scope="session")
def fkin_cli() -> str:
    """The fkin command-line tool ($FKIN_CLI, target/debug/fkin, or on PATH)."""
    for candidate in (os.environ.get("FKIN_CLI"), str(REPO / "target" / "debug" / "fkin"), shutil.which("fkin")):
        if candidate and Path(candidate).is_file():
            return candidate
    raise AssertionError("the fkin CLI is needed: cargo build -p fkin-cli, or set FKIN_CLI")


def pytest_sessionstart(session: pytest.Session) -> None:
    """Under CI the package must come from the installed wheel, not the source tree."""
    import fkin

    if os.environ.get("FKIN_EXPECT_INSTALLED"):
        where = Path(fkin.__file__).resolve()
        assert "site-packages" in where.parts, f"fkin was imported from {where}, not from the installed wheel"
