"""Heel lift of the rear foot before a step down: the sole pivots about its toe edge."""
from __future__ import annotations

import math

import numpy as np
import pytest

from ismpc.fmus.kinematics.swing import FootPose, sole_rotation
from ismpc.fmus.kinematics.toe_off import (crouched, heel_lift_motion, heel_lift_rad, heel_lift_start_s,
                                             pivot_on_toe, steps_down)

FOOT_M = 0.22


def _edge_m(pose: FootPose, sign: float) -> np.ndarray:
    """Toe (sign +1) or heel (-1) edge centre of a sole pose."""
    return pose.as_array()[:3] + sole_rotation(pose.yaw_rad, pose.slope_rad) @ np.array([sign * FOOT_M / 2, 0, 0])


@pytest.mark.parametrize("yaw_rad", [0.0, 0.1])
def test_the_toe_edge_stays_and_the_heel_rises(yaw_rad):
    flat = FootPose(1.0, -0.1, 0.16, yaw_rad, 0.0)
    lifted = pivot_on_toe(flat, 0.3, FOOT_M)
    np.testing.assert_allclose(_edge_m(lifted, +1), _edge_m(flat, +1), atol=1e-12)
    assert lifted.slope_rad == pytest.approx(-0.3)      # toes down: a negative slope
    if yaw_rad != 0.0:
        return      # a pitch about world y: exact for a foot heading along x
    # heel up by L sin(lift), the sole centre by half of it
    assert _edge_m(lifted, -1)[2] - flat.z_m == pytest.approx(FOOT_M * math.sin(0.3), abs=1e-12)
    assert lifted.z_m - flat.z_m == pytest.approx(0.5 * FOOT_M * math.sin(0.3), abs=1e-12)


def test_the_lift_ramps_smoothly_over_the_double_support():
    assert heel_lift_rad(1.0, 1.0, 1.2, 0.3) == 0.0
    assert heel_lift_rad(1.1, 1.0, 1.2, 0.3) == pytest.approx(0.15)
    assert heel_lift_rad(1.3, 1.0, 1.2, 0.3) == pytest.approx(0.3)
    flat = FootPose(0.0, 0.0, 0.0)
    for t_s in (1.0, 1.2):   # at rest at both ends: joins standing before and the swing after
        assert np.all(heel_lift_motion(flat, t_s, 1.0, 1.2, FOOT_M)[1] == 0.0)
    # the rate is the derivative of the pose
    pose, rate = heel_lift_motion(flat, 1.07, 1.0, 1.2, FOOT_M)
    ahead, _ = heel_lift_motion(flat, 1.07 + 1e-6, 1.0, 1.2, FOOT_M)
    np.testing.assert_allclose(rate, (ahead.as_array() - pose.as_array()) / 1e-6, rtol=1e-3, atol=1e-6)
    assert rate[4] < 0.0 and rate[2] > 0.0


def test_only_a_step_down_lifts_the_heel():
    assert steps_down(0.16, 0.08)
    assert not steps_down(0.08, 0.16)
    assert not steps_down(0.0, 0.005)


def test_a_deep_crouch_lifts_the_heel_on_level_ground():
    # CoM ending the double support 0.58 m over the rear tread (a crouch): lift; 0.70 m: flat
    assert crouched(0.0, 0.58, 0.65)
    assert not crouched(0.0, 0.70, 0.65)
    # the same CoM over a rear foot one 0.1 m tread higher is a crouch of that leg
    assert crouched(0.1, 0.72, 0.65)
    assert not crouched(0.1, 0.80, 0.65)


@pytest.mark.parametrize("yaw_rad", [0.0, 0.4])
def test_the_heel_lifts_once_the_zmp_has_passed_the_toe_edge(yaw_rad):
    rear = FootPose(1.0, 0.1, 0.16, yaw_rad, 0.0)
    step_m = 0.282
    front = rear.as_array()[:2] + step_m * np.array([math.cos(yaw_rad), math.sin(yaw_rad)])
    start_s = heel_lift_start_s(rear, front[0], front[1], 2.0, 2.24, FOOT_M)
    # the ZMP slides linearly from the rear centre to the front one: at start_s it is at the toe edge
    zmp = rear.as_array()[:2] + (start_s - 2.0) / 0.24 * (front - rear.as_array()[:2])
    np.testing.assert_allclose(zmp, _edge_m(rear, +1)[:2], atol=1e-12)
    assert 2.0 < start_s < 2.24
    # a sideways offset of the front foot does not move the instant: only the way ahead counts
    side = np.array([-math.sin(yaw_rad), math.cos(yaw_rad)]) * 0.25
    assert heel_lift_start_s(rear, *(front + side), 2.0, 2.24, FOOT_M) == pytest.approx(start_s)


def test_no_heel_lift_while_the_zmp_stays_on_the_rear_sole():
    rear = FootPose(1.0, 0.0, 0.16)
    assert heel_lift_start_s(rear, 1.0 + 0.4 * FOOT_M, 0.25, 2.0, 2.24, FOOT_M) is None   # short of the toe
    assert heel_lift_start_s(rear, 0.8, 0.25, 2.0, 2.24, FOOT_M) is None                  # front behind
