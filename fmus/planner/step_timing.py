"""Step duration, length and gait mode from a commanded speed (paper section 6); the C++ core
(fmus/native/src/planner/stance.cpp, through ismpc._native) computes them."""
from __future__ import annotations

from dataclasses import dataclass

from ismpc.fmus.common.plan import Mode
from ismpc.fmus.planner._convert import core, params_in
from ismpc.fmus.planner.params import PlannerParams


@dataclass(frozen=True)
class StepTiming:
    """One step for a commanded speed: T = single_support_s + transition_s (s), L = v T (m)."""

    duration_s: float        # T
    length_m: float          # L = v T
    single_support_s: float  # (1 - double_support_fraction) T
    transition_s: float      # double support (walk) or flight (run): double_support_fraction T
    mode: Mode               # "run" when L > L_max, else "walk"


def step_duration_s(speed_mps: float, params: PlannerParams) -> float:
    """T = T_bar (alpha + v_bar) / (alpha + v), from Delta L = alpha Delta T (section 6), before
    any rounding to params.time_quantum_s."""
    v = abs(speed_mps)
    return params.T_bar_s * (params.alpha + params.v_bar_mps) / (params.alpha + v)


def step_timing(speed_mps: float, params: PlannerParams) -> StepTiming:
    """Duration, length, phase split and mode of a step at speed |speed_mps| (m/s).

    v = 0 gives stepping in place (L = 0) with T = T_bar (alpha + v_bar) / alpha. With
    params.time_quantum_s > 0 the duration and then the transition are rounded to multiples of
    it (at least one quantum each phase) and L = v T uses the rounded T, so L / T = v holds.
    The C++ core computes it.
    """
    return StepTiming(*core.step_timing(speed_mps, params_in(params)))
