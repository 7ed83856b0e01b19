"""Terrain the robot cannot take: the planner stops before it and says why (fmus/planner/reach.py)."""
import math
from dataclasses import replace

import pytest

from ismpc.fmus.common.terrain import Overhang, Patch, Ramp, Terrain
from ismpc.fmus.planner import (CommandSchedule, StartFeet, VelocityCommand, VelocityPlanner,
                                hrp4_planner_params)
from ismpc.fmus.planner.online import OnlinePlanner

FORWARD = CommandSchedule((VelocityCommand(0.0, 0.3),))


def _plan(terrain, **overrides):
    params = hrp4_planner_params(preview_horizon_s=12.0, **overrides)
    planner = VelocityPlanner(params, terrain)
    plan = planner.plan_from_standing(0.0, StartFeet(0.0, 0.0, 0.0), FORWARD)
    return planner, plan.footsteps, params


def _step_up(height_m):
    return Terrain(patches=(Patch((-1.0, 1.5), (-1.5, 1.5), 0.0), Patch((1.5, 4.0), (-1.5, 1.5), height_m)))


def test_a_riser_above_the_step_height_bound_stops_the_plan_before_it():
    planner, steps, params = _plan(_step_up(1.0))
    # every footstep stays on the ground floor, its foot and shin reach (a foot length ahead of
    # its centre) short of the wall at x = 1.5 m
    assert all(f.z_m == 0.0 for f in steps)
    assert max(f.x_m for f in steps) <= 1.5 - params.foot_length_m + 1e-9
    # the robot walks up to it (the last strides are not cut short further back)
    assert max(f.x_m for f in steps) > 1.5 - params.foot_length_m - 0.3
    stop = planner.stops[0]
    assert stop.kind == "riser" and stop.value == pytest.approx(1.0) and stop.limit == 0.25
    assert "riser of 1.000 m" in stop.message() and "mpc.kin_max_step_height_m" in stop.message()
    # the steps at the wall are steps in place: the two feet side by side
    last = steps[-4:]
    assert max(f.x_m for f in last) - min(f.x_m for f in last) < 1e-6


def test_a_riser_within_the_bound_is_climbed_and_reports_nothing():
    planner, steps, _ = _plan(_step_up(0.1))
    assert max(f.z_m for f in steps) == pytest.approx(0.1)
    assert planner.stops == []


def test_the_bound_is_the_planner_parameter():
    planner, steps, _ = _plan(_step_up(0.1), max_step_height_m=0.05)
    assert all(f.z_m == 0.0 for f in steps) and planner.stops[0].kind == "riser"


def test_an_overhang_lower_than_the_lowest_crouch_stops_the_plan():
    low = Terrain(overhangs=(Overhang((1.5, 2.5), (-1.5, 1.5), (0.3, 0.5)),))
    planner, steps, params = _plan(low)
    stop = planner.stops[0]
    assert stop.kind == "overhang"
    # room left for the CoM: bottom - ground - head clearance, against the lowest crouch
    assert stop.value == pytest.approx(0.3 - 0.0 - params.head_clearance_m)
    assert stop.limit == params.min_com_height_m
    # no footstep brings the body (a foot length around the feet) under it
    assert max(f.x_m for f in steps) + params.foot_length_m <= 1.5 + 1e-9


def test_an_overhang_the_robot_crouches_under_is_passed():
    high = Terrain(overhangs=(Overhang((1.5, 2.0), (-1.5, 1.5), (1.3, 1.6)),))
    planner, steps, params = _plan(high)
    assert planner.stops == [] and max(f.x_m for f in steps) > 2.5
    # under it the reference CoM height is lowered to fit, not below the lowest crouch
    under = [f for f in steps if 1.5 <= f.x_m <= 2.0]
    assert under and all(params.min_com_height_m <= f.com_height_m <= 1.3 - params.head_clearance_m + 1e-9
                         for f in under)


@pytest.mark.parametrize("mu, refused", [(0.3, True), (1.0, False)])
def test_a_ramp_steeper_than_friction_holds_is_refused(mu, refused):
    ramp = Terrain(ramps=(Ramp((1.5, 3.0), (-1.5, 1.5), 0.0, 20.0),))
    planner, steps, _ = _plan(ramp, friction_coefficient=mu)
    on_ramp = [f for f in steps if f.slope_rad != 0.0]
    if refused:   # tan(20 deg) = 0.36 > 0.3: a foot at rest on it slides
        assert not on_ramp
        stop = planner.stops[0]
        assert stop.kind == "ramp" and stop.value == pytest.approx(20.0)
        assert stop.limit == pytest.approx(math.degrees(math.atan(0.3)))
    else:   # climbed; the ramp's top edge, 0.55 m above the floor beyond it, is a riser
        assert on_ramp and [s.kind for s in planner.stops][:1] == ["riser"]
        assert planner.stops[0].x_m > 2.5


def test_no_ground_ahead_is_reported_as_a_gap():
    edge = Terrain(patches=(Patch((-1.0, 1.5), (-1.5, 1.5), 0.0), Patch((3.0, 4.0), (-1.5, 1.5), 0.0)))
    planner, steps, _ = _plan(edge)
    assert max(f.x_m for f in steps) < 1.5
    assert planner.stops[0].kind == "gap"


def test_the_online_planner_reports_the_stop_of_its_current_plan():
    online = OnlinePlanner(VelocityPlanner(hrp4_planner_params(), _step_up(1.0)), 0.0,
                           StartFeet(0.0, 0.0, 0.0), VelocityCommand(0.0, 0.3))
    assert online.terrain_stop is None           # the first plan does not reach the wall yet
    for t_s in (2.0, 4.0, 6.0):
        online.replan(t_s)
    assert online.terrain_stop is not None and online.terrain_stop.kind == "riser"
    online.commands.receive(VelocityCommand(6.5, -0.2))   # walking away: nothing refused
    online.replan(6.5)   # the planned velocity ramps down to -0.2 m/s at 0.5 m/s^2 (1 s)
    online.replan(8.0)
    assert online.terrain_stop is None


def test_stop_codes_round_trip_through_the_fmu_outputs():
    from ismpc.fmus.fmi.planner_io import output_values
    from ismpc.fmus.planner import window
    from ismpc.fmus.planner.reach import TerrainStop

    planner, _, _ = _plan(_step_up(1.0))
    plan = planner.plan_from_standing(0.0, StartFeet(0.0, 0.0, 0.0), FORWARD)
    stop = planner.stops[0]
    values = output_values(window(plan, 0.0, 1.8), stop)
    assert values["terrain_stop"] == 1
    back = TerrainStop.from_code(values["terrain_stop"], values["terrain_stop_x_m"],
                                 values["terrain_stop_y_m"], values["terrain_stop_value"],
                                 values["terrain_stop_limit"])
    assert back == stop
    assert output_values(window(plan, 0.0, 1.8))["terrain_stop"] == 0
    assert TerrainStop.from_code(0, 0.0, 0.0, 0.0, 0.0) is None
