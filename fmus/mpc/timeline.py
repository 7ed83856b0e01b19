"""Sampling a footstep plan on the MPC grid: phases and the moving constraint (paper section 5.1).

For each sample t_{k+i} = t_k + i delta, i = 0..P, the moving constraint
centre p_mc = sum_j alpha^j p_f^j (eq. (8)) is a convex combination of at most
two consecutive footsteps: footstep j alone in single support, sliding
linearly from j to j + 1 in double support. In flight the ZMP does not exist;
the same linear slide is used there only for the anticipative tail and for the
reference height z_z, where some value is needed (documented choice).
"""
from __future__ import annotations

import bisect
from dataclasses import dataclass, replace

import numpy as np

from ismpc.fmus.common.plan import Footstep, Plan
from ismpc.fmus.mpc.jit import kernel

SINGLE, DOUBLE, FLIGHT = 0, 1, 2
SIDE_LEFT, SIDE_RIGHT, SIDE_BOTH = 1, -1, 0
_SIDE_CODE = {"left": SIDE_LEFT, "right": SIDE_RIGHT, "both": SIDE_BOTH}
PHASE_NAMES = ("single", "double", "flight")
_EPS_S = 1e-9


@dataclass   # built every tick: a plain dataclass builds 4x faster than a frozen one
class Timeline:
    """The plan sampled at t_k + i delta, i = 0..P (arrays of length P + 1)."""

    t_s: np.ndarray            # sample times
    step: np.ndarray           # index j of the step each sample belongs to
    phase: np.ndarray          # SINGLE / DOUBLE / FLIGHT
    slide: np.ndarray          # alpha of footstep j + 1 (0 in single support)
    z_mc_m: np.ndarray         # height of the moving constraint centre (z_z)
    h_m: np.ndarray            # reference CoM height over the ZMP
    yaw_rad: np.ndarray        # orientation of the moving constraint region
    slope_rad: np.ndarray      # pitch of the supporting ground (0 in flight and double support)
    time_left_s: float         # time left in the current phase at t_k
    footsteps: tuple[Footstep, ...]   # plan footsteps of the window, padded so that step j + 1 exists
    first_index: int                  # index in the plan of footsteps[0]
    window: WindowArrays              # the footsteps' values as arrays
    flight: np.ndarray                # phase == FLIGHT
    tilted: bool                      # some sample has a non-zero slope

    @property
    def support(self) -> np.ndarray:
        return self.phase != FLIGHT


def _padded(footsteps: tuple[Footstep, ...], t_end_s: float) -> tuple[Footstep, ...]:
    """Footsteps extended, if needed, by standing still on the last one until after t_end_s."""
    steps = list(footsteps)
    last = steps[-1]
    if last.end_s <= t_end_s + _EPS_S:
        long_s = t_end_s - last.start_s + 1.0
        steps[-1] = replace(last, single_support_s=long_s, transition_s=0.0, mode="walk")
    # a final duplicate so that footstep j + 1 always exists
    steps.append(replace(steps[-1], start_s=steps[-1].end_s))
    return tuple(steps)


_starts_of: list = [None, None]   # the last plan seen and its start times (plans are immutable)


def _window(plan: Plan, t0_s: float, t1_s: float) -> tuple[int, tuple[Footstep, ...]]:
    """First index and footsteps whose steps overlap [t0_s, t1_s] (one before, for eq. (15))."""
    if _starts_of[0] is not plan:
        _starts_of[:] = [plan, [f.start_s for f in plan.footsteps]]
    starts = _starts_of[1]
    lo = max(bisect.bisect_right(starts, t0_s + _EPS_S) - 2, 0)
    hi = bisect.bisect_right(starts, t1_s + _EPS_S) + 1
    return lo, plan.footsteps[lo:hi]


@dataclass(frozen=True)
class WindowArrays:
    """Per-footstep arrays of a (padded) window: they change only when the window does."""

    steps: tuple[Footstep, ...]
    x: np.ndarray
    y: np.ndarray
    yaw_plan: np.ndarray          # the plan's orientations (yaw below is unwrapped)
    side: np.ndarray              # SIDE_LEFT, SIDE_RIGHT or SIDE_BOTH
    run: np.ndarray               # the step from j to j + 1 runs
    region: np.ndarray            # (J, 4) ground patch x_min, x_max, y_min, y_max (infinite: none)
    start: np.ndarray
    ss: np.ndarray
    tr: np.ndarray
    z: np.ndarray
    h: np.ndarray
    yaw: np.ndarray
    slope: np.ndarray
    inv_tr: np.ndarray            # 1 / transition_s (large for a zero transition)
    transition_phase: np.ndarray  # FLIGHT or DOUBLE: the phase after each single support
    dz: np.ndarray                # z, h, yaw of footstep j + 1 less those of j (0 for the last)
    dh: np.ndarray
    dyaw: np.ndarray


def _window_arrays(steps: tuple[Footstep, ...]) -> WindowArrays:
    yaw_plan = np.array([f.yaw_rad for f in steps])
    yaw = yaw_plan
    if np.any(np.abs(np.diff(yaw)) > np.pi):
        yaw = np.unwrap(yaw)
    tr = np.array([f.transition_s for f in steps])
    run = np.array([f.mode == "run" for f in steps])
    z, h = np.array([f.z_m for f in steps]), np.array([f.com_height_m for f in steps])
    region = np.array([(-np.inf, np.inf, -np.inf, np.inf) if f.region is None else
                       (f.region.x_min_m, f.region.x_max_m, f.region.y_min_m, f.region.y_max_m)
                       for f in steps])
    return WindowArrays(
        steps=steps, x=np.array([f.x_m for f in steps]), y=np.array([f.y_m for f in steps]),
        yaw_plan=yaw_plan, side=np.array([_SIDE_CODE[f.side] for f in steps], dtype=np.int64),
        run=run, region=region, start=np.array([f.start_s for f in steps]),
        ss=np.array([f.single_support_s for f in steps]), tr=tr, z=z, h=h,
        yaw=yaw, slope=np.array([f.slope_rad for f in steps]),
        inv_tr=1.0 / np.maximum(tr, _EPS_S), transition_phase=np.where(run, FLIGHT, DOUBLE),
        dz=_to_next(z), dh=_to_next(h), dyaw=_to_next(yaw))


def _to_next(v: np.ndarray) -> np.ndarray:
    """v[j + 1] - v[j] for each j, 0 for the last."""
    return np.append(np.diff(v), 0.0)


_arrays_of: dict[tuple[Footstep, ...], WindowArrays] = {}   # by window content (small, bounded)


def _arrays(window: tuple[Footstep, ...], t_end_s: float) -> WindowArrays:
    if window[-1].end_s <= t_end_s + _EPS_S:     # padded to the horizon end: not kept
        return _window_arrays(_padded(window, t_end_s))
    arrays = _arrays_of.get(window)
    if arrays is None:
        if len(_arrays_of) >= 16:
            _arrays_of.clear()
        arrays = _arrays_of[window] = _window_arrays(_padded(window, t_end_s))
    return arrays


@kernel
def _sample(t_k_s, delta_s, n_samples, start, ss, inv_tr, transition_phase, z, dz, h, dh, yaw, dyaw,
            slope):
    """Per-sample values, packed (one array is returned faster than several): floats (6, n):
    time, slide, z_mc, h, yaw, slope (in single support); ints (2, n): step index, phase;
    the flight mask; whether some sample is tilted."""
    n = n_samples + 1
    out = np.zeros((6, n))
    ints = np.empty((2, n), np.int64)
    flight = np.zeros(n, np.bool_)
    tilted = False
    jj = max(np.searchsorted(start, t_k_s + _EPS_S, side="right") - 1, 0)
    last = start.shape[0] - 2
    for i in range(n):
        ti = t_k_s + delta_s * i
        out[0, i] = ti
        while jj + 1 < start.shape[0] and start[jj + 1] <= ti + _EPS_S:
            jj += 1
        ji = min(jj, last)
        ints[0, i] = ji
        tau = ti - start[ji]
        if tau < ss[ji] - _EPS_S:
            ints[1, i] = SINGLE
            out[5, i] = slope[ji]
            tilted = tilted or slope[ji] != 0.0
            sl = 0.0
        else:
            ints[1, i] = transition_phase[ji]
            flight[i] = transition_phase[ji] == FLIGHT
            sl = min(max((tau - ss[ji]) * inv_tr[ji], 0.0), 1.0)
        out[1, i] = sl
        out[2, i] = z[ji] + sl * dz[ji]
        out[3, i] = h[ji] + sl * dh[ji]
        out[4, i] = yaw[ji] + sl * dyaw[ji]
    return out, ints, flight, tilted


def sample_plan(plan: Plan, t_k_s: float, delta_s: float, n_samples: int) -> Timeline:
    """Sample the plan at t_k + i delta for i = 0..n_samples."""
    t_end = t_k_s + delta_s * n_samples
    first, window = _window(plan, t_k_s, t_end)
    a = _arrays(window, t_end)
    out, ints, flight, tilted = _sample(
        float(t_k_s), float(delta_s), int(n_samples), a.start, a.ss, a.inv_tr, a.transition_phase,
        a.z, a.dz, a.h, a.dh, a.yaw, a.dyaw, a.slope)
    t, slide, z_mc, h_ref, yaw_mc, slope_s = out
    j, phase = ints
    j0 = int(j[0])
    end = a.start[j0] + a.ss[j0] if phase[0] == SINGLE else a.start[j0] + a.ss[j0] + a.tr[j0]
    left = end - t_k_s
    return Timeline(t_s=t, step=j, phase=phase, slide=slide, z_mc_m=z_mc, h_m=h_ref,
                    yaw_rad=yaw_mc, slope_rad=slope_s, time_left_s=float(max(left, 0.0)),
                    footsteps=a.steps, first_index=first, window=a, flight=flight, tilted=tilted)
