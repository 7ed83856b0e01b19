"""Riser clearance of swing feet: the sole never cuts into a tread on the way up or down a stair."""
import numpy as np
import pytest

from ismpc.fmus.common.terrain import Patch, Terrain
from ismpc.fmus.kinematics.clearance import SoleClearance
from ismpc.fmus.kinematics.swing import FootPose, plan_swing

FOOT_M = (0.22, 0.12)
RISER_X_M = 0.705
STAIR = Terrain(patches=(Patch((-1.0, RISER_X_M), (-1.0, 1.0), 0.0), Patch((RISER_X_M, 2.0), (-1.0, 1.0), 0.08)))


def _lowest_gap_m(swing, clearance: SoleClearance, t0: float, t1: float) -> float:
    """Smallest height of the sole above the ground under it (m) over the swing."""
    gaps = []
    for t in np.linspace(t0, t1, 701):
        pose = swing.sample(t).pose
        high, _ = clearance.heights_m(np.array([[pose.x_m, pose.y_m, pose.yaw_rad]]))
        gaps.append(pose.z_m - high[0])
    return min(gaps)


@pytest.mark.parametrize("start_x_m, target_x_m", [(0.564, 1.128), (0.282, 0.846)])
def test_a_swing_up_a_riser_passes_above_the_upper_tread(start_x_m, target_x_m):
    clearance = SoleClearance(STAIR, *FOOT_M)
    swing = plan_swing(FootPose(start_x_m, -0.125, 0.0), FootPose(target_x_m, -0.125, 0.08), 1.0, 1.7,
                       0.06, clearance)
    assert swing.sample(1.7).pose.as_array() == pytest.approx([target_x_m, -0.125, 0.08, 0, 0])
    # the toe starts 0.019 m from the riser: without the terrain the sole cuts into the tread
    blind = plan_swing(FootPose(0.564, -0.125, 0.0), FootPose(1.128, -0.125, 0.08), 1.0, 1.7, 0.06)
    if start_x_m == 0.564:
        assert _lowest_gap_m(blind, clearance, 1.0, 1.7) < -0.01
    assert _lowest_gap_m(swing, clearance, 1.0, 1.7) > -1e-4
    # the horizontal motion keeps most of the swing: no violent forward swing
    assert swing.move_end_s - swing.move_start_s >= 0.5 * 0.7


def test_a_swing_down_a_riser_leaves_the_upper_tread_before_descending():
    down = Terrain(patches=(Patch((-1.0, RISER_X_M), (-1.0, 1.0), 0.08), Patch((RISER_X_M, 2.0), (-1.0, 1.0), 0.0)))
    clearance = SoleClearance(down, *FOOT_M)
    swing = plan_swing(FootPose(0.282, 0.125, 0.08), FootPose(0.846, 0.125, 0.0), 0.0, 0.7, 0.06, clearance)
    assert _lowest_gap_m(swing, clearance, 0.0, 0.7) > -1e-4


def test_on_level_ground_the_swing_is_the_plain_one():
    clearance = SoleClearance(Terrain(), *FOOT_M)
    assert clearance.level
    a = plan_swing(FootPose(0.0, 0.1, 0.0), FootPose(0.3, 0.1, 0.0), 0.0, 0.6, 0.06, clearance)
    b = plan_swing(FootPose(0.0, 0.1, 0.0), FootPose(0.3, 0.1, 0.0), 0.0, 0.6, 0.06)
    for t in np.linspace(0.0, 0.6, 61):
        np.testing.assert_allclose(a.sample(t).pose.as_array(), b.sample(t).pose.as_array(), atol=1e-12)
