"""The plant's sensors (orchestrator/plant/sensors.py): encoders, IMU and ankle force/torque of a
robot standing still; the noise's statistics and seed; the delay of whole control periods."""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.mpc.params import GRAVITY_MPS2
from ismpc.orchestrator.config import PlantConfig
from ismpc.orchestrator.plant import PybulletPlant
from ismpc.orchestrator.plant.sensors import NOISE_STD, SensorChannel, SensorReadings, read_sensors
from ismpc.orchestrator.scenario.keys import keys_markdown
from ismpc.robots import ROBOT_NAMES, load_robot

STEP_S = 0.01


def _standing_readings(name: str, periods: int) -> tuple[PybulletPlant, list[SensorReadings]]:
    """The clean readings of each control period of a robot standing in its initial posture."""
    plant = PybulletPlant(load_robot(name))
    readings, velocity = [], None
    for _ in range(periods):
        plant.step(STEP_S)
        r, velocity = read_sensors(plant, plant.measure(), velocity, STEP_S)
        readings.append(r)
    return plant, readings


@pytest.fixture(scope="module", params=ROBOT_NAMES)
def standing(request):
    plant, readings = _standing_readings(request.param, 100)
    yield plant, readings[50:]          # after 0.5 s of settling
    plant.close()


def test_a_standing_robot_reads_gravity_no_rotation_and_its_weight(standing):
    plant, readings = standing
    weight_N = plant.spec.mass_kg * GRAVITY_MPS2
    for r in readings:
        # the waist upright: the accelerometer's specific force is +g along the base z axis
        np.testing.assert_allclose(r.imu_specific_force_mps2, [0.0, 0.0, GRAVITY_MPS2], atol=0.05)
        np.testing.assert_allclose(r.imu_angular_velocity_radps, 0.0, atol=0.005)
        quat = r.imu_orientation_quat_xyzw
        assert abs(quat[3]) == pytest.approx(1.0, abs=1e-3)   # the start heading: no yaw
        # feet flat: the sole frame's z is the world's; their forces carry the weight
        total = r.left_force_N + r.right_force_N
        assert total[2] == pytest.approx(weight_N, rel=0.01)
        np.testing.assert_allclose(total[:2], 0.0, atol=0.01 * weight_N)
        for side in ("left", "right"):     # each CoP on its sole
            assert r.force_N(side)[2] > 0.3 * weight_N
            cop = r.cop_m(side)
            assert abs(cop[0]) < 0.5 * plant.spec.foot_length_m and abs(cop[1]) < 0.5 * plant.spec.foot_width_m
        np.testing.assert_allclose(r.joint_positions_rad,
                                   [plant.spec.initial_posture_rad[j] for j in plant.spec.joint_names], atol=0.01)
        np.testing.assert_allclose(r.joint_velocities_radps, 0.0, atol=0.05)


def test_the_accelerometer_sees_the_base_accelerate():
    """A push accelerates the base: the specific force follows the base origin's velocity change."""
    plant = PybulletPlant(load_robot("hrp4"))
    velocity = None
    for _ in range(30):
        plant.step(STEP_S)
        r, velocity = read_sensors(plant, plant.measure(), velocity, STEP_S)
    plant.apply_push([60.0, 0.0, 0.0], 0.05)
    plant.step(STEP_S)
    m = plant.measure()
    r, _ = read_sensors(plant, m, velocity, STEP_S)
    expected = (np.asarray(m.base_linear_velocity_mps) - velocity) / STEP_S
    assert expected[0] > 0.3
    assert r.imu_specific_force_mps2[0] == pytest.approx(expected[0], rel=0.05)
    plant.close()


def _clean(k: int = 0) -> SensorReadings:
    a = lambda *v: np.array(v, dtype=float)
    return SensorReadings(t_s=k * STEP_S, joint_positions_rad=a(0.1, -0.2, 0.3),
                          joint_velocities_radps=a(0.0, 0.5, 0.0),
                          imu_orientation_quat_xyzw=a(0.0, 0.0, math.sin(0.2), math.cos(0.2)),
                          imu_angular_velocity_radps=a(0.0, 0.1, 0.0), imu_specific_force_mps2=a(0.0, 0.0, 9.81),
                          left_force_N=a(1.0, 2.0, 200.0), right_force_N=a(0.0, 0.0, 180.0),
                          left_cop_m=a(0.01, 0.0), right_cop_m=a(np.nan, np.nan))


def _rotvec(q_from, q_to) -> np.ndarray:
    """The small rotation (rad, in q_from's frame) taking q_from to q_to (quaternions xyzw)."""
    x, y, z, w = q_from
    inv = np.array([-x, -y, -z, w])
    ax, ay, az, aw = inv
    bx, by, bz, bw = q_to
    d = np.array([aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
                  aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz])
    return 2.0 * d[:3] * np.sign(d[3])


def test_noise_has_the_documented_standard_deviations_and_follows_the_seed():
    clean = _clean()
    channel = SensorChannel(noise=True, seed=7)
    noisy = [channel(clean) for _ in range(4000)]
    std = lambda field: np.std(np.array([getattr(r, field) for r in noisy]) - getattr(clean, field), axis=0)
    for field, key in (("joint_positions_rad", "encoder_rad"), ("joint_velocities_radps", "encoder_radps"),
                       ("imu_angular_velocity_radps", "gyro_radps"),
                       ("imu_specific_force_mps2", "accelerometer_mps2"),
                       ("left_force_N", "force_N"), ("right_force_N", "force_N"), ("left_cop_m", "cop_m")):
        np.testing.assert_allclose(std(field), NOISE_STD[key], rtol=0.06, err_msg=field)
    turns = np.array([_rotvec(clean.imu_orientation_quat_xyzw, r.imu_orientation_quat_xyzw) for r in noisy])
    np.testing.assert_allclose(turns.std(axis=0), NOISE_STD["orientation_rad"], rtol=0.06)
    np.testing.assert_allclose(turns.mean(axis=0), 0.0, atol=3e-4)
    for r in noisy[:5]:
        assert np.linalg.norm(r.imu_orientation_quat_xyzw) == pytest.approx(1.0, abs=1e-12)
        assert np.all(np.isnan(r.right_cop_m))    # a foot without force keeps no CoP
    # the same seed gives the same readings; another seed others
    again = SensorChannel(noise=True, seed=7)
    other = SensorChannel(noise=True, seed=8)
    for r in noisy[:20]:
        a, b = again(clean), other(clean)
        np.testing.assert_array_equal(a.left_force_N, r.left_force_N)
        np.testing.assert_array_equal(a.imu_orientation_quat_xyzw, r.imu_orientation_quat_xyzw)
        assert not np.array_equal(b.left_force_N, r.left_force_N)


def test_without_noise_the_readings_pass_unchanged():
    channel = SensorChannel()
    clean = _clean()
    assert channel(clean) is clean


@pytest.mark.parametrize("delay", [1, 3])
def test_a_delay_of_k_ticks_hands_out_the_reading_of_k_ticks_earlier(delay):
    channel = SensorChannel(noise=True, delay_ticks=delay, seed=1)
    handed, fed = [], []
    for k in range(10):
        out = channel(_clean(k))
        handed.append(out)
        fed.append(channel._fifo[-1])     # the (noisy) reading of this tick
    for k in range(10):
        assert handed[k] is fed[max(k - delay, 0)]
        assert handed[k].t_s == pytest.approx(max(k - delay, 0) * STEP_S)


@pytest.mark.parametrize("bad", [-1, 1.5, True])
def test_a_delay_must_be_a_non_negative_integer(bad):
    with pytest.raises(ConfigError, match="sensor_delay_ticks"):
        SensorChannel(delay_ticks=bad)


def test_the_two_plant_keys_are_in_the_schema_and_the_config():
    table = keys_markdown()
    assert "`plant.sensor_noise`" in table and "`plant.sensor_delay_ticks`" in table
    cfg = PlantConfig()
    assert cfg.sensor_noise is False and cfg.sensor_delay_ticks == 0
    assert replace(cfg, sensor_delay_ticks=2).sensor_delay_ticks == 2
