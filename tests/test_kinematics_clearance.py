"""Riser clearance of swing feet: the sole never cuts into a tread on the way up or down a stair."""
import numpy as np
import pytest

from ismpc.fmus.common.terrain import Patch, Ramp, Terrain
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


RAMP = Terrain(patches=(Patch((-1.0, 3.0085), (-1.0, 1.0), 0.0), Patch((3.8665, 5.0), (-1.0, 1.0), 0.120584)),
               ramps=(Ramp((3.0085, 3.8665), (-1.0, 1.0), 0.0, 8.0),))


def test_a_ramp_counts_with_its_surface_under_the_sole():
    clearance = SoleClearance(RAMP, *FOOT_M)
    high, low = clearance.heights_m(np.array([[3.3, 0.09, 0.0], [2.9, 0.09, 0.0]]))
    tan8 = np.tan(np.radians(8.0))
    # under a sole from x = 3.19 to 3.41 m: the ramp at its two ends, not the ramp's top (0.12 m)
    assert high[0] == pytest.approx((3.41 - 3.0085) * tan8) and low[0] == pytest.approx((3.19 - 3.0085) * tan8)
    # a sole straddling the foot of the ramp: the floor below, the ramp's start above
    assert low[1] == pytest.approx(0.0) and high[1] == pytest.approx((3.01 - 3.0085) * tan8, abs=1e-9)


def test_a_running_swing_onto_a_ramp_lands_tilted_and_stays_above_the_surface():
    clearance = SoleClearance(RAMP, *FOOT_M)
    ramp = RAMP.ramps[0]
    target = FootPose(3.57, 0.09, ramp.height_at_m(3.57), 0.0, np.radians(8.0))
    swing = plan_swing(FootPose(2.71, 0.09, 0.0), target, 6.31, 6.87, 0.06, clearance, 0.3, -0.3)
    assert swing.sample(6.87).pose.as_array() == pytest.approx(target.as_array())
    # the ramp's tilt under the landing sole is not a riser: most of the swing moves forward
    assert swing.move_end_s - swing.move_start_s >= 0.9 * 0.56
    for t in np.linspace(6.31, 6.87, 141):
        pose = swing.sample(t).pose
        ground = ramp.height_at_m(pose.x_m) if pose.x_m > ramp.x_m[0] else 0.0
        assert pose.z_m >= ground - 1e-9


def test_a_swing_along_a_ramp_needs_no_riser_margin():
    # both footsteps on the ramp: the ground under the path is the ramp's surface, below the
    # straight line between the soles; a ramp taken as a box at its top height (0.12 m) asked
    # the sole to pass 2 cm above that top
    clearance = SoleClearance(RAMP, *FOOT_M)
    ramp = RAMP.ramps[0]
    start, goal = np.array([3.2, 0.09, 0.0]), np.array([3.6, 0.09, 0.0])
    required = clearance.required_z_m(start, goal, ramp.height_at_m(3.2))
    xs = np.linspace(3.2, 3.6, len(required))
    assert np.all(required <= np.array([ramp.height_at_m(x + 0.11) for x in xs]) + 1e-9)
    assert required.max() < ramp.height_at_m(ramp.x_m[1])      # the old box asked 0.14 m
