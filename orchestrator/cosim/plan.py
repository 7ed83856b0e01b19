"""Host-side logic of the FMU chain: the landed feet the planner replans from, plan changes, and
the MPC FMU's outputs as an MpcOutput.

Replanning semantics (both routes plan online through ismpc.fmus.planner.online):
the planner FMU replans at every step from the footsteps on the ground at t
(support_at, after the overhang_margin_steps footsteps before them), and
InProcessChain replans at a command change, before the MPC tick, and after the
MPC tick at which a footstep touches down, from where the MPC landed it, the
new plan serving from the next tick on. Both give the same plan at every tick
when the planner FMU is told, at step t, the positions the MPC reported at the
previous tick for the footsteps it had then counted as landed (index <
next_footstep_index), and the planned positions for the others: at the
touchdown tick the touching footstep is still at its planned position (the old
plan is regenerated unchanged), one tick later at its landed one. LandedFeet
computes those planner inputs (an explicit footstep list follows them too).
Footsteps are matched by start_s, which the plan window keeps while it slides.
"""
from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from ismpc.fmus.common.plan import Plan
from ismpc.fmus.mpc import MpcOutput
from ismpc.fmus.planner import support_at

PHASES = ("single", "double", "flight")
SUPPORTS = ("both", "left", "right", "none")
FALLBACKS = ("", "relaxed_stability", "shifted_previous")
QP_STATUS = ("solved", "not solved")   # the MPC FMU's qp_*_status codes 0 and 1
_FIELDS = ("x_m", "y_m", "z_m", "yaw_rad")


class LandedFeet:
    """Where the MPC landed each footstep on the ground (m, world frame), keyed by start_s."""

    def __init__(self) -> None:
        self.xy: dict[float, tuple[float, float]] = {}
        self.last = {"left": (0.0, 0.0), "right": (0.0, 0.0)}

    def update(self, window: Plan, out: MpcOutput) -> None:
        """Record the footsteps the MPC counts as landed after its tick on `window`."""
        rows = {int(i): r for i, r in zip(out.footstep_indices, out.footsteps_m)}
        for i, f in enumerate(window.footsteps[:out.next_footstep_index]):
            if i in rows:
                self.xy[f.start_s] = (float(rows[i][0]), float(rows[i][1]))
        first_s = window.footsteps[0].start_s
        for key in [k for k in self.xy if k < first_s - 1e-9]:   # behind the window: done with
            del self.xy[key]

    def planner_inputs(self, window: Plan, t_s: float) -> dict[str, Any]:
        """Values of the planner's use_measured_feet and {left,right}_foot_{x,y}_m at step t_s,
        from the previous window (the one the MPC last ticked on)."""
        support = support_at(window, t_s)
        feet = dict(self.last)
        measured = False
        stance = None
        for f in support:
            xy = self.xy.get(f.start_s, (f.x_m, f.y_m))
            measured |= xy != (f.x_m, f.y_m)
            if f.side == "both":
                stance = xy
            else:
                feet[f.side] = xy
        if stance is not None:
            # the planner puts a stance at the feet midpoint: keep it where it is (no MPC moves a
            # stance; only rounding could, when a foot beside it landed off its plan)
            sides = [f.side for f in support if f.side != "both"]
            other = {"left": "right", "right": "left"}
            if not sides:
                feet["left"] = feet["right"] = stance
            else:
                fx, fy = feet[sides[0]]
                feet[other[sides[0]]] = (2.0 * stance[0] - fx, 2.0 * stance[1] - fy)
        self.last = feet
        values: dict[str, Any] = {"use_measured_feet": bool(measured)}
        for side, (x, y) in feet.items():
            values[f"{side}_foot_x_m"], values[f"{side}_foot_y_m"] = float(x), float(y)
        return values


def _key(f) -> tuple:
    return (f.x_m, f.y_m, f.z_m, f.yaw_rad, f.side, f.mode, f.com_height_m, f.region, f.slope_rad)


def plan_changed(previous: Plan, new: Plan) -> bool:
    """True when the new window is not the previous one slid on in time: a footstep both cover
    moved or changed, or the step timing changed (start times differ). A final stand that a
    window stretches is no change."""
    old = {f.start_s: _key(f) for f in previous.footsteps}
    new_keys = {f.start_s: _key(f) for f in new.footsteps}
    lo, hi = new.footsteps[0].start_s, min(previous.footsteps[-1].start_s, new.footsteps[-1].start_s)
    overlap_old = {s for s in old if lo <= s <= hi}
    overlap_new = {s for s in new_keys if lo <= s <= hi}
    return overlap_old != overlap_new or any(old[s] != new_keys[s] for s in overlap_new)


def mpc_output(t_s: float, v: Mapping[str, Any], plan_count: int) -> MpcOutput:
    """The MpcOutput of one MPC FMU step from its output values (name -> value). The footstep
    rows are the whole window (index 0 = current support); the horizon predictions
    (zmp_prediction_m, z_prediction_m) do not cross FMI and are empty."""
    def xyz(prefix: str, suffix: str) -> np.ndarray:
        return np.array([v[f"{prefix}{a}{suffix}"] for a in "xyz"], dtype=float)

    rows = np.array([[v[f"footstep[{i}].{f}"] for f in _FIELDS] for i in range(plan_count)], dtype=float)
    return MpcOutput(
        t_s=t_s, com_position_m=xyz("com_ref_", "_m"), com_velocity_mps=xyz("com_ref_v", "_mps"),
        com_acceleration_mps2=xyz("com_ref_a", "_mps2"), zmp_m=xyz("zmp_", "_m"),
        f_z_N=float(v["f_z_N"]), lambda_1ps2=float(v["lambda_1ps2"]),
        com_height_ref_m=float(v["com_height_ref_m"]), footsteps_m=rows,
        footstep_indices=np.arange(plan_count), next_footstep_index=int(v["next_footstep_index"]),
        phase=PHASES[int(v["phase"])], support_side=SUPPORTS[int(v["support_side"])],
        phase_time_left_s=float(v["phase_time_left_s"]),
        qp_z_status=QP_STATUS[int(v["qp_z_status"]) != 0],
        qp_xy_status=QP_STATUS[int(v["qp_xy_status"]) != 0],
        fallback=FALLBACKS[int(v["fallback_kind"])] if v["fallback_active"] else "",
        qp_z_ms=float(v["qp_z_ms"]), qp_xy_ms=float(v["qp_xy_ms"]), tick_ms=float(v["tick_ms"]),
        zmp_prediction_m=np.zeros((0, 2)), z_prediction_m=np.zeros(0))
