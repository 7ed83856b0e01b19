"""Heel lift of the rear foot before a step down: the sole pivots about its toe edge."""
from __future__ import annotations

import math

import numpy as np
import pytest

from ismpc.fmus.kinematics.swing import FootPose, sole_rotation
from ismpc.fmus.kinematics.toe_off import heel_lift_motion, heel_lift_rad, pivot_on_toe, steps_down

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
