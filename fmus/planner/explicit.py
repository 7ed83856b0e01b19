"""Explicit footstep lists (scenario `footsteps`) turned into a plan, with z from the terrain.

Each listed footstep is the one a swing foot lands on, with the timing of the step that then
starts on it. The plan is:

1. a stance at the start feet midpoint (single support 0, initial_double_support_s, walk);
2. the first support foot where it stands: the foot opposite to the first listed footstep
   (which is on the left of the start heading when it swings the left foot), with the first
   listed footstep's timing and a walking step;
3. the listed footsteps, sides alternating, positions, yaw, timing and mode as given, z, slope
   and region of eq. (14) from the terrain;
4. a final stand: a stance at the midpoint of the last footstep and the other foot's last one
   (where the feet are), transition_s = 0; window() stretches it for ever.

com_height_m, when a listed footstep gives none, is the default lowered under overhangs.

The C++ core builds the plan (fmus/native/src/planner/explicit.cpp, through ismpc._native);
this module reads the listed footsteps.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, Sequence

from ismpc.fmus.common.errors import PlanError
from ismpc.fmus.common.plan import Mode, Plan
from ismpc.fmus.common.terrain import Terrain

from ismpc.fmus.planner._convert import core, params_in, plan_out, start_in, terrain_in
from ismpc.fmus.planner.params import PlannerParams
from ismpc.fmus.planner.stance import StartFeet


@dataclass(frozen=True)
class FootstepSpec:
    """One listed footstep (scenario `footsteps` entry); lengths in m, times in s."""

    x_m: float
    y_m: float
    single_support_s: float
    transition_s: float
    mode: Mode
    yaw_rad: float = 0.0
    com_height_m: float | None = None


def _as_spec(item: Any, index: int) -> FootstepSpec:
    """Accept a FootstepSpec, any object with its attributes, or a mapping with its keys."""
    def get(name: str, default: Any = ...) -> Any:
        value = item.get(name, default) if isinstance(item, Mapping) else getattr(item, name, default)
        if value is ...:
            raise PlanError(f"footsteps[{index}]: missing {name}")
        return value

    spec = FootstepSpec(float(get("x_m")), float(get("y_m")), float(get("single_support_s")),
                        float(get("transition_s")), get("mode"), float(get("yaw_rad", 0.0) or 0.0),
                        get("com_height_m", None))
    if spec.mode not in ("walk", "run"):
        raise PlanError(f"footsteps[{index}].mode must be 'walk' or 'run', got {spec.mode!r}")
    if spec.single_support_s < 0 or spec.transition_s < 0 or spec.single_support_s + spec.transition_s <= 0:
        raise PlanError(f"footsteps[{index}]: single_support_s and transition_s must be >= 0 with a "
                        f"positive sum, got {spec.single_support_s} and {spec.transition_s}")
    if spec.com_height_m is not None and not spec.com_height_m > 0:
        raise PlanError(f"footsteps[{index}].com_height_m must be positive, got {spec.com_height_m!r}")
    return spec


def explicit_plan(footstep_specs: Sequence[Any], start_feet: StartFeet, terrain: Terrain | None,
                  params: PlannerParams, t_s: float = 0.0) -> Plan:
    """The whole plan of an explicit footstep list, starting from standing at t_s (s)."""
    specs = [_as_spec(item, i) for i, item in enumerate(footstep_specs)]
    return plan_out(core.explicit_plan(
        [(f.x_m, f.y_m, f.single_support_s, f.transition_s, f.mode, f.yaw_rad,
          None if f.com_height_m is None else float(f.com_height_m)) for f in specs],
        start_in(start_feet), terrain_in(terrain), params_in(params), t_s))
