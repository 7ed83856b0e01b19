"""planner.fmu and kinematics.fmu against their cores, in FMPy and libcosim; the SSP of the chain."""
from __future__ import annotations

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from ismpc.fmus.fmi.kinematics_io import JOINT_NAMES
from ismpc.fmus.fmi.mpc_io import PHASE_CODES, SUPPORT_CODES
from ismpc.fmus.fmi.plan_codec import decode_plan, encode_plan, plan_variables
from ismpc.fmus.fmi.ssp import chain_connections, write_ssp
from ismpc.fmus.fmi.terrain_codec import terrain_to_text
from ismpc.fmus.common.plan import Plan
from ismpc.fmus.common.terrain import Overhang, Patch, Terrain
from ismpc.fmus.kinematics import KinematicController, PhaseInfo
from ismpc.fmus.mpc import ComState, IsMpc
from ismpc.fmus.planner import (CommandSchedule, StartFeet, VelocityPlanner, current_index,
                                hrp4_planner_params, support_at, window)
from ismpc.robots import load_robot
from test_fmu_support import FmpySlave, built_fmus, cosim_initial_values, walking_plan

H_S = 0.01
PLAN_NAMES = [v.name for v in plan_variables("output")]
TERRAIN = Terrain(patches=(Patch((-1.0, 0.5), (-1.0, 1.0), 0.0), Patch((0.5, 3.0), (-1.0, 1.0), 0.04)))


@pytest.fixture(scope="session")
def fmu_dir(tmp_path_factory):
    return built_fmus(tmp_path_factory)


def _planner_windows(steps: int, terrain: Terrain = TERRAIN) -> list[Plan]:
    """The planner core in-process, as the FMU drives it: from standing, replanned each tick
    from the support after the two footsteps walked before it (overhang_margin_steps)."""
    planner = VelocityPlanner(hrp4_planner_params(**load_robot("hrp4").planner), terrain)
    schedule = CommandSchedule.constant(vx_mps=0.3)
    plan = planner.plan_from_standing(0.0, StartFeet(), schedule)
    windows = []
    for k in range(steps):
        t = k * H_S
        j = current_index(plan, t)
        plan = planner.plan(t, plan.footsteps[max(j - 2, 0):j] + support_at(plan, t), schedule)
        windows.append(Plan(window(plan, t, 1.8 + H_S).footsteps[:8]))
    return windows


def _as_plan(values: list) -> Plan:
    return decode_plan(dict(zip(PLAN_NAMES, values)))


def test_planner_fmu_gives_the_core_plan_windows(fmu_dir):
    steps = 160
    s = FmpySlave(fmu_dir / "planner.fmu", values={"terrain": terrain_to_text(TERRAIN), "vx_mps": 0.3})
    s.initialise()
    initial = _as_plan(s.get(PLAN_NAMES))
    got = []
    for k in range(steps):
        s.step(k * H_S, H_S)
        got.append(_as_plan(s.get(PLAN_NAMES)))
    s.close()
    expected = _planner_windows(steps)
    assert got == expected                                       # every field, bit for bit
    # the gait itself: stand 1 s, first support on the right foot where it stands, then steps
    # of L = v T forward, alternating, onto the raised patch with its height
    first = initial.footsteps
    assert first[0].side == "both" and first[1].side == "right" and first[1].start_s == 1.0
    assert first[1].y_m == pytest.approx(-0.125) and first[2].y_m == pytest.approx(0.125)
    late = got[-1].footsteps
    assert all(b.x_m > a.x_m for a, b in zip(late[1:-1], late[2:]))
    assert any(f.z_m == 0.04 for f in late if f.x_m > 0.6)


def test_planner_fmu_keeps_the_crouch_of_an_overhang_behind(fmu_dir):
    """Past an overhang the CoM height rises back over overhang_margin_steps steps: the
    replanning sees the overhang under the footsteps just walked."""
    terrain = Terrain(overhangs=(Overhang((0.5, 0.7), (-1.0, 1.0), (1.3, 1.5)),))
    s = FmpySlave(fmu_dir / "planner.fmu", values={"terrain": terrain_to_text(terrain), "vx_mps": 0.3})
    s.initialise()
    heights, got = {}, []   # start_s -> the CoM height of each step while it is the support
    for k in range(800):
        s.step(k * H_S, H_S)
        got.append(_as_plan(s.get(PLAN_NAMES)))
        f = got[-1].footsteps[0]
        heights[f.start_s] = (f.x_m, f.com_height_m)
    s.close()
    assert got == _planner_windows(800, terrain)
    steps = [heights[t] for t in sorted(heights)]
    capped = [j for j, (_, h) in enumerate(steps) if h < 0.56 + 1e-9]
    # h = bottom - head clearance = 1.3 - 0.75 = 0.55 m under it (the default 0.7 m elsewhere),
    # then cap + k / 3 (0.7 - cap) for the k-th step after it
    cap = 1.3 - 0.75
    last = capped[-1]
    assert steps[last][1] == pytest.approx(cap)
    assert steps[last + 1][1] == pytest.approx(cap + (0.7 - cap) / 3)
    assert steps[last + 2][1] == pytest.approx(cap + 2 * (0.7 - cap) / 3)
    assert steps[last + 3][1] == pytest.approx(0.7)


def test_planner_with_invalid_terrain_fails_its_initialisation_and_each_step(fmu_dir):
    s = FmpySlave(fmu_dir / "planner.fmu", values={"terrain": '{"patches": [{"x_m": [1, 0]}]}'})
    with pytest.raises(FMICallException, match="fmi2ExitInitializationMode failed with status 3"):
        s.initialise()          # fmi2Error
    assert any(status == 3 and "terrain.patches[0]" in m for status, m in s.messages), s.messages
    with pytest.raises(FMICallException):
        s.step(0.0, H_S)
    s.close()


@pytest.fixture(scope="module")
def mpc_run():
    """MPC outputs (in-process) over 1.5 s of the walking plan: the kinematics inputs."""
    mpc = IsMpc(load_robot("hrp4").mpc_params())
    com, outs = ComState(np.array([0.0, 0.0, 0.70]), np.zeros(3)), []
    for k in range(150):
        out = mpc.step(k * H_S, com, walking_plan())
        com = ComState(out.com_position_m, out.com_velocity_mps)
        outs.append(out)
    return outs


def _kinematics_inputs(out) -> dict:
    j = out.next_footstep_index
    row = out.footsteps_m[list(out.footstep_indices).index(j)]
    values = {f"com_ref_{a}_m": float(x) for a, x in zip("xyz", out.com_position_m)}
    values.update({f"com_ref_v{a}_mps": float(x) for a, x in zip("xyz", out.com_velocity_mps)})
    values.update(next_footstep_index=int(j), next_footstep_x_m=float(row[0]), next_footstep_y_m=float(row[1]),
                  next_footstep_z_m=float(row[2]), next_footstep_yaw_rad=float(row[3]),
                  phase=PHASE_CODES[out.phase], support_side=SUPPORT_CODES[out.support_side],
                  phase_time_left_s=float(out.phase_time_left_s))
    return values


def test_kinematics_fmu_gives_the_core_joint_targets(fmu_dir, mpc_run):
    names = JOINT_NAMES["hrp4"]
    q_names = [f"q[{i}]" for i in range(len(names))]
    ctrl = KinematicController.from_robot(load_robot("hrp4"), 0.08, iterations_per_tick=4)
    left, right = ctrl.standing_feet()
    reset = ctrl.reset(left, right, t_s=0.0)

    s = FmpySlave(fmu_dir / "kinematics.fmu", values=encode_plan(walking_plan()))
    s.initialise()
    assert s.get(["joint_count"]) == [24]
    assert np.max(np.abs(np.array(s.get(q_names)) - [reset.joint_positions_rad[n] for n in names])) <= 1e-12
    lifted = []
    for k, out in enumerate(mpc_run):
        inputs = _kinematics_inputs(out)
        s.set(inputs)
        s.step(k * H_S, H_S)
        row = ctrl.step((k + 1) * H_S, out.com_position_m, out.com_velocity_mps, walking_plan(),
                        (inputs["next_footstep_x_m"], inputs["next_footstep_y_m"], inputs["next_footstep_z_m"],
                         inputs["next_footstep_yaw_rad"], 0.0),
                        PhaseInfo(out.phase, out.support_side, out.phase_time_left_s))
        q = np.array(s.get(q_names))
        assert np.max(np.abs(q - [row.joint_positions_rad[n] for n in names])) <= 1e-9, k
        com_error, left_down, phase_agrees = s.get(["com_error_m", "left_on_ground", "phase_agrees"])
        assert com_error < 1e-3
        if k + 1 < len(mpc_run):   # the targets are for t + h: the MPC's phase at t differs
            assert phase_agrees == (mpc_run[k + 1].phase == out.phase), k   # only at a boundary
        if not left_down:
            lifted.append(s.get(["left_sole_z_m"])[0])
    s.close()
    # the left foot swings during the first single support (1.0 .. 1.5 s) and rises off the ground
    assert len(lifted) > 30 and max(lifted) > 0.05


@pytest.mark.parametrize("values, message", [
    ({"robot": "atlas"}, "unknown robot 'atlas'; valid robots: hrp4, op3"),
    ({"terrain": '{"patches": [{"x_m": [1, 0]}]}'}, "terrain.patches[0]"),
    ({"swing_height_m": -0.1}, "swing_height_m"),
    ({"flight_attitude_gain": 2.0}, "flight_attitude_gain"),
])
def test_a_bad_kinematics_parameter_is_an_fmi2_error_naming_it(fmu_dir, values, message):
    s = FmpySlave(fmu_dir / "kinematics.fmu", values=values)
    with pytest.raises(FMICallException, match="fmi2ExitInitializationMode failed with status 3"):
        s.initialise()          # fmi2Error
    assert any(status == 3 and message in m for status, m in s.messages), s.messages
    with pytest.raises(FMICallException):
        s.step(0.0, H_S)        # the instance stays in the error state
    s.close()


@pytest.mark.parametrize("values, step_s, message", [
    ({}, 0.02, "must equal the control period delta_s = 0.01 s"),
    ({"plan_count": 13}, 0.01, "plan_count = 13: it must be between 1 and 12"),
])
def test_a_failed_kinematics_step_is_an_fmi2_error_saying_why(fmu_dir, values, step_s, message):
    s = FmpySlave(fmu_dir / "kinematics.fmu")
    s.initialise()
    s.set(values)
    with pytest.raises(FMICallException, match="fmi2DoStep failed with status 3"):
        s.step(0.0, step_s)
    assert any(status == 3 and message in m for status, m in s.messages), s.messages
    s.close()


def test_kinematics_fmu_on_its_start_values_holds_the_standing_posture(fmu_dir):
    """Simulated standalone (no plan, no MPC connected), it steps without a discard and its joint
    targets stay the standing posture of its initialisation, the in-process reset's."""
    names = JOINT_NAMES["hrp4"]
    q_names = [f"q[{i}]" for i in range(len(names))]
    ctrl = KinematicController.from_robot(load_robot("hrp4"), 0.08, iterations_per_tick=4)
    reset = ctrl.reset(*ctrl.standing_feet(), t_s=0.0)
    standing = np.array([reset.joint_positions_rad[n] for n in names])
    s = FmpySlave(fmu_dir / "kinematics.fmu", instance="standalone")
    s.initialise()
    for k in range(50):
        s.step(k * H_S, H_S)
        assert np.max(np.abs(np.array(s.get(q_names)) - standing)) <= 1e-12, k
    assert not any(status >= 2 for status, _ in s.messages), s.messages
    s.close()


def _cosim(fmu, values, steps, names):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    execution = CosimExecution.from_step_size(int(round(H_S * 1e9)))
    index = execution.add_local_slave(CosimLocalSlave(fmu_path=str(fmu), instance_name="x"))
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    refs = cosim_initial_values(execution, index, values)
    rows = []
    for _ in range(steps):
        assert execution.step(1)
        rows.append(observer.last_real_values(index, [refs[n] for n in names]))
    return np.array(rows)


def test_planner_and_kinematics_run_in_libcosim_as_in_fmpy(fmu_dir):
    real_plan = [n for n in PLAN_NAMES if n.endswith(("x_m", "y_m", "start_s"))]
    planner_values = {"vx_mps": 0.3}
    got = _cosim(fmu_dir / "planner.fmu", planner_values, 120, real_plan)
    s = FmpySlave(fmu_dir / "planner.fmu", values=planner_values)
    s.initialise()
    ref = []
    for k in range(120):
        s.step(k * H_S, H_S)
        ref.append(s.get(real_plan))
    s.close()
    assert np.max(np.abs(got - np.array(ref))) <= 1e-12      # the native planner: the same numbers

    q_names = [f"q[{i}]" for i in range(24)]
    kin_values = {**encode_plan(walking_plan()), "com_ref_z_m": 0.70}
    got = _cosim(fmu_dir / "kinematics.fmu", kin_values, 20, q_names + ["com_error_m"])
    s = FmpySlave(fmu_dir / "kinematics.fmu", values=kin_values)
    s.initialise()
    ref = []
    for k in range(20):
        s.step(k * H_S, H_S)
        ref.append(s.get(q_names + ["com_error_m"]))
    s.close()
    assert np.max(np.abs(got - np.array(ref))) <= 1e-12     # the native kinematics: the same numbers
    assert np.all(got[:, -1] < 1e-3)       # the IK holds a 0.70 m CoM over the standing feet


def test_ssp_of_the_controller_chain_runs_in_libcosim(fmu_dir, tmp_path):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver

    from ismpc.fmus.fmi.build import variable_table

    connections = chain_connections({k: variable_table(k) for k in ("planner", "mpc", "kinematics")})
    wired = {(a, b) for a, _, b, _ in connections}
    assert wired == {("planner", "mpc"), ("planner", "kinematics"), ("mpc", "kinematics")}
    assert ("mpc", "next_footstep_x_m", "kinematics", "next_footstep_x_m") in connections
    assert sum(1 for a, _, b, _ in connections if (a, b) == ("planner", "mpc")) == len(PLAN_NAMES)

    ssp = write_ssp(fmu_dir, tmp_path / "controllers.ssp",
                    {"planner": {"robot": "hrp4", "vx_mps": 0.3},
                     "mpc": {"robot": "hrp4", "com_z_m": 0.70, "use_measured_state": False},
                     "kinematics": {"robot": "hrp4"}})
    execution = CosimExecution.from_ssp_file(str(ssp))
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    index = {s.name.decode(): s.index for s in execution.slave_infos()}
    refs = {k: {v.name.decode(): v.reference for v in execution.slave_variables(i)} for k, i in index.items()}
    y = []
    for _ in range(100):
        assert execution.step(1)
        y.append(observer.last_real_values(index["mpc"], [refs["mpc"]["com_ref_y_m"]])[0])
        com_error = observer.last_real_values(index["kinematics"], [refs["kinematics"]["com_error_m"]])[0]
        assert com_error < 1e-3
    assert execution.status().current_time == 100 * int(round(H_S * 1e9))
    # over the standing double support the CoM moves toward the first support foot (right)
    assert y[-1] < -0.02 and all(b <= a + 1e-12 for a, b in zip(y[10:], y[11:]))
