"""runs/<name>/summary.json: the documented shape (SCENARIOS.md), built and written atomically.

    {"name": ..., "passed": bool,
     "criteria": {"<criterion>": {"passed": bool, "value": number|null, "limit": number|null}},
     "metrics": {<METRICS keys in this order>, then any other metrics}}

Numbers are plain JSON numbers; NaN and infinities become null.
"""
from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from ismpc.orchestrator.scenario.criteria import CriterionResult

SUMMARY_FILE = "summary.json"

# Metric key -> description (units in the names); every run writes all of them (null when unknown).
METRICS: dict[str, str] = {
    "sim_time_s": "simulated time reached, s (less than duration_s after a fall)",
    "wall_time_s": "wall-clock time of the simulation loop, s",
    "real_time_factor": "sim_time_s / wall_time_s (> 1: faster than real time)",
    "progress_m": "CoM x at the end minus CoM x at the start, m",
    "max_speed_mps": "highest CoM x speed averaged over any 1 s window, m/s",
    "fell_at_s": "simulated time of the fall, s; null when the robot did not fall",
    "mpc_tick_ms_median": "median wall time of one MPC tick (QP-z and QP-xy), ms",
    "qp_failures": "MPC ticks whose QP failed and used the fallback",
    "flights": "planned flight phases (running) started before the end or the fall; null without "
               "MPC phases",
    "flights_airborne": "of those, the flights during which no sole touched the ground (physics plant); "
                        "null on the model plant",
    "flights_landed_early": "of the others, the flights whose only contact was the landing foot in "
                            "their last control period (less than one period before the planned "
                            "touchdown); null on the model plant",
    "flights_airborne_fraction": "flights_airborne / flights; null on the model plant or without "
                                 "flights",
    "fall_reason": "how the robot fell (which link touched the ground, or base too low); null "
                   "when it did not fall",
    "peak_joint_speed_ratio": "max over joints and physics steps of |joint velocity| / its no-load "
                              "speed (physics plant; null on the model plant)",
    "peak_joint_speed_joint": "the joint that set peak_joint_speed_ratio",
    "peak_joint_torque_ratio": "max of |joint torque| / its stall torque (physics plant)",
    "peak_joint_torque_joint": "the joint that set peak_joint_torque_ratio",
    "peak_joint_power_W": "max of a joint's driving power, torque x velocity when both have one "
                          "sign, W (physics plant)",
    "peak_joint_power_joint": "the joint that set peak_joint_power_W",
    "zero_force_support_fraction": "of the physics steps x feet that the plan has on the ground, the "
                                   "share without normal force (physics plant)",
    "zero_force_walking_support_fraction": "zero_force_support_fraction over the supports of standing "
                                           "and walking (every support but a running step's)",
    "zero_force_running_support_fraction": "zero_force_support_fraction over the single supports of "
                                           "running steps (a flight before and after)",
    "grf_tracking_rms_N": "RMS over the control periods of the normal ground force averaged over the "
                          "period minus the MPC's f_z, N (physics plant)",
    "estimator_com_error_rms_m": "RMS over the run of the distance between the estimated and the "
                                 "true CoM, m (physics plant: the controllers read the estimate, "
                                 "docs/sensors.md)",
    "estimator_com_error_max_m": "the largest distance between the estimated and the true CoM, m",
    "estimator_com_velocity_error_rms_mps": "RMS of the norm of the estimated minus the true CoM "
                                            "velocity, m/s",
    "estimator_com_velocity_error_max_mps": "the largest norm of the estimated minus the true CoM "
                                            "velocity, m/s",
}


def _plain(value: Any) -> Any:
    """A JSON-safe Python value: numpy scalars to int/float/bool, non-finite floats to None."""
    if isinstance(value, np.ndarray):
        value = value.tolist()
    elif isinstance(value, np.generic):
        value = value.item()
    if value is None or isinstance(value, (bool, str, int)):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return str(value)


def build_summary(name: str, criteria_results: Mapping[str, CriterionResult],
                  metrics: Mapping[str, Any]) -> dict[str, Any]:
    """The summary.json document: passed when every criterion passed (no criteria: passed)."""
    criteria = {key: {"passed": bool(r.passed), "value": _plain(r.value), "limit": _plain(r.limit)}
                for key, r in criteria_results.items()}
    ordered = {key: _plain(metrics.get(key)) for key in METRICS}
    ordered.update({key: _plain(v) for key, v in metrics.items() if key not in METRICS})
    return {"name": name, "passed": all(c["passed"] for c in criteria.values()),
            "criteria": criteria, "metrics": ordered}


def write_summary(run_dir: str | Path, summary: Mapping[str, Any]) -> Path:
    """Write run_dir/summary.json atomically (temporary file, then rename); returns its path."""
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    target = run_dir / SUMMARY_FILE
    text = json.dumps(summary, indent=2, allow_nan=False) + "\n"
    fd, tmp = tempfile.mkstemp(dir=run_dir, prefix=".summary.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, target)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return target


def metrics_markdown() -> str:
    """A markdown table of the summary.json metrics, for the README."""
    rows = ["| metric | description |", "|---|---|"]
    rows += [f"| `{key}` | {doc} |" for key, doc in METRICS.items()]
    return "\n".join(rows) + "\n"
