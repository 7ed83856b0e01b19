"""What a benchmark ran on (the benchmark runs with one BLAS thread, see blas_threads)."""
from __future__ import annotations

import os
import platform
import sys
from importlib import metadata

_PACKAGES = ("numpy", "scipy", "numba", "proxsuite", "qpsolvers", "daqp", "quadprog", "clarabel", "fmpy",
             "threadpoolctl")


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
