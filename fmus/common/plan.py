"""Footstep plans: what the planner produces and the MPC and kinematics consume.

Timing convention (paper section 5): step j starts at start_s with a single
support phase on footstep j of duration single_support_s, followed by a
transition of duration transition_s toward footstep j + 1: a double support
phase when mode is "walk", a flight phase when mode is "run". So step j ends
(and step j + 1 starts) at start_s + single_support_s + transition_s.

Footstep j + 1 touches the ground at the start of step j's transition when
step j walks (double support begins), and at the start of step j + 1 when
step j runs (end of the flight).

The first footstep of a plan may be a stance (side "both"): the midpoint of
the two feet of a robot standing still, with single_support_s = 0 and a
double support transition toward the first real footstep.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

Mode = Literal["walk", "run"]
Side = Literal["left", "right", "both"]


@dataclass(frozen=True)
class Region:
    """Axis-aligned convex region (world frame, m) where a footstep centre may be placed, eq. (14)."""

    x_min_m: float
    x_max_m: float
    y_min_m: float
    y_max_m: float


@dataclass(frozen=True)
class Footstep:
    """One footstep of the plan and the step that starts on it."""

    x_m: float
    y_m: float
    z_m: float
    yaw_rad: float
    start_s: float            # t_s^j: start of the single support on this footstep
    single_support_s: float   # T_ss^j
    transition_s: float       # double support (walk) or flight (run) after the single support
    mode: Mode                # how the robot reaches footstep j + 1
    com_height_m: float       # h^j: reference CoM height over the ZMP during this step
    side: Side = "both"
    region: Region | None = None   # ground patch region of eq. (14); None: unconstrained
    slope_rad: float = 0.0         # pitch of the ground under this footstep (ramp), rising along +x

    @property
    def end_s(self) -> float:
        """End of this step (start of the next one)."""
        return self.start_s + self.single_support_s + self.transition_s


@dataclass(frozen=True)
class Plan:
    """A footstep plan over (at least) the preview horizon; footsteps[0] is the current support."""

    footsteps: tuple[Footstep, ...]

    def __post_init__(self) -> None:
        from ismpc.fmus.common.errors import PlanError

        if not self.footsteps:
            raise PlanError("a plan needs at least one footstep (the current support)")
        for i in range(1, len(self.footsteps)):
            prev, cur = self.footsteps[i - 1], self.footsteps[i]
            if abs(cur.start_s - prev.end_s) > 1e-9:
                raise PlanError(
                    f"footstep {i} starts at {cur.start_s:.6f} s but step {i - 1} ends at "
                    f"{prev.end_s:.6f} s: steps must follow each other without gaps"
                )
