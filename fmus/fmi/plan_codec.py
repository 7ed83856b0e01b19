"""A footstep plan as fixed-size FMI scalars, and back (pure data mapping, no FMI calls).

The window holds N_PLAN footsteps, plan[0] .. plan[N_PLAN - 1] (0-based, plan[0]
is the first footstep of the Plan, usually the current support), of which the
first plan_count are valid; the others are zero and ignored. Codes:
mode 0 walk, 1 run; side 0 both (stance), 1 left, 2 right. A footstep without
a ground patch region has has_region false (its region bounds are then ignored).
"""
from __future__ import annotations

from typing import Any, Mapping

from ismpc.fmus.common.errors import PlanError
from ismpc.fmus.common.plan import Footstep, Plan, Region
from ismpc.fmus.fmi.variables import FmiVar

# The MPC's window (its 1.8 s preview, the current support first) at the sweep's fastest running,
# 2 m/s (0.24 s steps with T_bar 0.7 s), holds 10 footsteps; 12 leave room for shorter steps.
N_PLAN = 12
MODE_CODES = {"walk": 0, "run": 1}
SIDE_CODES = {"both": 0, "left": 1, "right": 2}
_MODES = {c: m for m, c in MODE_CODES.items()}
_SIDES = {c: s for s, c in SIDE_CODES.items()}

# field, FMI type, unit, description (of plan[i].field)
PLAN_FIELDS = (
    ("x_m", "Real", "m", "footstep centre x, world frame"),
    ("y_m", "Real", "m", "footstep centre y, world frame"),
    ("z_m", "Real", "m", "footstep height (ground under the foot)"),
    ("yaw_rad", "Real", "rad", "footstep orientation about z"),
    ("start_s", "Real", "s", "start of the single support on this footstep"),
    ("single_support_s", "Real", "s", "duration of the single support on this footstep"),
    ("transition_s", "Real", "s", "double support (walk) or flight (run) after the single support"),
    ("mode", "Integer", "", "how the next footstep is reached: 0 walk, 1 run"),
    ("com_height_m", "Real", "m", "reference CoM height over the ZMP during this step"),
    ("side", "Integer", "", "foot: 0 both (standing stance), 1 left, 2 right"),
    ("has_region", "Boolean", "", "true: the region bounds below constrain this footstep, eq. (14)"),
    ("region_x_min_m", "Real", "m", "ground patch region of the footstep centre, lower x"),
    ("region_x_max_m", "Real", "m", "ground patch region of the footstep centre, upper x"),
    ("region_y_min_m", "Real", "m", "ground patch region of the footstep centre, lower y"),
    ("region_y_max_m", "Real", "m", "ground patch region of the footstep centre, upper y"),
    ("slope_rad", "Real", "rad", "pitch of the ground under the footstep, rising along +x"),
)
_ZERO = {"Real": 0.0, "Integer": 0, "Boolean": False}


def plan_key(prefix: str, i: int, field: str) -> str:
    """Structured FMI name of one field of footstep i: plan[3].x_m."""
    return f"{prefix}[{i}].{field}"


def plan_variables(causality: str, n: int = N_PLAN, prefix: str = "plan",
                   count_name: str = "plan_count") -> tuple[FmiVar, ...]:
    """FMI declarations of the window: the count, then footstep by footstep, field by field."""
    start = 0 if causality != "output" else None
    out = [FmiVar(count_name, "Integer", causality,
                  f"number of valid footsteps in {prefix}[0..{n - 1}] (1..{n})", start=start)]
    for i in range(n):
        for field, typ, unit, text in PLAN_FIELDS:
            out.append(FmiVar(plan_key(prefix, i, field), typ, causality, f"window footstep i: {text}",
                              unit=unit, start=None if start is None else _ZERO[typ]))
    return tuple(out)


def encode_plan(plan: Plan, n: int = N_PLAN, prefix: str = "plan",
                count_name: str = "plan_count") -> dict[str, Any]:
    """name -> value for every variable of plan_variables(); unused entries are zero."""
    if len(plan.footsteps) > n:
        raise PlanError(f"the plan has {len(plan.footsteps)} footsteps but the FMI window holds {n}: "
                        f"pass the first {n} (the window from the current support on)")
    values: dict[str, Any] = {count_name: len(plan.footsteps)}
    for i in range(n):
        for field, typ, _, _ in PLAN_FIELDS:
            values[plan_key(prefix, i, field)] = _ZERO[typ]
    for i, f in enumerate(plan.footsteps):
        r = f.region
        fields = {
            "x_m": f.x_m, "y_m": f.y_m, "z_m": f.z_m, "yaw_rad": f.yaw_rad, "start_s": f.start_s,
            "single_support_s": f.single_support_s, "transition_s": f.transition_s,
            "mode": MODE_CODES[f.mode], "com_height_m": f.com_height_m, "side": SIDE_CODES[f.side],
            "has_region": r is not None, "slope_rad": f.slope_rad,
        }
        if r is not None:
            fields.update(region_x_min_m=r.x_min_m, region_x_max_m=r.x_max_m,
                          region_y_min_m=r.y_min_m, region_y_max_m=r.y_max_m)
        for field, value in fields.items():
            values[plan_key(prefix, i, field)] = value
    return values


def _code(table: Mapping[int, str], value: Any, what: str, key: str) -> str:
    try:
        return table[int(value)]
    except (KeyError, ValueError, TypeError):
        raise PlanError(f"{key} = {value!r} is not a valid {what} code; valid: "
                        + ", ".join(f"{c} {name}" for c, name in table.items())) from None


def decode_plan(values: Mapping[str, Any], n: int = N_PLAN, prefix: str = "plan",
                count_name: str = "plan_count") -> Plan:
    """The Plan held by the first plan_count entries (PlanError names the bad variable)."""
    count = int(values[count_name])
    if not 1 <= count <= n:
        raise PlanError(f"{count_name} = {count}: it must be between 1 and {n} (set the plan inputs)")
    steps = []
    for i in range(count):
        def get(field, i=i):
            return values[plan_key(prefix, i, field)]

        region = None
        if get("has_region"):
            region = Region(float(get("region_x_min_m")), float(get("region_x_max_m")),
                            float(get("region_y_min_m")), float(get("region_y_max_m")))
        steps.append(Footstep(
            x_m=float(get("x_m")), y_m=float(get("y_m")), z_m=float(get("z_m")),
            yaw_rad=float(get("yaw_rad")), start_s=float(get("start_s")),
            single_support_s=float(get("single_support_s")), transition_s=float(get("transition_s")),
            mode=_code(_MODES, get("mode"), "mode", plan_key(prefix, i, "mode")),
            com_height_m=float(get("com_height_m")),
            side=_code(_SIDES, get("side"), "side", plan_key(prefix, i, "side")),
            region=region, slope_rad=float(get("slope_rad"))))
    return Plan(tuple(steps))
