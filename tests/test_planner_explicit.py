"""Explicit footstep lists and plan windows."""
import math
from dataclasses import replace

import pytest

from ismpc.fmus.common.errors import PlanError
from ismpc.fmus.common.terrain import Overhang, Patch, Ramp, Terrain
from ismpc.fmus.planner import (FootstepSpec, StartFeet, current_index, explicit_plan,
                                hrp4_planner_params, support_at, window)

P = hrp4_planner_params(foot_distance_m=0.18)
STAIRS = Terrain(patches=(Patch((-1.0, 0.5), (-1.0, 1.0), 0.0), Patch((0.5, 0.9), (-1.0, 1.0), 0.1),
                          Patch((0.9, 4.0), (-1.0, 1.0), 0.2)))


def specs_71(n=8, dx=0.15):
    """Paper 7.1-like list: 0.15 m steps at +/-0.09 m, 0.5 s single + 0.2 s double support."""
    return [FootstepSpec((i + 1) * dx, 0.09 if i % 2 == 0 else -0.09, 0.5, 0.2, "walk") for i in range(n)]


def test_prefix_listed_footsteps_and_final_stand():
    specs = specs_71()
    plan = explicit_plan(specs, StartFeet(), None, P)
    fs = plan.footsteps
    assert len(fs) == len(specs) + 3
    stance, first = fs[0], fs[1]
    assert (stance.side, stance.single_support_s, stance.transition_s) == ("both", 0.0, P.initial_double_support_s)
    # the first listed footstep is on the left: the right foot supports first, where it stands
    assert (first.side, first.x_m, first.y_m, first.mode) == ("right", 0.0, -0.09, "walk")
    assert (first.single_support_s, first.transition_s) == (0.5, 0.2)
    for spec, f in zip(specs, fs[2:]):
        assert (f.x_m, f.y_m, f.single_support_s, f.transition_s, f.mode) == \
            (spec.x_m, spec.y_m, spec.single_support_s, spec.transition_s, spec.mode)
        assert f.side == ("left" if f.y_m > 0 else "right") and f.z_m == 0.0
    # the final stand: the midpoint of the last two feet, where the plan leaves them
    final, last, other = fs[-1], fs[-2], fs[-3]
    assert (final.side, final.transition_s) == ("both", 0.0)
    assert (final.x_m, final.y_m) == pytest.approx((0.5 * (last.x_m + other.x_m), 0.5 * (last.y_m + other.y_m)))
    assert final.start_s == pytest.approx(P.initial_double_support_s + 9 * 0.7)


def test_z_slope_and_region_from_the_terrain():
    specs = [FootstepSpec(0.3, 0.09, 0.5, 0.2, "walk"), FootstepSpec(0.7, -0.09, 0.5, 0.2, "walk"),
             FootstepSpec(1.2, 0.09, 0.5, 0.2, "walk", com_height_m=0.75)]
    plan = explicit_plan(specs, StartFeet(), STAIRS, P)
    fs = plan.footsteps
    assert [f.z_m for f in fs[2:5]] == [0.0, 0.1, 0.2]
    r = fs[3].region
    assert (r.x_min_m, r.x_max_m) == pytest.approx((0.61, 0.79))
    assert fs[4].com_height_m == 0.75 and fs[2].com_height_m == P.com_height_m
    # the final stand: between the last (left) foot on the 0.2 m patch and the right one on 0.1 m
    assert fs[-1].z_m == pytest.approx(0.15) and fs[-1].y_m == pytest.approx(0.0)
    assert fs[-1].x_m == pytest.approx(0.5 * (1.2 + 0.7))

    ramp = Terrain(ramps=(Ramp((1.0, 2.0), (-1.0, 1.0), 0.0, 8.0),))
    plan = explicit_plan([FootstepSpec(1.5, 0.09, 0.3, 0.15, "run")], StartFeet(), ramp, P)
    f = plan.footsteps[2]
    assert f.slope_rad == pytest.approx(math.radians(8)) and f.z_m == pytest.approx(0.5 * math.tan(math.radians(8)))


def test_listed_com_height_kept_others_lowered_under_an_overhang():
    terrain = Terrain(overhangs=(Overhang((0.55, 0.8), (-1.0, 1.0), (1.3, 1.5)),))
    plan = explicit_plan(specs_71(), StartFeet(), terrain, P)
    for j, f in enumerate(plan.footsteps[:-1]):
        nxt = plan.footsteps[j + 1]
        if max(f.x_m, nxt.x_m) + 0.11 >= 0.55 and min(f.x_m, nxt.x_m) - 0.11 <= 0.8:
            assert f.com_height_m + P.head_clearance_m <= 1.3 + 1e-9
    specs = [replace(s, com_height_m=0.72) for s in specs_71()]
    plan = explicit_plan(specs, StartFeet(), terrain, P)
    assert all(f.com_height_m == 0.72 for f in plan.footsteps)    # as given


def test_mapping_specs_and_errors():
    plan = explicit_plan([{"x_m": 0.15, "y_m": -0.09, "single_support_s": 0.5, "transition_s": 0.2,
                           "mode": "walk"}], StartFeet(), None, P)
    assert plan.footsteps[1].side == "left" and plan.footsteps[2].side == "right"
    with pytest.raises(PlanError, match=r"footsteps\[1\].*not wholly"):
        explicit_plan([FootstepSpec(0.2, 0.09, 0.5, 0.2, "walk"), FootstepSpec(0.45, -0.09, 0.5, 0.2, "walk")],
                      StartFeet(), STAIRS, P)
    with pytest.raises(PlanError, match=r"footsteps\[0\].mode"):
        explicit_plan([FootstepSpec(0.2, 0.09, 0.5, 0.2, "hop")], StartFeet(), None, P)
    with pytest.raises(PlanError, match="single_support_s"):
        explicit_plan([FootstepSpec(0.2, 0.09, 0.0, 0.0, "walk")], StartFeet(), None, P)


def test_window_and_support_follow_the_timing_convention():
    plan = explicit_plan(specs_71(), StartFeet(), None, P)
    fs = plan.footsteps
    t = fs[3].start_s + 0.1                            # single support on footstep 3
    assert current_index(plan, t) == 3 and support_at(plan, t) == (fs[3],)
    t2 = fs[3].start_s + 0.55                          # double support: footstep 4 has landed
    assert support_at(plan, t2) == (fs[3], fs[4])
    w = window(plan, t, 1.8)
    assert w.footsteps[0] == fs[3]
    assert w.footsteps[-2].start_s <= t + 1.8 < w.footsteps[-1].start_s   # target of the last transition
    # at the start, the stance's weight shift: both feet are down
    assert support_at(plan, 0.0) == (fs[0], fs[1])


def test_final_stand_is_stretched_to_any_horizon():
    plan = explicit_plan(specs_71(4), StartFeet(), None, P)
    end = plan.footsteps[-1].start_s
    w = window(plan, end + 50.0, 1.8)
    assert len(w.footsteps) == 1 and w.footsteps[0].side == "both"
    assert w.footsteps[0].end_s == pytest.approx(end + 51.8)
    assert current_index(plan, end + 1e3) == len(plan.footsteps) - 1
    with pytest.raises(PlanError, match="before the plan starts"):
        window(plan, -1.0, 1.0)


def test_window_rejects_a_plan_that_ends_too_early():
    from ismpc.fmus.planner import CommandSchedule, VelocityPlanner
    planner = VelocityPlanner(replace(P, preview_horizon_s=1.0))
    plan = planner.plan_from_standing(0.0, StartFeet(), CommandSchedule.constant(0.3))
    with pytest.raises(PlanError, match="preview_horizon_s"):
        window(plan, 0.0, 10.0)
