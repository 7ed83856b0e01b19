"""mpc.fmu: same CoM trajectory as the core in-process, in FMPy and in libcosim (OSP); errors and fallback."""
from __future__ import annotations

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from ismpc.fmus.fmi.plan_codec import encode_plan
from ismpc.fmus.mpc import ComState, IsMpc
from ismpc.robots import load_robot
from test_fmu_support import FmpySlave, built_fmus, cosim_initial_values, run_fmpy, walking_plan

DELTA_S = 0.01
STEPS = 200                      # 2 s
COM = ["com_ref_x_m", "com_ref_y_m", "com_ref_z_m"]
COM_ALL = COM + ["com_ref_vx_mps", "com_ref_vy_mps", "com_ref_vz_mps", "f_z_N", "zmp_x_m", "zmp_y_m"]


@pytest.fixture(scope="session")
def fmu_dir(tmp_path_factory):
    return built_fmus(tmp_path_factory)


def _fixed_inputs() -> dict:
    values = encode_plan(walking_plan())
    values.update(com_x_m=0.0, com_y_m=0.0, com_z_m=0.70, use_measured_state=False)
    return values


@pytest.fixture(scope="module")
def in_process():
    """The core's own loop: each tick starts from the previous tick's prediction."""
    mpc = IsMpc(load_robot("hrp4").mpc_params())
    com, rows = ComState(np.array([0.0, 0.0, 0.70]), np.zeros(3)), []
    for k in range(STEPS):
        out = mpc.step(k * DELTA_S, com, walking_plan())
        com = ComState(out.com_position_m, out.com_velocity_mps)
        rows.append([*out.com_position_m, *out.com_velocity_mps, out.f_z_N, *out.zmp_m[:2]])
    return np.array(rows)


@pytest.fixture(scope="module")
def fmpy_run(fmu_dir):
    return run_fmpy(fmu_dir / "mpc.fmu", _fixed_inputs(), COM_ALL, STEPS, DELTA_S)


def test_fmpy_run_matches_the_core_in_process(in_process, fmpy_run):
    assert fmpy_run.shape == in_process.shape == (STEPS, len(COM_ALL))
    assert np.max(np.abs(fmpy_run - in_process)) <= 1e-9
    # and it is a gait: the CoM swings over the first support foot (right, y < 0) during the
    # 1 s double support, then moves forward; its height stays on the 0.70 m reference
    y = fmpy_run[:, 1]
    assert y[99] < -0.03 and fmpy_run[-1, 0] > 0.05
    assert np.max(np.abs(fmpy_run[:, 2] - 0.70)) < 1e-3
    assert np.all(fmpy_run[:, 6] >= load_robot("hrp4").mpc_params().f_min_N - 1e-6)


def test_libcosim_run_matches_fmpy(fmu_dir, fmpy_run):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    execution = CosimExecution.from_step_size(int(round(DELTA_S * 1e9)))   # ns
    index = execution.add_local_slave(CosimLocalSlave(fmu_path=str(fmu_dir / "mpc.fmu"),
                                                      instance_name="mpc"))
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    refs = cosim_initial_values(execution, index, _fixed_inputs())
    rows = []
    for _ in range(STEPS):
        assert execution.step(1)
        rows.append(observer.last_real_values(index, [refs[n] for n in COM_ALL]))
    assert execution.status().current_time == STEPS * int(round(DELTA_S * 1e9))
    assert np.max(np.abs(np.array(rows) - fmpy_run)) <= 1e-12       # the same binary: the same numbers


def test_invalid_robot_is_an_error_at_initialisation_and_every_step_fails(fmu_dir):
    s = FmpySlave(fmu_dir / "mpc.fmu", instance="bad", values={"robot": "atlas"})
    with pytest.raises(FMICallException) as info:
        s.initialise()
    assert info.value.status == 3                                 # fmi2Error
    errors = [m for status, m in s.messages if status == 3]
    assert len(errors) == 1 and "unknown robot 'atlas'" in errors[0] and "hrp4, op3" in errors[0]
    for _ in range(2):
        with pytest.raises(FMICallException) as info:
            s.step(0.0, DELTA_S)
        assert info.value.status == 3
    assert any("after an error" in m for _, m in s.messages)
    s.close()                                                     # no crash on free
    ok = run_fmpy(fmu_dir / "mpc.fmu", _fixed_inputs(), COM, 3, DELTA_S)
    assert ok.shape == (3, 3) and np.all(np.isfinite(ok))


def test_setting_an_output_is_an_error_that_changes_nothing(fmu_dir):
    s = FmpySlave(fmu_dir / "mpc.fmu", values=_fixed_inputs())
    s.initialise()
    s.step(0.0, DELTA_S)
    before = s.get(["com_ref_x_m"])
    with pytest.raises(FMICallException) as info:
        s.set({"com_ref_x_m": 5.0})
    assert info.value.status == 3
    assert s.get(["com_ref_x_m"]) == before
    assert any(status == 3 and "com_ref_x_m is an output" in m for status, m in s.messages)
    s.close()


def test_with_no_input_connected_the_mpc_holds_the_robot_standing(fmu_dir):
    """Simulated standalone on its start values (what an FMU checker or a first try in a new
    tool does): no plan (plan_count 0), no measured CoM. The MPC stands the robot in place: the
    CoM at HRP-4's standing height over the origin, at rest, the ZMP under it, f_z = m g."""
    s = FmpySlave(fmu_dir / "mpc.fmu", instance="standalone")
    s.initialise()
    assert s.get(["com_ref_z_m"]) == [pytest.approx(load_robot("hrp4").com_height_m)]
    mass_kg = load_robot("hrp4").mpc_params().mass_kg
    for k in range(100):
        s.step(k * DELTA_S, DELTA_S)
        x, y, z, vx, vz, zx, zy, fz, phase = s.get(["com_ref_x_m", "com_ref_y_m", "com_ref_z_m",
                                                    "com_ref_vx_mps", "com_ref_vz_mps", "zmp_x_m",
                                                    "zmp_y_m", "f_z_N", "support_side"])
        assert (x, y, vx, vz, zx, zy) == pytest.approx((0.0,) * 6, abs=1e-9)
        assert z == pytest.approx(load_robot("hrp4").com_height_m, abs=1e-9)
        assert fz == pytest.approx(mass_kg * 9.81, rel=1e-6) and phase == 0   # both feet
    assert s.get(["tick", "fallback_count"]) == [100, 0]
    s.close()


def test_a_failing_tick_returns_an_error_status_and_logs_why(fmu_dir):
    s = FmpySlave(fmu_dir / "mpc.fmu", instance="badplan", values={"plan_count": 13})
    s.initialise()
    with pytest.raises(FMICallException) as info:
        s.step(0.0, DELTA_S)
    assert info.value.status == 3          # fmi2Error
    assert any(status == 3 and "plan_count = 13" in m and "set the plan inputs" in m
               for status, m in s.messages), s.messages
    s.close()
    s = FmpySlave(fmu_dir / "mpc.fmu", instance="badstep", values=_fixed_inputs())
    s.initialise()
    with pytest.raises(FMICallException):
        s.step(0.0, 0.02)                  # not the MPC sampling time
    assert any("must equal the MPC sampling time delta_s = 0.01" in m for _, m in s.messages)
    # after fmi2Error the instance only resets: then it initialises and steps again
    s.slave.reset()
    s.slave.setupExperiment(startTime=0.0)
    s.slave.enterInitializationMode()
    s.set(_fixed_inputs())
    s.initialise()
    s.step(0.0, DELTA_S)
    assert s.get(["tick"]) == [1]
    s.close()



@pytest.mark.parametrize("adaptation, kind", [(True, 1), (False, 2)])
def test_infeasible_qp_applies_the_fallback_and_reports_it(fmu_dir, adaptation, kind):
    values = _fixed_inputs()
    # a 1 m/s sideways CoM velocity while standing: no ZMP in the support satisfies the
    # stability constraint
    values.update(use_measured_state=True, com_vy_mps=1.0)
    s = FmpySlave(fmu_dir / "mpc.fmu", values={**values, "footstep_adaptation": adaptation})
    s.initialise()
    s.step(0.0, DELTA_S)
    active, fallback_kind, count, xy_status = s.get(["fallback_active", "fallback_kind",
                                                     "fallback_count", "qp_xy_status"])
    assert active is True and fallback_kind == kind and count == 1
    assert xy_status == (0 if kind == 1 else 1)     # the relaxed QP solves; shifting means none did
    assert np.all(np.isfinite(s.get(COM)))
    s.close()
