"""Foot contact schedule from the plan timing: walking, running with flight, stance, end of plan."""
import pytest

from ismpc.fmus.common.plan import Footstep, Plan
from ismpc.fmus.kinematics.schedule import gait_schedule


def _plan(*steps, t0_s=0.0):
    """steps: (x, y, side, single_support_s, transition_s, mode)."""
    out, t = [], t0_s
    for x, y, side, ss, tr, mode in steps:
        out.append(Footstep(x, y, 0.0, 0.0, t, ss, tr, mode, 0.7, side))
        t += ss + tr
    return Plan(tuple(out))


WALK = _plan((0.0, 0.0, "both", 0.0, 0.3, "walk"), (0.0, 0.1, "left", 0.7, 0.2, "walk"),
             (0.2, -0.1, "right", 0.7, 0.2, "walk"), (0.4, 0.1, "left", 0.7, 0.2, "walk"))
RUN = _plan((0.0, 0.1, "left", 0.7, 0.2, "walk"), (0.2, -0.1, "right", 0.3, 0.15, "run"),
            (0.5, 0.1, "left", 0.3, 0.15, "run"), (0.8, -0.1, "right", 0.3, 0.15, "run"))


def test_stance_is_double_support_on_both_feet():
    s = gait_schedule(WALK, 0.1)
    assert s.phase == "double" and s.support == "both"
    assert not s.left.in_air and not s.right.in_air


def test_walking_single_support_swings_the_other_foot_to_the_next_footstep():
    s = gait_schedule(WALK, 0.5)   # step 1: single support on the left
    assert (s.step_index, s.phase, s.support) == (1, "single", "left")
    assert not s.left.in_air
    assert s.right.in_air and s.right.target_index == 2
    assert s.right.liftoff_s == pytest.approx(0.3) and s.right.touchdown_s == pytest.approx(1.0)
    assert s.phase_end_s == pytest.approx(1.0)


def test_walking_double_support_has_both_feet_down():
    s = gait_schedule(WALK, 1.1)
    assert (s.step_index, s.phase, s.support) == (1, "double", "both")
    assert not s.left.in_air and not s.right.in_air


def test_running_single_support_lands_the_swing_foot_after_the_flight():
    s = gait_schedule(RUN, 1.0)   # step 1: single support on the right, running
    assert (s.step_index, s.phase, s.support) == (1, "single", "right")
    assert s.left.in_air and s.left.target_index == 2
    assert s.left.touchdown_s == pytest.approx(1.35)   # start of step 2, end of the flight


def test_flight_has_both_feet_in_the_air_and_the_stance_foot_heads_two_footsteps_on():
    s = gait_schedule(RUN, 1.25)  # flight of step 1
    assert (s.step_index, s.phase, s.support) == (1, "flight", "none")
    assert s.phase_end_s == pytest.approx(1.35)
    assert s.left.in_air and s.right.in_air
    assert s.left.target_index == 2 and s.left.touchdown_s == pytest.approx(1.35)
    # the right foot lifted off at the end of its single support, lands on footstep 3
    assert s.right.target_index == 3
    assert s.right.liftoff_s == pytest.approx(1.2) and s.right.touchdown_s == pytest.approx(1.8)


def test_before_and_after_the_plan_both_feet_stand():
    for t in (10.0, -1.0):
        s = gait_schedule(RUN if t < 0 else WALK, t)
        assert s.support == "both" and not s.left.in_air and not s.right.in_air


def test_flight_at_the_end_of_the_plan_has_no_target_for_the_lifted_foot():
    s = gait_schedule(RUN, RUN.footsteps[-1].start_s + 0.35)
    lifted = s.foot(RUN.footsteps[-1].side)
    assert s.phase == "flight" and lifted.in_air and lifted.target_index is None


def test_a_tick_computed_as_k_times_delta_lands_on_the_phase_boundary():
    boundary_s = RUN.footsteps[2].start_s
    k = round(boundary_s / 0.01)
    for t in (k * 0.01, boundary_s - 1e-12):
        s = gait_schedule(RUN, t)
        assert s.step_index == 2 and s.phase == "single"
