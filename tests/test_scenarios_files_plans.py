"""Footstep plans of the shipped scenario files: on the ground patches, walk/run where the paper
switches, crouching under overhangs, no double support on ramps, progress the criteria expect.

Each file is planned once over its whole duration (plus a preview horizon) from standing at the
origin: the robot's planner defaults, the scenario's CoM height, then the file's `planner`
overrides; command files through VelocityPlanner.plan_from_standing, footstep files through
explicit_plan.
"""
from __future__ import annotations

import math
from functools import lru_cache
from pathlib import Path

import pytest

from ismpc.fmus.planner import (CommandSchedule, ElevationMap, PlannerParams, StartFeet,
                                VelocityCommand, VelocityPlanner, explicit_plan, support_at)
from ismpc.fmus.planner.stance import foot_of_centre_m
from ismpc.orchestrator.config import resolve
from ismpc.orchestrator.scenario.load import load_scenario
from ismpc.robots import load_robot

SCENARIOS_DIR = Path(__file__).resolve().parents[1] / "scenarios"
FILES = sorted(SCENARIOS_DIR.rglob("*.yaml"))
_PREVIEW_S = 2.0


def planner_params(s) -> PlannerParams:
    """The run's planner parameters (robot defaults, the scenario's CoM height, the file's
    planner overrides, as `ismpc run` resolves them), with a preview over the whole run."""
    return resolve(s).planner.with_overrides({"preview_horizon_s": s.duration_s + _PREVIEW_S})


@lru_cache(maxsize=None)
def planned(stem: str):
    """(scenario, planner params, plan) of scenarios/**/<stem>.yaml."""
    (path,) = [p for p in FILES if p.stem == stem]
    s = load_scenario(path)
    params = planner_params(s)
    if s.command is not None:
        commands = CommandSchedule([VelocityCommand(c.t_s, c.vx_mps, c.vy_mps, c.yaw_rate_radps,
                                                    c.com_height_m) for c in s.command])
        plan = VelocityPlanner(params, s.terrain).plan_from_standing(0.0, StartFeet(), commands)
    else:
        plan = explicit_plan(s.footsteps, StartFeet(), s.terrain, params)
    return s, params, plan


def feet(footstep, params):
    """(x, y) of the foot or feet a footstep stands for (a stance: both feet)."""
    if footstep.side != "both":
        return [(footstep.x_m, footstep.y_m)]
    return [foot_of_centre_m(footstep.x_m, footstep.y_m, footstep.yaw_rad, side, params.foot_distance_m)
            for side in ("left", "right")]


def support_x_m(plan, t_s: float) -> float:
    """x of the feet on the ground at t_s (their mean): where the CoM is, to within a step."""
    support = support_at(plan, t_s)
    return sum(f.x_m for f in support) / len(support)


def head_above_com_m(robot: str) -> float:
    spec = load_robot(robot)
    return spec.head_height_m - spec.com_height_m


STEMS = [p.stem for p in FILES]


@pytest.mark.parametrize("stem", STEMS)
def test_every_footstep_is_wholly_on_one_ground_surface(stem):
    s, params, plan = planned(stem)
    elevation = ElevationMap(s.terrain)
    assert plan.footsteps[-1].end_s >= s.duration_s   # the plan covers the whole run
    for f in plan.footsteps:
        for x_m, y_m in feet(f, params):
            surface = elevation.footprint_surface(x_m, y_m, f.yaw_rad, params.foot_size_m)
            assert surface is not None, f"{stem}: footstep at ({x_m:.3f}, {y_m:.3f}) m is off the ground"
            assert f.side == "both" or surface.height_at_m(x_m) == pytest.approx(f.z_m, abs=1e-9)


@pytest.mark.parametrize("stem", STEMS)
def test_min_progress_is_reachable_and_not_trivial(stem):
    """The planned support at the end is past min_progress_m, by less than a third more."""
    s, _, plan = planned(stem)
    planned_m = support_x_m(plan, s.duration_s) - support_x_m(plan, 0.0)
    assert s.criteria.min_progress_m <= planned_m - 0.1
    assert s.criteria.min_progress_m >= 0.75 * planned_m


@pytest.mark.parametrize("stem", STEMS)
def test_steps_on_ramps_are_running_steps(stem):
    """Section 9: no double support on a tilted patch; reached by a flight, left by a flight."""
    _, _, plan = planned(stem)
    fs = plan.footsteps
    for j, f in enumerate(fs):
        if f.slope_rad != 0.0:
            assert f.mode == "run" and j > 0 and fs[j - 1].mode == "run", f"{stem}: footstep {j}"


@pytest.mark.parametrize("stem", [p.stem for p in FILES if load_scenario(p).terrain.overhangs])
def test_overhangs_need_a_crouch_and_the_plan_crouches_enough(stem):
    s, params, plan = planned(stem)
    head_m = head_above_com_m(s.robot)
    elevation = ElevationMap(s.terrain)
    fs = plan.footsteps
    crouched = 0
    for j in range(len(fs) - 1):
        a, b = fs[j], fs[j + 1]
        half_foot_m = 0.5 * params.foot_length_m
        bottom_m = elevation.overhang_bottom_m(min(a.x_m, b.x_m) - half_foot_m,
                                               max(a.x_m, b.x_m) + half_foot_m)
        if bottom_m is None:
            continue
        ground_m = max(a.z_m, b.z_m)
        # standing tall the head would touch it; the planned height passes below
        assert s.com_height_m + head_m > bottom_m - ground_m
        assert a.com_height_m + head_m < bottom_m - ground_m, f"{stem}: step {j} hits the overhang"
        crouched += 1
    assert crouched >= 2
    assert fs[-1].com_height_m == pytest.approx(s.com_height_m)   # and stands up again


def test_stairs_walk_run_walks_then_runs_from_16_s_with_the_papers_step_timing():
    s, _, plan = planned("stairs_walk_run")
    steps = [f for f in plan.footsteps if f.side != "both"]
    walk = [f for f in steps if f.start_s < 16.0]
    run = [f for f in steps if f.start_s >= 16.0]
    assert all(f.mode == "walk" for f in walk) and all(f.mode == "run" for f in run)
    assert run[0].start_s - 16.0 < walk[-1].single_support_s + walk[-1].transition_s
    # 7.3: T = 0.943 s, L = 0.283 m walking; T = 0.426 s, L = 0.490 m running (0.01 s quantum)
    t_walk_s = walk[3].single_support_s + walk[3].transition_s
    t_run_s = run[3].single_support_s + run[3].transition_s
    assert t_walk_s == pytest.approx(0.943, abs=0.005) and t_run_s == pytest.approx(0.426, abs=0.005)
    assert walk[4].x_m - walk[3].x_m == pytest.approx(0.3 * t_walk_s)
    assert run[4].x_m - run[3].x_m == pytest.approx(1.15 * t_run_s)
    assert run[4].x_m - run[3].x_m == pytest.approx(0.490, abs=0.005)


@pytest.mark.parametrize("stem,top_m", [("stairs_walk_run", 0.2), ("hrp4_stairs", 0.24)])
def test_stairs_are_climbed_one_riser_per_swing_and_descended_while_walking(stem, top_m):
    s, _, plan = planned(stem)
    riser_m = min(abs(a.z_m - b.z_m) for a, b in zip(s.terrain.patches, s.terrain.patches[1:]))
    fs = [f for f in plan.footsteps if f.start_s <= s.duration_s]
    zs = [f.z_m for f in fs]
    top = zs.index(max(zs))
    assert max(zs) == pytest.approx(top_m)
    assert zs[-1] == pytest.approx(0.0)                   # back on the floor before the end
    # one foot's successive footsteps differ by at most one riser
    for a, b in zip(fs, fs[2:]):
        assert abs(b.z_m - a.z_m) <= riser_m + 1e-9
    assert all(b >= a for a, b in zip(zs[:top], zs[1:top + 1]))
    assert all(f.mode == "walk" for f in fs if f.z_m != 0.0 or fs.index(f) < top)


@pytest.mark.parametrize("stem, slope_deg", [("run_ramps", 8.0), ("hrp4_run_ramps_4deg", 4.0)])
def test_run_ramps_runs_over_both_ramps_between_the_speed_switches(stem, slope_deg):
    s, _, plan = planned(stem)
    t_fast_s, t_slow_s = s.command[1].t_s, s.command[2].t_s
    fs = [f for f in plan.footsteps if f.side != "both"]
    on_ramps = [f for f in fs if f.slope_rad != 0.0]
    assert {round(math.degrees(f.slope_rad), 6) for f in on_ramps} == {slope_deg, -slope_deg}
    assert all(t_fast_s <= f.start_s < t_slow_s for f in on_ramps)
    assert all(f.mode == "walk" for f in fs if f.start_s < t_fast_s)
    assert all(f.mode == "run" for f in fs if t_fast_s <= f.start_s < t_slow_s)
    assert all(f.mode == "walk" for f in fs if f.start_s >= t_slow_s)
    run = [f for f in fs if f.mode == "run"]
    assert run[1].single_support_s + run[1].transition_s == pytest.approx(0.39)   # 0.387 s
    assert run[2].x_m - run[1].x_m == pytest.approx(1.1 * 0.39)
    # the switch back to walking comes early in a running stance, not just before its take-off
    # (then the next landing's footstep is already in the swing, with little left to adapt)
    (stance,) = [f for f in run if f.start_s <= t_slow_s < f.start_s + f.single_support_s]
    assert t_slow_s - stance.start_s < stance.single_support_s / 3


def test_run_push_pushes_come_inside_running_flights():
    # in a flight no stance leg absorbs a push (scenarios/paper/run_push.yaml)
    s, _, plan = planned("run_push")
    for push in s.pushes:
        (f,) = [f for f in plan.footsteps if f.start_s <= push.t_s < f.end_s]
        assert f.mode == "run" and plan.footsteps[plan.footsteps.index(f) - 1].mode == "run"
        assert f.start_s + f.single_support_s - 1e-9 <= push.t_s
        assert push.t_s + push.duration_s <= f.end_s + 1e-9


def test_push_walk_pushes_in_a_walking_single_support_toward_the_swing_foot():
    s, _, plan = planned("hrp4_push_walk")
    (push,) = s.pushes
    (f,) = [f for f in plan.footsteps if f.start_s <= push.t_s < f.end_s]
    assert f.mode == "walk" and push.t_s + push.duration_s <= f.start_s + f.single_support_s
    swing_side = 1.0 if f.side == "right" else -1.0          # the left foot swings: +y
    assert push.force_N[1] * swing_side > 0


def test_turn_yaws_the_footsteps_by_the_yaw_rate_times_the_step_duration():
    s, _, plan = planned("hrp4_turn")
    fs = [f for f in plan.footsteps if f.side != "both"]
    for a, b in zip(fs, fs[1:]):
        rate = [c for c in s.command if c.t_s <= a.start_s + 1e-9][-1].yaw_rate_radps
        assert b.yaw_rad - a.yaw_rad == pytest.approx(rate * (a.single_support_s + a.transition_s))
    assert fs[-1].yaw_rad == pytest.approx(1.5, abs=0.1)   # about a quarter turn
    assert fs[-1].y_m > 1.5                                  # now heading along +y


def test_walk_variable_height_plan_starts_and_ends_on_the_files_lateral_stride():
    s, params, plan = planned("walk_variable_height")
    fs = plan.footsteps
    assert fs[1].side == "right" and fs[1].y_m == pytest.approx(-0.09)
    assert [f.com_height_m for f in fs[2:-1]] == [f.com_height_m for f in s.footsteps]
    left, right = feet(fs[-1], params)
    assert left[1] - right[1] == pytest.approx(0.18)


def test_op3_experiment_steps_onto_the_raised_ground_after_the_overhang():
    s, _, plan = planned("op3_experiment")
    floor, raised = sorted(s.terrain.patches, key=lambda p: p.x_m[0])
    (overhang,) = s.terrain.overhangs
    fs = [f for f in plan.footsteps if f.side != "both" and f.start_s <= s.duration_s]
    on_raised = [j for j, f in enumerate(fs) if f.z_m == raised.z_m]
    assert on_raised and on_raised == list(range(on_raised[0], len(fs)))   # up once, stays up
    assert len(on_raised) >= 10
    assert fs[on_raised[0]].x_m > overhang.x_m[1]
    # a stride onto the riser may exceed the cruise step, never the kinematic box
    spec = load_robot("op3")
    assert all(abs(b.x_m - a.x_m) <= 0.5 * spec.mpc["kin_box_x_m"] for a, b in zip(fs, fs[1:]))


def test_only_the_running_files_plan_running_steps():
    running = set()
    for stem in STEMS:
        s, _, plan = planned(stem)
        if any(f.mode == "run" for f in plan.footsteps if f.start_s <= s.duration_s):
            running.add(stem)
    assert running == {"run_flat", "run_push", "stairs_walk_run", "run_ramps", "hrp4_run_ramps_4deg",
                       "hrp4_walk_to_run", "hrp4_run_rising_command", "hrp4_run_turn", "hrp4_run_stop",
                       "hrp4_run_footsteps"}
