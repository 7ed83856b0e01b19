"""The PyBullet plant: standing balance, contact forces and ZMP, pushes, falls, terrain, overhangs."""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.common.terrain import Overhang, Patch, Ramp, Terrain
from ismpc.fmus.mpc.params import GRAVITY_MPS2
from ismpc.orchestrator.plant import PybulletPlant
from ismpc.robots import ROBOT_NAMES, load_robot

STEP_S = 0.01


@pytest.fixture(scope="module", params=ROBOT_NAMES)
def spec(request):
    return load_robot(request.param)


def _sole_frames(plant):
    out = []
    for frame in (plant.spec.left_sole_frame, plant.spec.right_sole_frame):
        state = plant.client.getLinkState(plant.body.body_id, plant.body.link_index[frame],
                                          computeForwardKinematics=True)
        rot = np.array(plant.client.getMatrixFromQuaternion(state[5])).reshape(3, 3)
        out.append((np.array(state[4]), rot))
    return out


def _support_polygon(plant) -> ConvexHull:
    """Convex hull (xy) of the two sole rectangles."""
    half = 0.5 * np.array([plant.spec.foot_length_m, plant.spec.foot_width_m, 0.0])
    corners = [pos + rot @ (half * np.array([sx, sy, 0.0]))
               for pos, rot in _sole_frames(plant) for sx in (-1, 1) for sy in (-1, 1)]
    return ConvexHull(np.array(corners)[:, :2])


def _inside(hull: ConvexHull, point_xy, margin_m: float = 0.0) -> bool:
    return bool(np.all(hull.equations[:, :2] @ point_xy + hull.equations[:, 2] <= -margin_m))


def test_standing_in_the_initial_posture_is_balanced(spec):
    with PybulletPlant(spec) as plant:
        start = plant.measure()
        soles = _sole_frames(plant)
        for pos, rot in soles:          # soles exactly on the ground, flat
            assert pos[2] == pytest.approx(0.0, abs=1e-6)
            np.testing.assert_allclose(rot[:, 2], [0, 0, 1], atol=1e-6)
        np.testing.assert_allclose(0.5 * (soles[0][0] + soles[1][0])[:2], [0, 0], atol=1e-6)
        assert start.com_position_m[2] == pytest.approx(spec.com_height_m, abs=0.005)
        weight_N = spec.mass_kg * GRAVITY_MPS2
        for _ in range(int(2.0 / STEP_S)):
            plant.step(STEP_S)
            m = plant.measure()
            assert not m.fallen, m.fall_reason
            assert m.left_contact and m.right_contact
            assert _inside(_support_polygon(plant), m.zmp_m[:2])
        assert np.linalg.norm(m.com_position_m[:2] - start.com_position_m[:2]) < 0.01
        assert m.total_force_N == pytest.approx(weight_N, rel=0.05)
        # at rest the ZMP sits under the CoM, and the feet share the weight
        np.testing.assert_allclose(m.zmp_m[:2], m.com_position_m[:2], atol=0.01)
        assert min(m.left_force_N, m.right_force_N) > 0.3 * weight_N
        assert np.linalg.norm(m.com_velocity_mps) < 0.01


@pytest.mark.parametrize("direction", [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0)])
def test_a_push_changes_the_com_velocity_by_its_impulse(spec, direction):
    # frictionless ground: the only horizontal force on the robot is the push
    force_N = 2.0 * spec.mass_kg * np.array(direction)
    duration_s = 0.1
    with PybulletPlant(spec, friction=0.0) as plant:
        plant.step(0.2)
        before = plant.measure().com_velocity_mps
        plant.apply_push(force_N, duration_s)
        plant.step(duration_s)
        after = plant.measure()
        expected = force_N * duration_s / spec.mass_kg
        delta = after.com_velocity_mps - before
        assert np.dot(delta, direction) == pytest.approx(np.linalg.norm(expected), rel=0.2)
        plant.step(0.1)       # the push is over: momentum is conserved on frictionless ground
        later = plant.measure().com_velocity_mps
        np.testing.assert_allclose(later[:2], after.com_velocity_mps[:2], atol=0.2 * np.linalg.norm(expected))


def test_a_strong_push_with_friction_tips_the_robot_over(spec):
    with PybulletPlant(spec) as plant:
        plant.apply_push((0.0, 6.0 * spec.mass_kg, 0.0), 0.2)
        for _ in range(300):
            plant.step(STEP_S)
            if plant.measure().fallen:
                break
        m = plant.measure()
        assert m.fallen and m.fall_time_s is not None and m.fall_time_s > 0.0
        assert "touched the ground" in m.fall_reason or "base" in m.fall_reason


def test_a_collapse_posture_is_a_fall_with_a_reason(spec):
    knees = [j for j in spec.joint_names if "KNEE" in j.upper()]
    with PybulletPlant(spec) as plant:
        collapse = {j: 0.0 for j in spec.joint_names}
        collapse.update({j: math.radians(120.0) for j in knees})
        for _ in range(300):
            plant.step(STEP_S, collapse)
            if plant.measure().fallen:
                break
        m = plant.measure()
        assert m.fallen, "a robot folding its knees to 120 deg must fall"
        assert m.fall_reason.startswith(("link", "base")) and "t = " in m.fall_reason
        plant.step(STEP_S, spec.initial_posture_rad)
        assert plant.measure().fallen          # latched
        plant.reset()
        assert not plant.measure().fallen


def test_the_base_below_its_fall_height_is_a_fall(spec):
    raised = replace(spec, fall_base_height_m=spec.com_height_m + 0.5)
    with PybulletPlant(raised) as plant:
        plant.step(STEP_S)
        m = plant.measure()
        assert m.fallen and m.fall_reason.startswith("base")


def test_a_sole_off_the_ground_has_no_measured_pose(spec):
    with PybulletPlant(spec) as plant:
        plant.step(0.3)
        assert all(math.isfinite(v) for v in plant.measure().left_sole_position_m)
        base, quat = plant.client.getBasePositionAndOrientation(plant.body.body_id)
        plant.client.resetBasePositionAndOrientation(plant.body.body_id, np.add(base, [0, 0, 0.2]), quat)
        plant.step(0.02)                  # falling from 0.2 m: 0.064 s to touch down
        m = plant.measure()
        assert not (m.left_contact or m.right_contact)
        for value in (*m.left_sole_position_m, *m.right_sole_position_m, m.left_sole_yaw_rad):
            assert math.isnan(value)


def test_a_short_drop_lands_on_the_feet_without_a_fall(spec):
    with PybulletPlant(spec) as plant:
        plant.reset(lift_m=0.02)
        assert not plant.measure().left_contact
        plant.step(1.0)
        m = plant.measure()
        assert not m.fallen, m.fall_reason
        assert m.total_force_N == pytest.approx(spec.mass_kg * GRAVITY_MPS2, rel=0.05)


def test_sole_contact_covers_every_physics_step_since_the_last_measurement(spec):
    drop_m = 0.05
    landing_s = math.sqrt(2.0 * drop_m / GRAVITY_MPS2)          # 0.10 s of free fall
    with PybulletPlant(spec) as plant:
        plant.reset(lift_m=drop_m)
        plant.step(0.5 * landing_s - (0.5 * landing_s) % 0.001)  # half way down: airborne throughout
        assert not plant.measure().sole_contact
        plant.step(0.1)                                          # lands during this step
        assert plant.measure().sole_contact
        plant.step(0.5)
        assert plant.measure().sole_contact                      # standing


def test_world_boxes_have_their_top_faces_at_the_terrain_heights():
    terrain = Terrain(
        patches=(Patch((-1.0, 1.0), (-1.0, 1.0), 0.0), Patch((1.0, 1.3), (-1.0, 1.0), 0.08),
                 Patch((1.3, 1.6), (-1.0, 1.0), 0.16), Patch((1.6, 3.0), (-1.0, 1.0), 0.24)),
        ramps=(Ramp((3.0, 4.0), (-1.0, 1.0), 0.24, 8.0), Ramp((4.0, 5.0), (-1.0, 1.0), 0.24 + math.tan(math.radians(8.0)), -8.0)),
        overhangs=(Overhang((0.5, 0.8), (-1.0, 1.0), (1.25, 1.6)),),
    )
    with PybulletPlant(load_robot("op3"), terrain, start_x_m=-0.5) as plant:
        c = plant.client

        def top(x, y):
            hit = c.rayTest((x, y, 3.0), (x, y, -3.0))[0]
            assert hit[0] in plant.world.ground_ids
            return hit[3][2]

        for p in terrain.patches:
            for x in np.linspace(p.x_m[0] + 0.01, p.x_m[1] - 0.01, 3):
                if not 0.45 < x < 0.85:              # under the overhang the ray hits it first
                    assert top(x, 0.7) == pytest.approx(p.z_m, abs=1e-6)
        for r in terrain.ramps:
            for x in np.linspace(r.x_m[0] + 0.01, r.x_m[1] - 0.01, 5):
                assert top(x, 0.3) == pytest.approx(r.height_at_m(x), abs=1e-6)
        below = c.rayTest((0.65, 0.7, 0.5), (0.65, 0.7, 3.0))[0]
        assert below[0] in plant.world.overhang_ids and below[3][2] == pytest.approx(1.25, abs=1e-6)


def test_the_robot_starts_on_a_raised_patch_with_its_heading(spec):
    terrain = Terrain(patches=(Patch((-1.0, 1.0), (-1.0, 1.0), 0.0), Patch((1.0, 2.0), (-1.0, 1.0), 0.06)))
    with PybulletPlant(spec, terrain, start_x_m=1.5, start_y_m=0.1, start_yaw_rad=math.pi / 2) as plant:
        (left, _), (right, _) = _sole_frames(plant)
        assert left[2] == pytest.approx(0.06, abs=1e-6) and right[2] == pytest.approx(0.06, abs=1e-6)
        np.testing.assert_allclose(0.5 * (left + right)[:2], [1.5, 0.1], atol=1e-6)
        assert left[0] < right[0]            # facing +y, the left foot is towards -x
        plant.step(0.5)
        m = plant.measure()
        assert not m.fallen
        assert m.total_force_N == pytest.approx(spec.mass_kg * GRAVITY_MPS2, rel=0.05)
        # the soles on the ground are measured where they stand, heading +y
        for measured, sole, yaw in ((m.left_sole_position_m, left, m.left_sole_yaw_rad),
                                    (m.right_sole_position_m, right, m.right_sole_yaw_rad)):
            np.testing.assert_allclose(measured, sole, atol=2e-3)
            assert yaw == pytest.approx(math.pi / 2, abs=0.01)


def test_overhang_contact_is_detected_when_the_head_touches_it(spec):
    span = ((-0.5, 0.5), (-0.5, 0.5))
    touching = Terrain(overhangs=(Overhang(*span, (spec.head_height_m - 0.005, spec.head_height_m + 0.3)),))
    clear = Terrain(overhangs=(Overhang(*span, (spec.head_height_m + 0.03, spec.head_height_m + 0.3)),))
    with PybulletPlant(spec, touching) as plant:
        plant.step(0.05)
        assert plant.measure().overhang_contact
    with PybulletPlant(spec, clear) as plant:
        plant.step(0.3)
        m = plant.measure()
        assert not m.overhang_contact and not m.fallen


def test_two_plants_in_one_process_are_independent():
    spec = load_robot("op3")
    with PybulletPlant(spec) as a, PybulletPlant(spec, friction=0.0) as b:
        assert a.client._client != b.client._client
        a.apply_push((10.0, 0.0, 0.0), 0.05)
        a.step(0.05)
        assert a.measure().t_s == pytest.approx(0.05) and b.measure().t_s == 0.0
        assert abs(b.measure().com_velocity_mps[0]) < 1e-3 < abs(a.measure().com_velocity_mps[0])


def test_invalid_inputs_raise_config_errors():
    spec = load_robot("op3")
    with PybulletPlant(spec) as plant:
        with pytest.raises(ConfigError, match="unknown joint"):
            plant.step(STEP_S, {"no_such_joint": 0.0})
        with pytest.raises(ConfigError, match="multiple of the physics step"):
            plant.step(0.0105)
        with pytest.raises(ConfigError, match="3-vector"):
            plant.apply_push((1.0, 2.0), 0.1)
    with pytest.raises(ConfigError, match="not on any terrain"):
        PybulletPlant(spec, Terrain(patches=(Patch((0.0, 1.0), (0.0, 1.0), 0.0),)), start_x_m=5.0)
