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
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any, Mapping, Sequence

from ismpc.fmus.common.errors import PlanError
from ismpc.fmus.common.plan import Footstep, Mode, Plan
from ismpc.fmus.common.terrain import Terrain

from ismpc.fmus.planner.com_height import com_heights_m
from ismpc.fmus.planner.elevation import ElevationMap
from ismpc.fmus.planner.params import PlannerParams
from ismpc.fmus.planner.stance import StartFeet, foot_footstep, other_side, stance_footstep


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
    elevation = ElevationMap(terrain)
    h0_m = params.com_height_m
    if specs and specs[0].com_height_m is not None:
        h0_m = specs[0].com_height_m
    stance = stance_footstep(t_s, start_feet, elevation, params, h0_m)
    if not specs:
        return Plan((replace(stance, single_support_s=params.preview_horizon_s, transition_s=0.0),))
    first = specs[0]
    lateral_m = (-math.sin(start_feet.yaw_rad) * (first.x_m - start_feet.x_m)
                 + math.cos(start_feet.yaw_rad) * (first.y_m - start_feet.y_m))
    support_side = "right" if lateral_m > 0 else "left" if lateral_m < 0 else params.first_support_side
    steps = [stance, foot_footstep(stance, support_side, elevation, params, stance.end_s,  # type: ignore[arg-type]
                                   first.single_support_s, first.transition_s, "walk", h0_m)]
    given = [first.com_height_m is not None] * 2
    side = support_side
    for i, spec in enumerate(specs):
        side = other_side(side)  # type: ignore[arg-type]
        surface = elevation.footprint_surface(spec.x_m, spec.y_m, spec.yaw_rad, params.foot_size_m)
        if surface is None:
            raise PlanError(
                f"footsteps[{i}] at ({spec.x_m:.3f}, {spec.y_m:.3f}) m: a {params.foot_length_m} x "
                f"{params.foot_width_m} m foot there is not wholly on one ground patch or ramp; "
                f"move it inside a patch (or fix terrain.patches)")
        steps.append(Footstep(
            x_m=spec.x_m, y_m=spec.y_m, z_m=surface.height_at_m(spec.x_m), yaw_rad=spec.yaw_rad,
            start_s=steps[-1].end_s, single_support_s=spec.single_support_s,
            transition_s=spec.transition_s, mode=spec.mode,
            com_height_m=params.com_height_m if spec.com_height_m is None else spec.com_height_m,
            side=side,  # type: ignore[arg-type]
            region=elevation.footstep_region(spec.x_m, spec.y_m, spec.yaw_rad, params.foot_size_m),
            slope_rad=surface.slope_rad))
        given.append(spec.com_height_m is not None)
    steps.append(_final_stand(steps, elevation, params))
    given.append(given[-1])
    heights = com_heights_m(steps, [f.com_height_m for f in steps], elevation, params)
    return Plan(tuple(f if g else replace(f, com_height_m=h) for f, g, h in zip(steps, given, heights)))


def _final_stand(steps: list[Footstep], elevation: ElevationMap, params: PlannerParams) -> Footstep:
    """Stance at the midpoint of the last footstep and the other foot's last one: the feet where
    the plan leaves them (a stop whose last step lands ahead of the other foot stands on both
    feet there; no foot is moved beside the other)."""
    last = steps[-1]
    other = next(f for f in reversed(steps[:-1]) if f.side == other_side(last.side))
    x_m, y_m = 0.5 * (last.x_m + other.x_m), 0.5 * (last.y_m + other.y_m)
    yaw_rad = last.yaw_rad + 0.5 * math.remainder(other.yaw_rad - last.yaw_rad, math.tau)
    return Footstep(
        x_m=x_m, y_m=y_m, z_m=0.5 * (last.z_m + other.z_m), yaw_rad=yaw_rad,
        start_s=last.end_s, single_support_s=params.preview_horizon_s, transition_s=0.0,
        mode="walk", com_height_m=last.com_height_m, side="both",
        region=elevation.footstep_region(x_m, y_m, yaw_rad, params.foot_size_m),
        slope_rad=elevation.slope_at_rad(x_m, y_m))
