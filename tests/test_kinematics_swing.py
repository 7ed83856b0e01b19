"""Swing foot trajectories: endpoints, apex, landing, C2 continuity across a retarget, orientation."""
import math

import numpy as np
import pytest

from ismpc.fmus.common.errors import PlanError
from ismpc.fmus.kinematics.swing import FootPose, plan_swing, quintic, retarget_swing, sole_rotation

LIFTOFF = FootPose(0.0, -0.09, 0.0, 0.0, 0.0)
TARGET = FootPose(0.30, -0.10, 0.10, 0.3, 0.0)   # a stair step 0.1 m up, turned by 0.3 rad
APEX_M = 0.06


def _swing():
    return plan_swing(LIFTOFF, TARGET, liftoff_s=1.0, touchdown_s=1.6, apex_height_m=APEX_M)


def _times(t0, t1, n=2001):
    return np.linspace(t0, t1, n)


def test_quintic_meets_its_boundary_conditions():
    poly = quintic(0.2, 0.7, (1.0, -0.5, 3.0), (2.0, 0.25, -1.0))
    assert np.allclose(poly.sample(0.2), (1.0, -0.5, 3.0), atol=1e-12)
    p, v, a = poly.sample(0.7 - 1e-12)
    assert (p, v, a) == pytest.approx((2.0, 0.25, -1.0), abs=1e-8)


def test_swing_starts_at_liftoff_at_rest_and_ends_at_target_at_rest():
    swing = _swing()
    start, end = swing.sample(1.0), swing.sample(1.6)
    assert np.allclose(start.pose.as_array(), LIFTOFF.as_array(), atol=1e-12)
    assert np.allclose(start.velocity, 0.0) and np.allclose(start.acceleration, 0.0)
    assert np.allclose(end.pose.as_array(), TARGET.as_array(), atol=1e-12)
    just_before = swing.sample(1.6 - 1e-9)
    assert np.allclose(just_before.pose.as_array(), TARGET.as_array(), atol=1e-9)
    # landing with zero velocity (vertical included) and zero acceleration
    assert np.allclose(just_before.velocity, 0.0, atol=1e-6)
    assert np.allclose(just_before.acceleration, 0.0, atol=1e-4)


def test_apex_is_the_configured_height_above_the_higher_ground():
    swing = _swing()
    z = np.array([swing.sample(t).pose.z_m for t in _times(1.0, 1.6)])
    assert z.max() == pytest.approx(max(LIFTOFF.z_m, TARGET.z_m) + APEX_M, abs=1e-9)
    assert swing.sample(1.3).pose.z_m == pytest.approx(TARGET.z_m + APEX_M, abs=1e-12)
    # never below the lift-off ground, never below the target once it comes down onto it
    assert z.min() >= LIFTOFF.z_m - 1e-12
    assert np.all(np.diff(z[: len(z) // 2]) >= -1e-12) and np.all(np.diff(z[len(z) // 2:]) <= 1e-12)


def test_a_running_takeoff_leaves_the_ground_with_the_body_and_lands_at_rest():
    level = FootPose(0.6, -0.09, 0.0)
    at_rest = plan_swing(LIFTOFF, level, 0.0, 0.6, APEX_M)
    running = plan_swing(LIFTOFF, level, 0.0, 0.6, APEX_M, liftoff_velocity_z_mps=0.65)
    assert running.sample(0.0).velocity == pytest.approx([0.0, 0.0, 0.65, 0.0, 0.0])
    # 50 ms into the flight: 2 mm of clearance from rest, 3 cm leaving with the body
    assert at_rest.sample(0.05).pose.z_m < 0.003 and running.sample(0.05).pose.z_m > 0.025
    z = np.array([running.sample(t).pose.z_m for t in _times(0.0, 0.6)])
    assert z.min() >= -1e-12 and z.max() < APEX_M + 0.005          # a few mm past the apex at most
    end = running.sample(0.6 - 1e-9)
    assert np.allclose(end.pose.as_array(), level.as_array(), atol=1e-9)
    assert np.allclose(end.velocity, 0.0, atol=1e-6)
    with pytest.raises(PlanError, match="into the ground"):
        plan_swing(LIFTOFF, level, 0.0, 0.6, APEX_M, liftoff_velocity_z_mps=-0.1)


def test_a_running_landing_reaches_the_ground_falling_with_the_body_also_after_a_retarget():
    level = FootPose(0.6, -0.09, 0.0)
    swing = plan_swing(LIFTOFF, level, 0.0, 0.6, APEX_M, liftoff_velocity_z_mps=0.65,
                       landing_velocity_z_mps=-0.65)
    end = swing.sample(0.6 - 1e-9)
    assert np.allclose(end.pose.as_array(), level.as_array(), atol=1e-6)
    assert end.velocity == pytest.approx([0.0, 0.0, -0.65, 0.0, 0.0], abs=1e-6)
    assert end.acceleration[2] == pytest.approx(0.0, abs=1e-4)
    z = np.array([swing.sample(t).pose.z_m for t in _times(0.0, 0.6)])
    assert z.min() >= -1e-12 and z.max() < APEX_M + 0.005   # never below the ground, nor far above the apex
    # the footstep moves during the descent (footstep adaptation): the landing velocity is kept
    moved = retarget_swing(swing, 0.45, FootPose(0.65, -0.08, 0.0))
    end = moved.sample(0.6 - 1e-9)
    assert np.allclose(end.pose.as_array(), [0.65, -0.08, 0.0, 0.0, 0.0], atol=1e-6)
    assert end.velocity[2] == pytest.approx(-0.65, abs=1e-6)
    with pytest.raises(PlanError, match="away from the ground"):
        plan_swing(LIFTOFF, level, 0.0, 0.6, APEX_M, landing_velocity_z_mps=0.1)


def test_swing_is_c2_inside_and_matches_its_own_derivatives():
    swing = _swing()
    t = _times(1.0, 1.6)
    samples = [swing.sample(ti) for ti in t]
    p = np.array([s.pose.as_array() for s in samples])
    v = np.array([s.velocity for s in samples])
    a = np.array([s.acceleration for s in samples])
    dt = t[1] - t[0]
    assert np.allclose(np.gradient(p, dt, axis=0)[1:-1], v[1:-1], atol=2e-4)
    # 0.5 % of the peak acceleration: the jerk changes sign at the apex
    assert np.allclose(np.gradient(v, dt, axis=0)[1:-1], a[1:-1], atol=0.05)
    # bounded jumps between neighbouring samples: no step in velocity or acceleration
    assert np.max(np.abs(np.diff(a, axis=0))) < 0.5


@pytest.mark.parametrize("t_retarget_s", [1.15, 1.3, 1.45])
def test_retarget_is_c2_and_lands_on_the_new_target(t_retarget_s):
    swing = _swing()
    moved = FootPose(0.38, -0.05, 0.10, 0.45, 0.0)
    new = retarget_swing(swing, t_retarget_s, moved)
    before, after = swing.sample(t_retarget_s), new.sample(t_retarget_s)
    assert np.allclose(before.pose.as_array(), after.pose.as_array(), atol=1e-12)
    assert np.allclose(before.velocity, after.velocity, atol=1e-9)
    assert np.allclose(before.acceleration, after.acceleration, atol=1e-7)
    end = new.sample(1.6)
    assert np.allclose(end.pose.as_array(), moved.as_array(), atol=1e-12)
    landing = new.sample(1.6 - 1e-9)
    assert np.allclose(landing.velocity, 0.0, atol=1e-5)
    z = np.array([new.sample(t).pose.z_m for t in _times(t_retarget_s, 1.6)])
    assert z.max() <= TARGET.z_m + APEX_M + 1e-9


def test_retarget_to_lower_ground_keeps_the_apex_and_does_not_overshoot_it():
    swing = _swing()
    lower = FootPose(0.30, -0.10, 0.0, 0.3, 0.0)
    new = retarget_swing(swing, 1.1, lower)
    z = np.array([new.sample(t).pose.z_m for t in _times(1.1, 1.6)])
    assert z.max() == pytest.approx(TARGET.z_m + APEX_M, abs=1e-9)
    assert z[-1] == pytest.approx(0.0, abs=1e-12)


def test_retarget_to_higher_ground_raises_the_apex():
    swing = plan_swing(LIFTOFF, FootPose(0.3, -0.1, 0.0), 1.0, 1.6, APEX_M)
    new = retarget_swing(swing, 1.1, TARGET)
    z = np.array([new.sample(t).pose.z_m for t in _times(1.1, 1.6)])
    assert z.max() == pytest.approx(TARGET.z_m + APEX_M, abs=1e-9)


def test_retarget_after_the_apex_descends_monotonically_onto_lower_ground():
    swing = _swing()
    new = retarget_swing(swing, 1.4, FootPose(0.30, -0.10, 0.05, 0.3, 0.0))
    z = np.array([new.sample(t).pose.z_m for t in _times(1.4, 1.6)])
    assert np.all(np.diff(z) <= 1e-12) and z[-1] == pytest.approx(0.05, abs=1e-12)


def test_retarget_with_a_later_touchdown_moves_the_landing():
    swing = _swing()
    new = retarget_swing(swing, 1.2, TARGET, touchdown_s=1.8)
    assert new.touchdown_s == 1.8
    assert np.allclose(new.sample(1.8).pose.as_array(), TARGET.as_array())
    z = np.array([new.sample(t).pose.z_m for t in _times(1.2, 1.8)])
    assert z.max() == pytest.approx(TARGET.z_m + APEX_M, abs=1e-9)
    assert z.min() >= 0.0 and new.sample(1.75).pose.z_m > TARGET.z_m
    assert np.allclose(new.sample(1.8 - 1e-9).velocity, 0.0, atol=1e-5)


def test_yaw_takes_the_short_way_round():
    start = FootPose(0.0, 0.0, 0.0, math.radians(170.0), 0.0)
    end = FootPose(0.2, 0.0, 0.0, math.radians(-170.0), 0.0)
    swing = plan_swing(start, end, 0.0, 0.5, 0.05)
    yaws = np.array([swing.sample(t).pose.yaw_rad for t in _times(0.0, 0.5, 101)])
    assert np.ptp(yaws) == pytest.approx(math.radians(20.0), abs=1e-9)
    assert math.remainder(swing.sample(0.5).pose.yaw_rad - end.yaw_rad, 2 * math.pi) == pytest.approx(0.0, abs=1e-12)


def test_landing_orientation_is_aligned_with_the_ramp():
    slope = math.radians(8.0)
    ramp_target = FootPose(0.3, 0.1, 0.3 * math.tan(slope), 0.2, slope)
    swing = plan_swing(LIFTOFF, ramp_target, 0.0, 0.5, 0.05)
    rotation = swing.sample(0.5).pose.rotation()
    ramp_normal = np.array([-math.sin(slope), 0.0, math.cos(slope)])
    assert np.allclose(rotation[:, 2], ramp_normal, atol=1e-12)
    assert np.allclose(rotation @ rotation.T, np.eye(3), atol=1e-12)
    # the toes point along the yaw heading, lying in the ramp plane
    heading = rotation[:, 0]
    assert abs(heading @ ramp_normal) < 1e-12
    assert math.atan2(heading[1], heading[0] * 1.0) == pytest.approx(
        math.atan2(math.sin(0.2), math.cos(0.2) * math.cos(slope)), abs=1e-12)
    assert np.allclose(sole_rotation(0.0, 0.0), np.eye(3))


def test_retarget_at_touchdown_snaps_to_the_target():
    swing = _swing()
    moved = FootPose(0.31, -0.10, 0.10, 0.3, 0.0)
    new = retarget_swing(swing, 1.6, moved)
    assert np.allclose(new.sample(1.6).pose.as_array(), moved.as_array())


def test_invalid_swing_timing_and_height_raise():
    with pytest.raises(PlanError, match="precedes lift-off"):
        plan_swing(LIFTOFF, TARGET, 1.0, 0.9, 0.05)
    with pytest.raises(PlanError, match="negative"):
        plan_swing(LIFTOFF, TARGET, 1.0, 1.5, -0.01)


def test_a_running_swing_pitches_toe_down_behind_the_body_and_lands_at_the_target_pitch():
    from ismpc.fmus.kinematics.swing import PITCH_SET_BY, TOE_DOWN_UNTIL
    ramp = math.radians(8.0)
    toe_down = math.radians(10.0)
    liftoff = FootPose(3.144, 0.125, 0.019, 0.0, ramp)       # leaving a +8 deg ramp
    target = FootPose(4.002, 0.125, 0.121, 0.0, 0.0)          # for the flat tread above it
    swing = plan_swing(liftoff, target, 6.70, 7.19, APEX_M, None, 0.5, -0.4, toe_down)
    span = 7.19 - 6.70
    slope = np.array([swing.sample(t).pose.slope_rad for t in _times(6.70, 7.19)])
    # toe-down below the flat of both ends by toe_down, at TOE_DOWN_UNTIL of the swing
    assert swing.sample(6.70 + TOE_DOWN_UNTIL * span).pose.slope_rad == pytest.approx(-toe_down, abs=1e-9)
    assert slope.min() == pytest.approx(-toe_down, abs=1e-6)
    # the landing pitch is set by PITCH_SET_BY of the swing and held to touchdown
    for t in _times(6.70 + PITCH_SET_BY * span, 7.19, 50):
        assert swing.sample(t).pose.slope_rad == pytest.approx(0.0, abs=1e-9)
    # the two parts join smoothly: the slope's finite differences match its rate and its acceleration
    t, h = 6.70 + TOE_DOWN_UNTIL * span, 1e-6
    before, after = swing.sample(t - h), swing.sample(t + h)
    assert after.pose.slope_rad - before.pose.slope_rad == pytest.approx(0.0, abs=1e-9)
    assert after.velocity[4] - before.velocity[4] == pytest.approx(0.0, abs=1e-4)
    # re-planned mid-way to the same target, the swing is the same one
    again = retarget_swing(swing, 6.80, target)
    for t in _times(6.80, 7.19, 40):
        assert again.sample(t).pose.slope_rad == pytest.approx(swing.sample(t).pose.slope_rad, abs=1e-9)
    # a walking swing (no toe-down) goes from one pitch to the other without dipping
    walk = plan_swing(liftoff, target, 6.70, 7.19, APEX_M)
    walk_slope = np.array([walk.sample(t).pose.slope_rad for t in _times(6.70, 7.19)])
    assert walk_slope.min() >= -1e-12 and np.all(np.diff(walk_slope) <= 1e-12)
    with pytest.raises(PlanError):
        plan_swing(liftoff, target, 6.70, 7.19, APEX_M, toe_down_rad=-0.1)
