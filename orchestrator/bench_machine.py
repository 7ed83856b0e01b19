"""What a benchmark ran on, and one BLAS thread while it runs.

The MPC's matrices are small (tens of rows): a multi-threaded BLAS spends more
time waking its threads than computing, and on a shared 2-core machine the
extra threads compete with the solver. single_blas_thread() limits every
OpenBLAS loaded in the process to one thread for the duration of a `with`
block and restores the previous count after; environment variables are not
touched (OPENBLAS_NUM_THREADS only acts before numpy is imported).
threadpoolctl is used when installed; otherwise the OpenBLAS libraries found
in /proc/self/maps are called through ctypes (numpy's and scipy's wheels ship
them with prefixed symbol names, e.g. scipy_openblas_set_num_threads64_).
"""
from __future__ import annotations

import contextlib
import ctypes
import os
import platform
import sys
from importlib import metadata
from typing import Iterator

_PACKAGES = ("numpy", "scipy", "proxsuite", "qpsolvers", "daqp", "quadprog", "clarabel", "fmpy",
             "pythonfmu", "threadpoolctl")


def cpu_model() -> str:
    """The CPU's model name from /proc/cpuinfo ('' where it is not readable)."""
    try:
        with open("/proc/cpuinfo", encoding="utf-8", errors="replace") as f:
            for line in f:
                if line.lower().startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def machine_info(blas: dict | None = None) -> dict:
    """CPU model, cores, load, Python and package versions (installed ones only)."""
    versions = {}
    for name in _PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            pass
    try:
        load = [round(x, 2) for x in os.getloadavg()]
    except OSError:
        load = []
    info = {
        "cpu_model": cpu_model(),
        "cores": os.cpu_count(),
        "cores_usable": len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None,
        "load_average_1_5_15": load,
        "platform": platform.platform(),
        "python": platform.python_version(),
        "python_implementation": sys.implementation.name,
        "packages": versions,
    }
    if blas is not None:
        info["blas_threads"] = blas
    return info


# -- OpenBLAS thread count through ctypes -----------------------------------------------------
def _openblas_paths() -> list[str]:
    try:
        with open("/proc/self/maps", encoding="utf-8", errors="replace") as f:
            paths = {line.split()[-1] for line in f if "openblas" in line.lower() and "/" in line}
    except OSError:
        return []
    return sorted(p for p in paths if p.startswith("/"))


class _OpenBlas:
    """get/set of one loaded OpenBLAS, whatever its symbol prefix and suffix."""

    def __init__(self, path: str) -> None:
        lib = ctypes.CDLL(path)
        self.path, self.get, self.set = path, None, None
        for prefix in ("", "scipy_"):
            for suffix in ("", "64_"):
                get = getattr(lib, f"{prefix}openblas_get_num_threads{suffix}", None)
                put = getattr(lib, f"{prefix}openblas_set_num_threads{suffix}", None)
                if get is not None and put is not None:
                    get.restype, put.argtypes = ctypes.c_int, [ctypes.c_int]
                    self.get, self.set = get, put
                    return


def openblas_libraries() -> list[_OpenBlas]:
    """The OpenBLAS libraries loaded in this process that expose a thread count."""
    libs = []
    for path in _openblas_paths():
        try:
            lib = _OpenBlas(path)
        except OSError:
            continue
        if lib.get is not None:
            libs.append(lib)
    return libs


def blas_thread_counts() -> dict[str, int]:
    """Library file name -> its current thread count (OpenBLAS only)."""
    return {os.path.basename(lib.path): int(lib.get()) for lib in openblas_libraries()}


@contextlib.contextmanager
def single_blas_thread() -> Iterator[dict]:
    """Limit the BLAS of numpy/scipy to one thread inside the block; yields what was done:
    {"method": "threadpoolctl" | "openblas_ctypes" | "none", "threads": 1, "before": {...}}."""
    import numpy  # noqa: F401  (load the BLAS libraries first, so that they can be limited)

    try:
        import scipy.linalg  # noqa: F401  (scipy's wheel brings its own OpenBLAS)
    except ImportError:
        pass

    before = blas_thread_counts()
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        threadpool_limits = None
    if threadpool_limits is not None:
        with threadpool_limits(limits=1, user_api="blas"):
            yield {"method": "threadpoolctl", "threads": 1, "before": before}
        return
    libs = openblas_libraries()
    if not libs:
        yield {"method": "none", "threads": None, "before": before,
               "note": "no OpenBLAS found and threadpoolctl not installed: BLAS threads unchanged"}
        return
    previous = [int(lib.get()) for lib in libs]
    for lib in libs:
        lib.set(1)
    try:
        yield {"method": "openblas_ctypes", "threads": 1, "before": before,
               "note": "threadpoolctl not installed: OpenBLAS limited through ctypes"}
    finally:
        for lib, n in zip(libs, previous):
            lib.set(n)
