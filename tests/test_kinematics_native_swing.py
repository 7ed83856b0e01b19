"""The C++ swing trajectories (ismpc._native.kinematics.plan_swing, swing.hpp) against swing.py's:
the same polynomials (lift-off, apex, clearance window over a riser, running toe-down and
vertical velocities, retargets), and the math of a swing on their own: at the target at rest at
touchdown, C2 through a retarget."""
import numpy as np
import pytest

from ismpc._native import kinematics as core
from ismpc.fmus.common.errors import PlanError
from ismpc.fmus.common.terrain import Patch, Ramp, Terrain
from ismpc.fmus.kinematics.clearance import SoleClearance
from ismpc.fmus.kinematics.native_core import _terrain_dict
from ismpc.fmus.kinematics.swing import FootPose, plan_swing, retarget_swing

STAIRS = Terrain(patches=(Patch((-1.0, 0.705), (-1.0, 1.0), 0.0), Patch((0.705, 1.269), (-1.0, 1.0), 0.08),
                          Patch((1.269, 1.833), (-1.0, 1.0), 0.16)),
                 ramps=(Ramp((1.833, 2.4), (-1.0, 1.0), 0.16, 5.0),))
FOOT_M = (0.24, 0.14)


def _clearance(terrain):
    if terrain is None:
        return None, None
    return (SoleClearance(terrain, *FOOT_M),
            {"terrain": _terrain_dict(terrain), "foot_length_m": FOOT_M[0], "foot_width_m": FOOT_M[1], "margin_m": 0.02})


def _same(py, cpp, times):
    for t in times:
        a, (pose, v, acc) = py.sample(t), cpp.sample(t)
        np.testing.assert_allclose(pose, a.pose.as_array(), atol=1e-12, rtol=0)
        np.testing.assert_allclose(v, a.velocity, atol=1e-10, rtol=0)
        np.testing.assert_allclose(acc, a.acceleration, atol=1e-8, rtol=0)
    assert cpp.move_window == pytest.approx((py.move_start_s, py.move_end_s), abs=1e-12)
    assert cpp.apex_s == pytest.approx(py.apex_s, abs=1e-12)


CASES = [  # lift-off, target, apex height, terrain, lift-off and landing vertical velocities, toe-down
    (FootPose(0.0, 0.1, 0.0), FootPose(0.3, 0.12, 0.0, 0.2), 0.08, None, 0.0, 0.0, 0.0),
    (FootPose(0.55, 0.1, 0.0), FootPose(0.85, 0.1, 0.08), 0.08, STAIRS, 0.0, 0.0, 0.0),   # up a riser
    (FootPose(0.6, 0.1, 0.0), FootPose(0.85, 0.1, 0.08), 0.03, STAIRS, 0.0, 0.0, 0.0),    # early apex, late start
    (FootPose(0.95, -0.1, 0.08), FootPose(0.6, -0.1, 0.0), 0.03, STAIRS, 0.0, 0.0, 0.0),  # down: early end
    (FootPose(1.6, 0.1, 0.16), FootPose(2.0, 0.1, 0.174, 0.0, 0.087), 0.08, STAIRS, 0.0, 0.0, 0.0),  # onto the ramp
    (FootPose(0.0, 0.1, 0.0, 0.0, 0.05), FootPose(0.5, 0.1, 0.0), 0.08, None, 0.4, -0.4, 0.17),     # running
]


@pytest.mark.parametrize("liftoff,target,apex_m,terrain,up,down,toe", CASES)
def test_native_swing_equals_the_python_one_also_after_retargets(liftoff, target, apex_m, terrain, up, down, toe):
    clearance, clearance_dict = _clearance(terrain)
    times = np.linspace(-0.1, 1.0, 111)
    py = plan_swing(liftoff, target, 0.0, 0.8, apex_m, clearance, up, down, toe)
    cpp = core.plan_swing(tuple(liftoff.as_array()), tuple(target.as_array()), 0.0, 0.8, apex_m, clearance_dict,
                          up, down, toe)
    _same(py, cpp, times)
    for t_s, dx_m, touchdown_s in ((0.2, 0.03, 0.8), (0.5, -0.02, 0.85), (0.79995, 0.01, 0.8)):
        moved = FootPose(target.x_m + dx_m, target.y_m - dx_m, target.z_m, target.yaw_rad + dx_m, target.slope_rad)
        py = retarget_swing(py, t_s, moved, touchdown_s)
        cpp = cpp.retarget(t_s, tuple(moved.as_array()), touchdown_s)
        _same(py, cpp, times)


def test_a_native_swing_lands_on_its_target_at_rest_and_stays_c2_through_a_retarget():
    target = (0.3, 0.12, 0.05, 0.2, 0.0)
    swing = core.plan_swing((0.0, 0.1, 0.0, 0.0, 0.0), target, 0.0, 0.8, 0.08)
    pose, v, a = swing.sample(0.8)
    np.testing.assert_allclose(pose, target, atol=1e-12)
    np.testing.assert_allclose(v, 0.0, atol=1e-12)
    np.testing.assert_allclose(a, 0.0, atol=1e-12)
    assert swing.sample(0.4)[0][2] == pytest.approx(0.05 + 0.08, abs=1e-12)   # apex above the higher ground
    moved = swing.retarget(0.3, (0.35, 0.1, 0.05, 0.2, 0.0))
    for before, after in zip(swing.sample(0.3), moved.sample(0.3)):
        np.testing.assert_allclose(after, before, atol=1e-12)                 # position, velocity, acceleration
    pose, v, _ = moved.sample(0.8)
    np.testing.assert_allclose(pose, (0.35, 0.1, 0.05, 0.2, 0.0), atol=1e-12)
    np.testing.assert_allclose(v, 0.0, atol=1e-12)


def test_a_native_running_swing_lands_falling_with_the_body():
    swing = core.plan_swing((0.0, 0.1, 0.0, 0.0, 0.0), (0.5, 0.1, 0.0, 0.0, 0.0), 0.0, 0.4, 0.06,
                            liftoff_velocity_z_mps=0.5, landing_velocity_z_mps=-0.5, toe_down_rad=0.17)
    assert swing.sample(0.0)[1][2] == pytest.approx(0.5, abs=1e-12)
    assert swing.sample(0.4)[1][2] == pytest.approx(0.0, abs=1e-12)            # held at the end
    assert swing.sample(0.4 - 1e-6)[1][2] == pytest.approx(-0.5, abs=1e-4)
    assert min(swing.sample(t)[0][4] for t in np.linspace(0.0, 0.4, 41)) == pytest.approx(-0.17, abs=1e-9)


def test_native_swing_errors_name_the_timing_and_the_height():
    with pytest.raises(PlanError, match="touchdown at 0.1000 s precedes lift-off at 0.2000 s"):
        core.plan_swing((0,) * 5, (0,) * 5, 0.2, 0.1, 0.05)
    with pytest.raises(PlanError, match="apex height -0.01 m is negative"):
        core.plan_swing((0,) * 5, (0,) * 5, 0.0, 0.5, -0.01)
