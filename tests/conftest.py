"""Fixtures shared by several test files."""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest


@pytest.fixture(scope="session")
def host(tmp_path_factory) -> Path:
    """The C host tests/native/fmi2_host.c, compiled warning-free (tests/native/host.py)."""
    from native.host import compile_host

    if shutil.which("cc") is None:
        pytest.skip("no C compiler (cc) found")
    return compile_host(tmp_path_factory.mktemp("fmi2_host"))


@pytest.fixture
def python_kinematics(monkeypatch):
    """The kinematic controller's Python implementation (KinematicController.use_native_core off):
    for the tests of its internals (its ``state``), the twin of the C++ core that runs by default."""
    from ismpc.fmus.kinematics.controller import KinematicController

    monkeypatch.setattr(KinematicController, "use_native_core", False)
