"""Forward lean of the chest in a crouch: the upper body's weight moves forward so the hips can go back.

In a deep crouch at a walking stride the CoM runs ahead of the stance ankle by half a stride;
with an upright trunk the hips stay over the CoM and the stance shank must lean forward more
than the ankle's dorsiflexion limit allows (HRP-4: -56.7 deg), so the IK misses the CoM. Leaning
the chest forward (CHEST_P, up to +30 deg on HRP-4) carries the upper body's mass ahead of the
hips, which then move back over the ankle. The lean grows linearly with the depth of the
crouch below start_m, from 0 to max_rad at full_m (``CrouchLean``, per robot: robot.yaml
``crouch``), and follows the plan's reference CoM height h(t), blended over each double support
as the MPC's (paper eq. (11)), so that it changes slowly and continuously. The waist stays
upright: only the chest joint leans. The controller applies it to walking plans only.
"""
from __future__ import annotations

from dataclasses import dataclass

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.common.plan import Plan


@dataclass(frozen=True)
class CrouchLean:
    """Chest lean law: 0 at or above start_m, max_rad at or below full_m (h in m), linear between."""

    start_m: float
    full_m: float
    max_rad: float

    def __post_init__(self) -> None:
        if not self.start_m > self.full_m or not self.max_rad >= 0.0:
            raise ConfigError(f"crouch lean: need start_m > full_m and max_rad >= 0, got {self}")

    def lean_rad(self, h_m: float) -> float:
        """Forward chest lean (rad) for a reference CoM height h_m (m)."""
        if h_m >= self.start_m:
            return 0.0
        if h_m <= self.full_m:
            return self.max_rad
        return self.max_rad * (self.start_m - h_m) / (self.start_m - self.full_m)


def plan_height_m(plan: Plan, step_index: int, t_s: float) -> float:
    """Reference CoM height over the ZMP (m) at t_s in step step_index: h^j in the single
    support, linear from h^j to h^{j+1} over the transition (the MPC's timeline)."""
    steps = plan.footsteps
    j = min(max(step_index, 0), len(steps) - 1)
    step = steps[j]
    if j + 1 >= len(steps) or step.transition_s <= 0.0:
        return step.com_height_m
    slide = (t_s - step.start_s - step.single_support_s) / step.transition_s
    slide = min(max(slide, 0.0), 1.0)
    return step.com_height_m + slide * (steps[j + 1].com_height_m - step.com_height_m)

