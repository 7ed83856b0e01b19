"""Compiled kernels of the MPC tick (numba), with their cache next to the sources.

The tick is a few hundred operations on arrays of at most P + 1 = 181 numbers;
as numpy calls each costs microseconds of dispatch, compiled loops cost
nanoseconds. Kernels are compiled on first use and cached on disk
(`__pycache__` beside the module, or numba's user cache when that folder is
read-only), so only the first process after a change pays the compilation.
No fastmath: the kernels round as the IEEE operations they spell out.
"""
from __future__ import annotations

import numba

kernel = numba.njit(cache=True, nogil=True)
