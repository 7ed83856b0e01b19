"""The running stabiliser's offset: CoP feedback on the IK's CoM target (pure core)."""
from __future__ import annotations

import numpy as np
import pytest

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.kinematics.stabiliser import RunStabiliser, SupportFeedback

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
