"""The running stabiliser's offset: CoP feedback on the IK's CoM target (the pure core, and when
the kinematic controller feeds it)."""
from __future__ import annotations

import numpy as np
import pytest

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.common.plan import Footstep, Plan
from ismpc.fmus.kinematics.controller import KinematicController
from ismpc.fmus.kinematics.stabiliser import RunStabiliser, SupportFeedback
from ismpc.robots import load_robot

# the Python implementation's internals (its state): the twin of the C++ core
pytestmark = pytest.mark.usefixtures("python_kinematics")

STAB = RunStabiliser(zmp_gain_per_s=2.0, leak_s=0.4, max_offset_m=0.05)


def _feedback(cop_x_m: float, com_x_m: float = 10.0) -> SupportFeedback:
    # the measured robot 10 m behind the MPC's world: only positions relative to each CoM count
    return SupportFeedback(np.array([com_x_m, 0.0, 0.7]), np.array([cop_x_m, 0.0, 0.0]),
                           np.array([20.02, 0.0, 0.0]), np.array([20.0, 0.0, 0.7]))


def test_a_cop_behind_the_mpcs_zmp_moves_the_com_target_back_at_the_gain():
    # CoP 0.05 m behind its CoM where the MPC's ZMP is 0.02 m ahead of its own: error -0.07 m
    offset = STAB.step(np.zeros(2), _feedback(9.95), 0.01)
    assert offset == pytest.approx([0.01 * 2.0 * -0.07, 0.0])


def test_the_offset_decays_without_feedback_and_stays_bounded():
    offset = STAB.step(np.array([0.04, 0.0]), None, 0.01)
    assert offset == pytest.approx([0.04 * (1.0 - 0.01 / 0.4), 0.0])
    for _ in range(500):
        offset = STAB.step(offset, _feedback(9.0), 0.01)
    assert np.hypot(*offset) == pytest.approx(0.05)
    assert offset[0] < 0.0


def test_a_flight_cop_leaves_only_the_decay():
    flight = SupportFeedback(np.array([1.0, 0.0, 0.7]), np.full(3, np.nan), np.full(3, np.nan),
                             np.array([1.0, 0.0, 0.7]))
    assert STAB.step(np.array([0.02, 0.0]), flight, 0.01) == pytest.approx([0.02 * (1.0 - 0.01 / 0.4), 0.0])


def test_negative_gains_are_refused():
    with pytest.raises(ConfigError):
        RunStabiliser(zmp_gain_per_s=-1.0, leak_s=0.4, max_offset_m=0.05)


def _offsets_over_a_walk_into_running(cop_error_m: float) -> dict[str, np.ndarray]:
    """A walking step, then running: the plant's CoP sits cop_error_m behind the MPC's ZMP (both
    relative to their CoM) on every tick. Returns the controller's CoM offset at the end of the
    walking step's double support and after the first running stance."""
    controller = KinematicController.from_robot(load_robot("hrp4"), swing_height_m=0.05)
    start = controller.reset()
    com0 = controller.ik.kinematics(start.q, jacobians=False).com_m
    steps, t = [], 0.0
    for x, side, ss, tr, mode in ((start.left_sole.x_m, "left", 0.7, 0.2, "walk"), (0.15, "right", 0.3, 0.15, "run")):
        y = start.left_sole.y_m if side == "left" else start.right_sole.y_m
        steps.append(Footstep(x, y, 0.0, 0.0, t, ss, tr, mode, com0[2], side))
        t += ss + tr
    plan = Plan(tuple(steps))
    first_run, offsets = steps[1], {}
    for k in range(1, int(round((first_run.start_s + first_run.single_support_s) / controller.delta_s)) + 1):
        t = k * controller.delta_s
        com = com0 + np.array([0.15 * min(t / 1.2, 1.0), 0.0, 0.0])
        zmp = com.copy()
        feedback = SupportFeedback(com, zmp + np.array([-cop_error_m, 0.0, 0.0]), zmp, com)
        controller.step(t, com, np.array([0.1, 0.0, 0.0]), plan, feedback=feedback)
        if abs(t + controller.delta_s - first_run.start_s) < 1e-9:   # the last tick before the run
            offsets["before_run"] = controller.state.com_offset_m.copy()
    offsets["after_stance"] = controller.state.com_offset_m.copy()
    return offsets


def test_the_controller_feeds_the_cop_back_from_the_first_running_step_on():
    # before the run the robot stands and walks open loop: the offset stays 0 whatever the CoP;
    # on the running stance a CoP 3 cm behind the ZMP moves the CoM target back
    offsets = _offsets_over_a_walk_into_running(0.03)
    assert offsets["before_run"] == pytest.approx([0.0, 0.0], abs=1e-12)
    assert offsets["after_stance"][0] < -0.005
    assert abs(offsets["after_stance"][1]) < 1e-9


def test_standing_after_a_run_holds_the_offset_whatever_the_cop():
    # walk, run one step, land and stand (a stance footstep): on the stance the offset the run
    # ended with holds, neither fed by the CoP error nor decaying
    controller = KinematicController.from_robot(load_robot("hrp4"), swing_height_m=0.05)
    start = controller.reset()
    com0 = controller.ik.kinematics(start.q, jacobians=False).com_m
    steps, t = [], 0.0
    for x, side, ss, tr, mode in ((start.left_sole.x_m, "left", 0.7, 0.2, "walk"), (0.15, "right", 0.3, 0.15, "run"),
                                  (0.30, "left", 0.5, 0.2, "walk")):
        y = start.left_sole.y_m if side == "left" else start.right_sole.y_m
        steps.append(Footstep(x, y, 0.0, 0.0, t, ss, tr, mode, com0[2], side))
        t += ss + tr
    stand_x = 0.5 * (steps[-1].x_m + steps[-2].x_m)
    steps.append(Footstep(stand_x, 0.0, 0.0, 0.0, t, 2.0, 0.0, "walk", com0[2], "both"))
    plan = Plan(tuple(steps))
    offsets = []
    for k in range(1, int(round((t + 0.5) / controller.delta_s)) + 1):
        tk = k * controller.delta_s
        com = com0 + np.array([stand_x * min(tk / t, 1.0), 0.0, 0.0])
        feedback = SupportFeedback(com, com + np.array([-0.03, 0.01, -com[2]]), com.copy(), com)
        controller.step(tk, com, np.zeros(3), plan, feedback=feedback)
        if tk > t + 1e-9:
            offsets.append(controller.state.com_offset_m.copy())
    assert np.hypot(*offsets[0]) > 1e-3                     # the run's stance moved it
    assert all(np.array_equal(o, offsets[0]) for o in offsets)
