"""Timing a run cannot keep: control periods and pushes that are not whole physics steps.

The plant advances whole physics steps (1 / plant.physics_rate_hz) per control period
(mpc.delta_s) and holds a push for whole physics steps, so both must be multiples of the
physics step; otherwise the run would stop at its first tick. Checked with the other cross-key
rules, so `ismpc validate` and `ismpc run` reject such a file (exit 2) before anything runs.
"""
from __future__ import annotations

from typing import Any, Callable

from ismpc.orchestrator.config import PlantConfig

_TOL = 1e-6   # in physics steps, as the plant checks it


def _steps(duration_s: float, rate_hz: float) -> float | None:
    """duration_s in whole physics steps; None when it is not a positive whole number of them."""
    n = duration_s * rate_hz
    return n if round(n) >= 1 and abs(n - round(n)) <= _TOL else None


def timing_problems(values: dict[str, Any], robot_delta_s: Callable[[str], float | None]) -> list[tuple[list, str]]:
    """(key path tokens, message) for each setting whose timing the plant cannot keep."""
    plant = values.get("plant") or {}
    rate_hz = plant.get("physics_rate_hz", PlantConfig.physics_rate_hz)
    if not isinstance(rate_hz, (int, float)) or rate_hz <= 0:
        return []
    step_s = 1.0 / rate_hz
    rate_note = f"plant.physics_rate_hz = {rate_hz:g}"
    out = []
    mpc = values.get("mpc") or {}
    delta_s = mpc.get("delta_s")
    if delta_s is None and isinstance(values.get("robot"), str):
        delta_s = robot_delta_s(values["robot"])
    if isinstance(delta_s, (int, float)) and delta_s > 0 and _steps(delta_s, rate_hz) is None:
        where = ["mpc", "delta_s"] if "delta_s" in mpc else ["plant", "physics_rate_hz"]
        whole = max(1, round(delta_s * rate_hz))
        out.append((where, f"the control period {delta_s:g} s is not a whole number "
                           f"of physics steps of {step_s:g} s ({rate_note}); use a multiple, e.g. "
                           f"{whole * step_s:g} s, or change plant.physics_rate_hz"))
    for i, push in enumerate(values.get("pushes") or []):
        d = push.get("duration_s") if isinstance(push, dict) else None
        if isinstance(d, (int, float)) and d > 0 and _steps(d, rate_hz) is None:
            whole = max(1, round(d * rate_hz))
            out.append((["pushes", i, "duration_s"], f"{d:g} s is not a whole number of physics steps "
                        f"of {step_s:g} s ({rate_note}); use a multiple, e.g. {whole * step_s:g} s"))
    return out
