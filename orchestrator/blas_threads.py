"""One BLAS thread for the MPC: its matrices are tens of rows, and a multi-threaded BLAS wakes
its sleeping threads for each small product (a stall of a millisecond when the other cores are
busy, e.g. with the physics). single_blas_thread() limits every OpenBLAS loaded in the process
(numpy's and scipy's) for the duration of a `with` block: threadpoolctl when installed,
otherwise each library's own openblas_set_num_threads through ctypes (scipy's wheels export
them with prefixed symbol names, e.g. scipy_openblas_set_num_threads64_). OPENBLAS_NUM_THREADS
only acts before numpy is imported.
"""
from __future__ import annotations

import contextlib
import ctypes
import os
from typing import Iterator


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
