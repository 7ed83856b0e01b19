"""Velocity-driven footstep planner (paper section 6) on flat ground, stairs, ramps, overhangs."""
import math
from dataclasses import replace

import numpy as np
import pytest

from ismpc.fmus.common.errors import PlanError
from ismpc.fmus.common.plan import Footstep, Plan
from ismpc.fmus.common.terrain import Overhang, Patch, Ramp, Terrain
from ismpc.fmus.planner import (CommandSchedule, ElevationMap, StartFeet, VelocityCommand,
                                VelocityPlanner, hrp4_planner_params, support_at, window)
from ismpc.fmus.planner.elevation import footprint_half_extents_m

P = hrp4_planner_params(time_quantum_s=0.0)          # the paper's 7.3 parameters, exact timing
FD = P.foot_distance_m


def walk(vx=0.3, terrain=None, horizon_s=12.0, params=P, **kw):
    params = replace(params, preview_horizon_s=horizon_s)
    planner = VelocityPlanner(params, terrain)
    return planner, planner.plan_from_standing(0.0, StartFeet(), CommandSchedule.constant(vx, **kw))


def centre_of(f: Footstep):
    s = 1.0 if f.side == "left" else -1.0 if f.side == "right" else 0.0
    return np.array([f.x_m + 0.5 * s * FD * math.sin(f.yaw_rad), f.y_m - 0.5 * s * FD * math.cos(f.yaw_rad)])


def test_standing_start_prefix():
    _, plan = walk()
    stance, first, second = plan.footsteps[:3]
    assert (stance.side, stance.x_m, stance.y_m, stance.single_support_s, stance.mode) == ("both", 0, 0, 0, "walk")
    assert stance.transition_s == P.initial_double_support_s
    assert (first.side, first.x_m, first.y_m, first.start_s) == ("right", 0.0, -FD / 2, P.initial_double_support_s)
    assert second.side == "left" and second.y_m == pytest.approx(FD / 2)
    assert second.x_m == pytest.approx(0.3 * (first.single_support_s + first.transition_s))


def test_walking_alternates_with_the_paper_step():
    _, plan = walk(0.3)
    fs = plan.footsteps[1:]
    for a, b in zip(fs, fs[1:]):
        assert {a.side, b.side} == {"left", "right"}
        assert b.x_m - a.x_m == pytest.approx(0.283, abs=5e-4)
        assert abs(b.y_m - a.y_m) == pytest.approx(FD)
        assert a.single_support_s + a.transition_s == pytest.approx(0.943, abs=5e-4)
        assert a.mode == "walk" and a.z_m == 0.0 and a.region is None and a.com_height_m == P.com_height_m


def test_plan_covers_the_preview_horizon_from_any_time():
    planner = VelocityPlanner(P)
    cmds = CommandSchedule.constant(0.6)
    plan = planner.plan_from_standing(0.0, StartFeet(), cmds)
    for t in np.arange(0.0, 8.0, 0.37):
        support = support_at(plan, t)
        plan = planner.plan(t, support, cmds)
        assert plan.footsteps[0].start_s <= t + 1e-9 < plan.footsteps[0].end_s + 1e-9
        assert plan.footsteps[-1].start_s > t + P.preview_horizon_s      # the step after the horizon
        w = window(plan, t, 1.8)
        assert w.footsteps[0] == plan.footsteps[0] and w.footsteps[-1].end_s >= t + 1.8


def test_replanning_with_unchanged_landings_reproduces_the_plan():
    planner, plan = walk(0.45, horizon_s=6.0)
    for t in (0.5, 1.3, 2.2, 3.05):
        replan = planner.plan(t, support_at(plan, t), CommandSchedule.constant(0.45))
        n = len(replan.footsteps)
        j = plan.footsteps.index(replan.footsteps[0])
        for a, b in zip(replan.footsteps, plan.footsteps[j:j + n]):
            assert (a.x_m, a.y_m, a.start_s, a.side, a.mode) == pytest.approx((b.x_m, b.y_m, b.start_s, b.side, b.mode))


def test_walk_to_run_switch_at_the_right_step():
    """Paper 7.3: 0.3 m/s, then 1.15 m/s from 16 s: the first step starting after 16 s runs."""
    cmds = CommandSchedule([VelocityCommand(0.0, 0.3), VelocityCommand(16.0, 1.15)])
    # the paper's law on the command as given (no acceleration limit)
    planner = VelocityPlanner(replace(P, preview_horizon_s=22.0, max_command_accel_mps2=0.0))
    plan = planner.plan_from_standing(0.0, StartFeet(), cmds)
    fs = plan.footsteps
    switch = next(j for j, f in enumerate(fs) if f.start_s >= 16.0)
    for j in range(1, len(fs) - 1):
        f, nxt = fs[j], fs[j + 1]
        T = f.single_support_s + f.transition_s
        if j < switch:
            assert (f.mode, round(T, 3), round(nxt.x_m - f.x_m, 3)) == ("walk", 0.943, 0.283)
        else:
            assert (f.mode, round(T, 3), round(nxt.x_m - f.x_m, 3)) == ("run", 0.426, 0.490)
            assert f.transition_s == pytest.approx(0.25 * T)   # the flight
    assert fs[switch - 1].start_s < 16.0 < fs[switch - 1].end_s   # the step under way keeps walking


def test_standing_in_place_and_sideways():
    _, plan = walk(0.0, horizon_s=5.0)
    for f in plan.footsteps[1:]:
        assert f.x_m == pytest.approx(0.0) and abs(f.y_m) == pytest.approx(FD / 2)
        assert f.single_support_s + f.transition_s == pytest.approx(0.9 * (0.4 + 1 / 3) / 0.4)
    _, plan = walk(0.0, vy_mps=0.1, horizon_s=6.0)
    fs = plan.footsteps[1:]
    for a, b in zip(fs, fs[1:]):
        T = a.single_support_s + a.transition_s
        assert b.x_m == pytest.approx(0.0)
        assert b.y_m - a.y_m == pytest.approx(0.1 * T + (FD if b.side == "left" else -FD))


def test_turning_keeps_the_footsteps_on_circles():
    v, w = 0.25, 0.2
    radius = v / w
    _, plan = walk(v, yaw_rate_radps=w, horizon_s=34.0)
    centre = np.array([0.0, radius])           # start at the origin heading +x, turning left
    fs = plan.footsteps[1:]
    for a, b in zip(fs, fs[1:]):
        T = a.single_support_s + a.transition_s
        assert b.yaw_rad - a.yaw_rad == pytest.approx(w * T)
        arc = (b.yaw_rad - a.yaw_rad) * radius
        assert arc == pytest.approx(v * T)     # the centre line moves at the commanded speed
    for f in fs:
        assert np.linalg.norm(centre_of(f) - centre) == pytest.approx(radius, abs=1e-9)
        foot_radius = radius - FD / 2 if f.side == "left" else radius + FD / 2
        assert np.linalg.norm([f.x_m, f.y_m] - centre) == pytest.approx(foot_radius, abs=1e-9)
    assert fs[-1].yaw_rad > 2 * math.pi       # more than a full turn


def test_replanning_from_a_displaced_landing():
    planner, plan = walk(0.3, horizon_s=6.0, yaw_rate_radps=0.1)
    f = plan.footsteps[4]
    t = f.start_s + 0.3                              # single support on footstep 4
    actual = replace(f, x_m=f.x_m + 0.04, y_m=f.y_m - 0.03, yaw_rad=f.yaw_rad + 0.05)
    replan = planner.plan(t, actual, CommandSchedule.constant(0.3, yaw_rate_radps=0.1))
    assert replan.footsteps[0] == actual
    old_next, new_next = plan.footsteps[5], replan.footsteps[1]
    assert (new_next.start_s, new_next.single_support_s, new_next.side) == \
        (old_next.start_s, old_next.single_support_s, old_next.side)

    def relative(a, b):                          # b in the frame of a
        c, s = math.cos(a.yaw_rad), math.sin(a.yaw_rad)
        d = np.array([b.x_m - a.x_m, b.y_m - a.y_m])
        return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1], b.yaw_rad - a.yaw_rad])

    assert relative(actual, new_next) == pytest.approx(relative(f, old_next), abs=1e-12)
    for a, b, c, d in zip(replan.footsteps[1:], replan.footsteps[2:], plan.footsteps[5:], plan.footsteps[6:]):
        assert relative(a, b) == pytest.approx(relative(c, d), abs=1e-12)   # the rest: same gait


def test_replanning_in_double_support_keeps_both_feet():
    planner, plan = walk(0.3, horizon_s=6.0)
    f = plan.footsteps[3]
    t = f.start_s + f.single_support_s + 0.05
    support = support_at(plan, t)
    assert support == plan.footsteps[3:5]
    landed = (support[0], replace(support[1], x_m=support[1].x_m - 0.05))
    replan = planner.plan(t, landed, CommandSchedule.constant(0.3))
    assert replan.footsteps[:2] == landed
    assert replan.footsteps[2].x_m == pytest.approx(landed[1].x_m + 0.3 * (0.943 - 0.0), abs=5e-4)
    with pytest.raises(PlanError, match="does not contain"):
        planner.plan(t + 5.0, landed, CommandSchedule.constant(0.3))


STAIRS = Terrain(patches=(Patch((-1.0, 1.2), (-1.0, 1.0), 0.0), Patch((1.2, 1.8), (-1.0, 1.0), 0.1),
                          Patch((1.8, 2.4), (-1.0, 1.0), 0.2), Patch((2.4, 6.0), (-1.0, 1.0), 0.3)))


def test_footstep_straddling_a_patch_edge_is_moved_back():
    planner, plan = walk(0.3, STAIRS, horizon_s=8.0)
    fs = plan.footsteps
    nominal = 0.3 * (fs[1].single_support_s + fs[1].transition_s)
    # right foot nominally at 4 x 0.2829 = 1.1314 m: its footprint crosses the edge at 1.2 m
    moved = next(f for f in fs[1:] if f.side == "right" and f.x_m > 1.0)
    assert moved.x_m < 4 * nominal - 0.03
    assert moved.x_m == pytest.approx(1.2 - 0.11, abs=1e-9) and moved.z_m == 0.0   # flush with the riser
    after = fs[fs.index(moved) + 1]
    assert after.x_m - moved.x_m == pytest.approx(nominal)    # next step relative to the moved one


def test_stairs_footsteps_take_z_and_regions_from_the_terrain():
    planner, plan = walk(0.3, STAIRS, horizon_s=16.0)
    m = ElevationMap(STAIRS)
    zs = []
    for f in plan.footsteps[1:]:
        surface = m.footprint_surface(f.x_m, f.y_m, f.yaw_rad, P.foot_size_m)
        assert surface is not None, f"footstep at {f.x_m:.3f} straddles an edge"
        assert f.z_m == surface.z_m and f.slope_rad == 0.0
        hx, hy = footprint_half_extents_m(f.yaw_rad, P.foot_size_m)
        r = f.region
        assert r.x_min_m >= surface.x_m[0] + hx - 1e-12 and r.x_max_m <= surface.x_m[1] - hx + 1e-12
        assert r.y_min_m >= surface.y_m[0] + hy - 1e-12 and r.y_max_m <= surface.y_m[1] - hy + 1e-12
        assert r.x_min_m <= f.x_m <= r.x_max_m and r.y_min_m <= f.y_m <= r.y_max_m
        zs.append(f.z_m)
    assert zs == sorted(zs) and set(zs) == {0.0, 0.1, 0.2, 0.3}


def test_ramp_footsteps_carry_the_slope():
    slope = math.radians(8.0)
    top = math.tan(slope) * 1.5
    terrain = Terrain(patches=(Patch((-1.0, 1.0), (-1.0, 1.0), 0.0), Patch((2.5, 6.0), (-1.0, 1.0), top)),
                      ramps=(Ramp((1.0, 2.5), (-1.0, 1.0), 0.0, 8.0),))
    _, plan = walk(0.3, terrain, horizon_s=14.0)
    on_ramp = [f for f in plan.footsteps[1:] if 1.0 + 0.11 - 1e-6 <= f.x_m <= 2.5 - 0.11 + 1e-6]
    assert len(on_ramp) >= 3
    for f in on_ramp:
        assert f.slope_rad == pytest.approx(slope) and f.z_m == pytest.approx(math.tan(slope) * (f.x_m - 1.0))
    for f in plan.footsteps[1:]:
        if f not in on_ramp:
            assert f.slope_rad == 0.0 and f.z_m in (0.0, top)


def test_com_height_lowered_under_an_overhang_and_back_up_after():
    bottom = 1.25
    terrain = Terrain(overhangs=(Overhang((3.0, 3.6), (-1.5, 1.5), (bottom, 1.6)),))
    _, plan = walk(0.3, terrain, horizon_s=25.0)
    fs = plan.footsteps
    h = [f.com_height_m for f in fs]
    under = [j for j in range(len(fs) - 1)
             if min(fs[j].x_m, fs[j + 1].x_m) - 0.11 <= 3.6 and max(fs[j].x_m, fs[j + 1].x_m) + 0.11 >= 3.0]
    assert under
    cap = bottom - P.head_clearance_m
    for j in under:   # the head (head_clearance above the CoM, margin included) passes below
        assert fs[j].z_m + h[j] + P.head_clearance_m <= bottom + 1e-9
    n = P.overhang_margin_steps
    assert n == 2
    first, last = under[0], under[-1]
    # down over the n steps before, in equal parts, and up over the n steps after
    assert h[first - 3] == P.com_height_m
    assert h[first - 2] == pytest.approx(cap + 2 / 3 * (P.com_height_m - cap))
    assert h[first - 1] == pytest.approx(cap + 1 / 3 * (P.com_height_m - cap))
    assert h[last + 1] == pytest.approx(cap + 1 / 3 * (P.com_height_m - cap))
    assert h[last + 2] == pytest.approx(cap + 2 / 3 * (P.com_height_m - cap))
    assert all(x == P.com_height_m for x in h[:first - 2] + h[last + 3:])


def test_overhang_too_low_for_the_lowest_crouch_stops_the_plan_before_it():
    # 1.0 m leaves 0.25 m for the CoM once the head's clearance is off: below the lowest crouch
    terrain = Terrain(overhangs=(Overhang((2.0, 2.5), (-1.5, 1.5), (1.0, 1.6)),))
    planner, plan = walk(0.3, terrain, horizon_s=12.0)
    assert planner.stops and planner.stops[0].kind == "overhang"
    assert max(f.x_m for f in plan.footsteps) + P.foot_length_m <= 2.0 + 1e-9
    # approaching it the CoM goes down, never below the lowest crouch
    assert min(f.com_height_m for f in plan.footsteps) >= P.min_com_height_m


def test_commanded_com_height_is_the_reference():
    cmds = CommandSchedule([VelocityCommand(0.0, 0.3, com_height_m=0.74), VelocityCommand(5.0, 0.3)])
    plan = VelocityPlanner(replace(P, preview_horizon_s=10.0)).plan_from_standing(0.0, StartFeet(), cmds)
    for f in plan.footsteps:
        assert f.com_height_m == (0.74 if f.start_s < 5.0 else P.com_height_m)


def test_plans_are_timing_consistent_and_plan_rejects_gaps():
    _, plan = walk(0.8, horizon_s=10.0)
    for a, b in zip(plan.footsteps, plan.footsteps[1:]):
        assert b.start_s == pytest.approx(a.end_s, abs=1e-12)
    with pytest.raises(PlanError, match="without gaps"):
        Plan((plan.footsteps[0], replace(plan.footsteps[1], start_s=plan.footsteps[1].start_s + 0.01)))


def test_running_from_standing_starts_with_a_walking_step():
    _, plan = walk(1.15, horizon_s=4.0)
    first, second, third = plan.footsteps[1:4]
    assert first.mode == "walk" and second.mode == "run"
    assert second.x_m - first.x_m == pytest.approx(P.L_max_m)    # a walking step stays within L_max
    assert third.x_m - second.x_m == pytest.approx(0.490, abs=5e-4)


def _stride_speeds(plan):
    """(start of the stride, its length over its duration) of each foot-to-foot stride."""
    out = []
    for prev, f in zip(plan.footsteps[1:], plan.footsteps[2:]):
        if "both" in (prev.side, f.side):
            continue
        duration_s = prev.single_support_s + prev.transition_s
        out.append((prev.start_s, float(np.linalg.norm(centre_of(f) - centre_of(prev))) / duration_s))
    return out


@pytest.mark.parametrize("accel", [0.25, 0.5, 1.0])
def test_a_stop_from_running_is_planned_as_a_ramp_within_the_acceleration_limit(accel):
    # 1.0 m/s (running), then 0 from t = 6 s: each stride's speed is the command limited to
    # max_command_accel_mps2 at its start, so consecutive strides differ by at most accel * dt
    cmds = CommandSchedule([VelocityCommand(0.0, 1.0), VelocityCommand(6.0, 0.0)])
    params = replace(P, preview_horizon_s=14.0, max_command_accel_mps2=accel)
    plan = VelocityPlanner(params).plan_from_standing(0.0, StartFeet(), cmds)
    speeds = _stride_speeds(plan)
    later = [(t, v) for t, v in speeds if t >= 6.0]
    for (t0, v0), (t1, v1) in zip(later, later[1:]):
        assert v0 - v1 <= accel * (t1 - t0) + 1e-9
        assert v1 <= v0 + 1e-9                        # slowing down only
    # the speed at a stride's start is 1.0 - accel (t - 6) until it reaches 0
    for t, v in later:
        assert v == pytest.approx(max(0.0, 1.0 - accel * (t - 6.0)), abs=1e-9)
    assert later[-1][1] == pytest.approx(0.0, abs=1e-9)   # it does stop
    assert any(m == "run" for m in (f.mode for f in plan.footsteps))


def test_without_a_limit_the_stop_takes_one_stride():
    cmds = CommandSchedule([VelocityCommand(0.0, 1.0), VelocityCommand(6.0, 0.0)])
    params = replace(P, preview_horizon_s=14.0, max_command_accel_mps2=0.0)   # no limit
    later = [v for t, v in _stride_speeds(VelocityPlanner(params).plan_from_standing(
        0.0, StartFeet(), cmds)) if t >= 6.0]
    assert later[0] == pytest.approx(0.0, abs=1e-9)


def test_the_limit_acts_on_the_horizontal_velocity_vector_and_defaults_per_robot():
    from ismpc.fmus.planner import op3_planner_params
    assert P.max_command_accel_mps2 == 0.5 and op3_planner_params().max_command_accel_mps2 == 1.0
    # a turn of the velocity by 90 deg at 0.4 m/s: |dv| = 0.57 m/s, reached at 0.5 m/s^2 in 1.13 s
    cmds = CommandSchedule([VelocityCommand(0.0, 0.4), VelocityCommand(5.0, 0.0, 0.4)])
    plan = VelocityPlanner(replace(P, preview_horizon_s=10.0)).plan_from_standing(0.0, StartFeet(), cmds)
    for prev, f in zip(plan.footsteps[1:], plan.footsteps[2:]):
        if prev.start_s < 5.0 or "both" in (prev.side, f.side):
            continue
        duration_s = prev.single_support_s + prev.transition_s
        step = (centre_of(f) - centre_of(prev)) / duration_s
        frac = min(1.0, 0.5 * (prev.start_s - 5.0) / math.hypot(0.4, 0.4))
        np.testing.assert_allclose(step, [0.4 * (1 - frac), 0.4 * frac], atol=1e-9)
