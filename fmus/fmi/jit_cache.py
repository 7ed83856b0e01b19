"""Compiled kernels carried inside an FMU (the MPC's numba cache, see fmus/mpc/jit.py).

numba keeps a compiled function next to its source and trusts it while the
source file has the modification time and size it had at compilation. An FMU
is unpacked anew by each host, which gives its files new times: the FMU build
therefore sets one fixed time on the bundled sources before compiling them,
and the FMU sets the same time again when it is loaded, before its modules
are imported. A host on another CPU, or a read-only unpacked folder, only
loses the cache: numba then compiles on first use.
"""
from __future__ import annotations

import os
from pathlib import Path

SOURCE_TIME_S = 1_600_000_000    # the modification time of an FMU's bundled sources
_PACKAGE_ROOT = Path(__file__).resolve().parents[2]


def stamp_sources(root: Path) -> None:
    """Give every .py file under root the fixed modification time."""
    for path in Path(root).rglob("*.py"):
        os.utime(path, (SOURCE_TIME_S, SOURCE_TIME_S))


def restore_source_stamps() -> None:
    """Inside an FMU (a renamed copy of ismpc), give the bundled sources their build-time
    modification time again; in the ismpc package itself, do nothing."""
    if __name__.split(".")[0] == "ismpc":
        return
    try:
        stamp_sources(_PACKAGE_ROOT)
    except OSError:      # a read-only folder: numba compiles instead
        pass
