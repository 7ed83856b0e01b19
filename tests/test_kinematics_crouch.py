"""Chest lean in a crouch: from the plan's reference CoM height, and what it buys the IK."""
from __future__ import annotations

import numpy as np
import pytest

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.common.plan import Footstep, Plan
from ismpc.fmus.kinematics.controller import KinematicController
from ismpc.fmus.kinematics.crouch import CrouchLean, plan_height_m
from ismpc.fmus.kinematics.swing import FootPose
from ismpc.robots import load_robot

# the Python implementation's internals (its state): the twin of the C++ core
pytestmark = pytest.mark.usefixtures("python_kinematics")


def test_the_lean_grows_with_the_depth_of_the_crouch():
    lean = CrouchLean(0.72, 0.58, 0.4)
    assert lean.lean_rad(0.76) == 0.0
    assert lean.lean_rad(0.72) == 0.0
    assert lean.lean_rad(0.65) == pytest.approx(0.2)
    assert lean.lean_rad(0.58) == pytest.approx(0.4)
    assert lean.lean_rad(0.50) == pytest.approx(0.4)
    with pytest.raises(ConfigError):
        CrouchLean(0.58, 0.72, 0.4)


def test_hrp4_leans_within_its_chest_pitch_range_and_op3_stays_upright():
    hrp4 = KinematicController.from_robot(load_robot("hrp4"), swing_height_m=0.05)
    chest_p = hrp4.ik.joint_names.index("CHEST_P")
    assert 0.0 < hrp4.crouch_lean.max_rad < hrp4.ik.upper_rad[chest_p]
    op3 = KinematicController.from_robot(load_robot("op3"), swing_height_m=0.03)
    assert op3.crouch_lean is None and op3.crouch_heel_lift_below_m is None


def test_the_height_follows_the_plan_and_slides_over_the_double_support():
    plan = Plan((Footstep(0.0, 0.1, 0.0, 0.0, 0.0, 0.7, 0.2, "walk", 0.70, "left"),
                 Footstep(0.3, -0.1, 0.0, 0.0, 0.9, 0.7, 0.2, "walk", 0.60, "right")))
    assert plan_height_m(plan, 0, 0.3) == pytest.approx(0.70)
    assert plan_height_m(plan, 0, 0.8) == pytest.approx(0.65)     # half-way through the double support
    assert plan_height_m(plan, 1, 1.2) == pytest.approx(0.60)


def _com_error_m(controller: KinematicController, com_m, left: FootPose, right: FootPose, lean_rad: float) -> float:
    start = controller.reset()
    targets = controller._targets(np.asarray(com_m), left, right, lean_rad=lean_rad)
    return controller.ik.solve(start.q, targets, max_iterations=300, tolerance_m=1e-7,
                               tolerance_rad=1e-7).errors.com_m


def test_leaning_the_chest_lets_a_deep_crouch_reach_its_com():
    # end of a single support at h = 0.58 m: the CoM 0.11 m ahead of the stance sole, the swing
    # foot passing low; upright, the stance ankle meets its dorsiflexion limit and the IK misses
    # the CoM by centimetres; with the chest leaned forward it reaches it within a few mm
    controller = KinematicController.from_robot(load_robot("hrp4"), swing_height_m=0.04)
    stance, swing = FootPose(0.0, 0.125, 0.0), FootPose(0.0, -0.125, 0.04)
    com_m = [0.11, 0.06, 0.58]
    upright = _com_error_m(controller, com_m, stance, swing, 0.0)
    leaned = _com_error_m(controller, com_m, stance, swing, controller.crouch_lean.lean_rad(0.58))
    assert upright > 0.03
    assert leaned < 0.01


@pytest.mark.parametrize("mode", ["walk", "run"])
def test_the_chest_leans_at_a_bounded_rate_in_a_walking_crouch_and_stays_upright_for_a_run(mode):
    controller = KinematicController.from_robot(load_robot("hrp4"), swing_height_m=0.05)
    start = controller.reset()
    left, right = start.left_sole, start.right_sole
    com_m = controller.ik.kinematics(start.q, jacobians=False).com_m
    plan = Plan((Footstep(0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.2, "walk", 0.60, "both"),
                 Footstep(left.x_m, left.y_m, 0.0, 0.0, 1.2, 0.7, 0.2, mode, 0.60, "left"),
                 Footstep(0.25, right.y_m, 0.0, 0.0, 2.1, 0.7, 0.2, mode, 0.60, "right")))
    leans = []
    for k in range(1, 101):
        controller.step(0.01 * k, com_m, np.zeros(3), plan)
        leans.append(controller.state.lean_rad)
    if mode == "run":
        assert max(leans) == 0.0
    else:
        assert np.all(np.diff(leans) <= 0.5 * 0.01 + 1e-12)               # LEAN_RATE_RADPS
        assert leans[-1] == pytest.approx(controller.crouch_lean.lean_rad(0.60))
