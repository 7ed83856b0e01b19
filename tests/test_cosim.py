"""The controller chain through its FMUs (FMPy) against the cores in-process, on the point mass."""
from __future__ import annotations

import numpy as np
import pytest

from dataclasses import replace

from ismpc.fmus.common.errors import ConfigError, IsmpcError
from ismpc.fmus.common.plan import Plan
from ismpc.fmus.planner import window
from ismpc.fmus.fmi_kinematics_io import start_soles
from ismpc.fmus.kinematics import KinematicController, PhaseInfo
from ismpc.fmus.kinematics.swing import FootPose
from ismpc.fmus.mpc import ComState, VhipPlant
from ismpc.orchestrator.chain import InProcessChain
from ismpc.orchestrator.config import resolve
from ismpc.orchestrator.cosim import CosimError, FmuChain, built_fmu_dir
from ismpc.orchestrator.cosim_params import check_fmu_parameters
from ismpc.orchestrator.cosim_plan import plan_changed
from ismpc.orchestrator.cosim_slave import FmuInstance
from ismpc.orchestrator.scenario import parse_scenario

DELTA_S = 0.01


def _config(command: str, extra: str = ""):
    text = f"name: cosim\nrobot: hrp4\nduration_s: 3.0\ncommand:\n  - {command}\n{extra}"
    return resolve(parse_scenario(text))


def _closed_loop(chain, cfg, seconds: float, each=None):
    """The chain on the VH-IP point mass (the MPC's own model): CoM after each tick, outputs."""
    f0 = chain.plan.footsteps[0]
    plant = VhipPlant(np.array([f0.x_m, f0.y_m, f0.z_m + f0.com_height_m]), np.zeros(3), cfg.mpc.mass_kg)
    coms, outs = [], []
    for k in range(int(round(seconds / DELTA_S))):
        t = round(k * DELTA_S, 9)
        out, replanned = chain.tick(t, plant.state())
        if each is not None:
            each(t, out)
        plant.apply(out)
        coms.append(plant.position_m.copy())
        outs.append((out, replanned))
    return np.array(coms), outs


@pytest.mark.parametrize("command", ["{t_s: 0.0, vx_mps: 0.3}",
                                     "{t_s: 0.0, vx_mps: 0.25, yaw_rate_radps: 0.2}"])
def test_the_fmu_chain_gives_the_in_process_trajectory(command):
    cfg = _config(command)
    ref, ref_outs = _closed_loop(InProcessChain(cfg), cfg, 3.0)
    with FmuChain(cfg, kinematics=False) as chain:
        got, outs = _closed_loop(chain, cfg, 3.0)
        assert chain.mpc.state.ticks == 300
        windows_end = chain.plan
    assert np.max(np.abs(got - ref)) <= 1e-9
    for (a, _), (b, _) in zip(ref_outs, outs):
        assert abs(a.f_z_N - b.f_z_N) <= 1e-6 and a.phase == b.phase and a.support_side == b.support_side
        assert np.allclose(a.zmp_m, b.zmp_m, atol=1e-9, equal_nan=True)
        assert a.fallback == b.fallback == ""
        # the current support, then the adapted next footstep (index 0 of the FMU window)
        assert np.max(np.abs(a.footsteps_m[0] - b.footsteps_m[0])) <= 1e-9
        na = dict(zip(a.footstep_indices, a.footsteps_m))[a.next_footstep_index]
        nb = b.footsteps_m[b.next_footstep_index]
        assert np.max(np.abs(na - nb)) <= 1e-9
    # the gait walked: two touchdowns replanned from where the MPC landed the feet, the CoM
    # advanced about v (t - 1 s of weight shift), the height held at the reference
    touchdowns = [k for k, (_, r) in enumerate(ref_outs) if r]
    replans = [k for k, (_, r) in enumerate(outs) if r]
    assert len(touchdowns) == 2 and replans == [k + 1 for k in touchdowns]
    assert 0.3 < got[-1, 0] < 0.7 and np.max(np.abs(got[:, 2] - cfg.planner.com_height_m)) < 1e-6
    assert windows_end.footsteps[0].start_s < 3.0 < windows_end.footsteps[1].start_s + 1.0


def test_the_planner_replans_from_the_landed_feet():
    cfg = _config("{t_s: 0.0, vx_mps: 0.3}")
    with FmuChain(cfg, kinematics=False) as chain:
        _, outs = _closed_loop(chain, cfg, 1.8)
        support = chain.plan.footsteps[:2]   # double support of the first step: both feet down
    # the second footstep landed where the MPC adapted it, not on its nominal spot: the planner
    # window now carries the landed position and the steps after it follow from there
    landed = chain.landed.xy[support[1].start_s]
    assert (support[1].x_m, support[1].y_m) == landed
    assert abs(landed[1] - 0.125) > 1e-9
    nxt = chain.plan.footsteps[2]
    assert nxt.y_m == pytest.approx(landed[1] - 0.25, abs=1e-12)


def test_the_kinematics_fmu_gives_the_core_joint_targets():
    cfg = _config("{t_s: 0.0, vx_mps: 0.3}")
    ctrl = KinematicController.from_robot(cfg.robot, cfg.swing_height_m, DELTA_S, iterations_per_tick=4)
    left, right = start_soles(ctrl, {"start_x_m": 0.0, "start_y_m": 0.0, "start_yaw_rad": 0.0})
    start = ctrl.reset(left, right, t_s=0.0)
    worst, lifted = [0.0], []
    with FmuChain(cfg) as chain:
        q0 = chain.initial_joint_targets()
        assert max(abs(q0[n] - start.joint_positions_rad[n]) for n in q0) <= 1e-12

        def compare(t, out):
            q = chain.joint_targets(t, out)
            j = out.next_footstep_index
            nxt = FootPose(*out.footsteps_m[j], chain.plan.footsteps[j].slope_rad)
            ref = ctrl.step((round(t / DELTA_S) + 1) * DELTA_S, out.com_position_m, out.com_velocity_mps,
                            chain.plan, nxt, PhaseInfo(out.phase, out.support_side, out.phase_time_left_s))
            worst[0] = max(worst[0], max(abs(q[n] - ref.joint_positions_rad[n]) for n in q))
            if not chain.kinematics_outputs["left_on_ground"]:
                lifted.append(chain.kinematics_outputs["left_sole_z_m"])
            assert chain.kinematics_outputs["com_error_m"] < 1e-3

        # 1 s of weight shift, then the left foot's swing of the first step
        _closed_loop(chain, cfg, 1.6, compare)
    assert worst[0] <= 1e-9
    assert len(lifted) > 20 and max(lifted) > 0.02


def test_fmu_call_failures_name_the_fmu_the_call_and_the_time():
    cfg = _config("{t_s: 0.0, vx_mps: 0.3}")
    with FmuChain(cfg, kinematics=False) as chain:
        with pytest.raises(CosimError, match=r"next communication point is 0\.000000 s"):
            chain.tick(0.05, ComState(np.zeros(3), np.zeros(3)))
        with pytest.raises(ConfigError, match="kinematics=True"):
            chain.joint_targets(0.0, None)
    mpc = FmuInstance("mpc", built_fmu_dir() / "mpc.fmu")
    try:
        mpc.set_values({"robot": "hrp4"})
        mpc.setup(0.0)
        mpc.enter_initialization()
        mpc.exit_initialization()
        with pytest.raises(CosimError) as info:   # the MPC steps by its sampling time only
            mpc.do_step(0.02, 0.005)
        text = str(info.value)
        assert "mpc.fmu: fmi2DoStep at t = 0.020000 s returned fmi2Discard" in text
        assert "must equal the MPC sampling time" in text
    finally:
        mpc.close()
    planner = FmuInstance("planner", built_fmu_dir() / "planner.fmu")
    try:
        planner.set_values({"robot": "hrp5"})
        planner.setup(0.0)
        planner.enter_initialization()
        with pytest.raises(CosimError, match=r"planner.fmu: fmi2ExitInitializationMode .*hrp5"):
            planner.exit_initialization()
    finally:
        planner.close()


def test_settings_no_fmu_parameter_carries_are_refused_before_loading():
    cfg = _config("{t_s: 0.0, vx_mps: 0.3}", "planner:\n  foot_distance_m: 0.2\n")
    with pytest.raises(ConfigError) as info:
        check_fmu_parameters(cfg)
    assert "planner.foot_distance_m = 0.2 (the FMU would use 0.25)" in str(info.value)
    assert "mpc.lateral_displacement_m = 0.2 (the FMU would use 0.25)" in str(info.value)
    with pytest.raises(IsmpcError):
        FmuChain(cfg, kinematics=False)
    check_fmu_parameters(_config("{t_s: 0.0, vx_mps: 0.3}", "planner:\n  T_bar_s: 0.8\n"))


def test_a_replan_is_told_from_a_window_sliding_on():
    cfg = _config("{t_s: 0.0, vx_mps: 0.3}")
    plan = InProcessChain(cfg).plan
    a, b = window(plan, 0.5, 1.8), window(plan, 1.5, 1.8)   # the support moved on one footstep
    assert not plan_changed(a, b) and not plan_changed(a, a)
    steps = list(b.footsteps)
    steps[1] = replace(steps[1], y_m=steps[1].y_m + 1e-6)      # landed off its planned spot
    assert plan_changed(a, Plan(tuple(steps)))
    later = [replace(f, start_s=f.start_s + 0.01) for f in b.footsteps[2:]]
    steps = [b.footsteps[0], replace(b.footsteps[1], single_support_s=b.footsteps[1].single_support_s + 0.01)]
    assert plan_changed(a, Plan(tuple(steps + later)))           # a step lasts longer
    stand = Plan((replace(plan.footsteps[0], single_support_s=5.0, transition_s=0.0),))
    stretched = Plan((replace(stand.footsteps[0], single_support_s=7.0),))
    assert not plan_changed(stand, stretched)                     # a final stand stretched on
