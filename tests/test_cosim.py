"""The controller chain through its FMUs (FMPy) against the cores in-process, on the point mass."""
from __future__ import annotations

from dataclasses import fields, replace
from pathlib import Path

import numpy as np
import pytest

from ismpc.fmus.fmi import mpc_io as fmi_mpc_io, planner_io as fmi_planner_io
from ismpc.fmus.common.errors import ConfigError, IsmpcError
from ismpc.fmus.common.plan import Plan
from ismpc.fmus.fmi.kinematics_io import make_controller, start_com, start_soles
from ismpc.fmus.fmi.plan_codec import N_PLAN
from ismpc.fmus.kinematics import KinematicController, PhaseInfo
from ismpc.fmus.kinematics.swing import FootPose
from ismpc.fmus.mpc import ComState, VhipPlant
from ismpc.fmus.mpc.params import MpcParams
from ismpc.fmus.planner import PlannerParams, window
from ismpc.orchestrator.cosim.inprocess_chain import InProcessChain
from ismpc.orchestrator.config import resolve
from ismpc.orchestrator.cosim.fmu_chain import CosimError, FmuChain, built_fmu_dir
from ismpc.orchestrator.cosim.params import check_fmu_parameters, kinematics_parameters
from ismpc.orchestrator.cosim.plan import plan_changed
from ismpc.orchestrator.cosim.slave import FmuInstance
from ismpc.orchestrator.plant.adapters import initial_feet
from ismpc.orchestrator.scenario.load import load_scenario, parse_scenario

DELTA_S = 0.01
SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"
SCENARIO_FILES = sorted(SCENARIOS.glob("*.yaml")) + sorted((SCENARIOS / "paper").glob("*.yaml"))
ALL_SCENARIO_FILES = SCENARIO_FILES + sorted((SCENARIOS / "general").glob("*.yaml"))
# seconds compared per file: the first 4 s, or past what happens later (a push at 5.0 s, a
# command change at 4.0 s, the OP3 walking under its overhang and on past it)
SECONDS = {"hrp4_push_walk": 5.3, "run_ramps": 4.5, "op3_experiment": 10.0}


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
    worst, lifted = [0.0], []
    with FmuChain(cfg) as chain:
        # the core built and reset from the same parameters: on the plan's start feet,
        # +/- foot_distance / 2 = 0.125 m, CoM at the reference height over them
        params = kinematics_parameters(cfg, chain.plan)
        ctrl = make_controller(params)
        left, right = start_soles(ctrl, params)
        assert (left.y_m, right.y_m) == (0.125, -0.125)
        start = ctrl.reset(left, right, com_position_m=start_com(params), t_s=0.0)
        q0 = chain.initial_joint_targets()
        assert max(abs(q0[n] - start.joint_positions_rad[n]) for n in q0) <= 1e-12
        assert chain.kinematics_outputs["left_sole_y_m"] == 0.125
        assert chain.kinematics_outputs["com_error_m"] < 1e-6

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


RUN_THEN_STOP = """name: run_stop
robot: hrp4
duration_s: 4.0
com_height_m: 0.70
footsteps:
  - {x_m: 0.15, y_m:  0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk}
  - {x_m: 0.45, y_m: -0.09, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 0.75, y_m:  0.09, single_support_s: 0.3, transition_s: 0.15, mode: run}
  - {x_m: 1.05, y_m: -0.09, single_support_s: 0.4, transition_s: 0.2, mode: walk}
  - {x_m: 1.25, y_m:  0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk}
planner: {foot_distance_m: 0.18}
mpc: {lateral_displacement_m: 0.18}
"""


def test_the_kinematics_fmu_keeps_running_through_the_stop_after_a_run():
    """Paper 7.2's stop, short (a walking step, two running steps, two walking steps) on the
    point mass: kinematics.fmu sees the planner's window, which from the first walking step
    after the run (3.3 s) holds no running footstep; the in-process controller of the physics
    plant sees the whole plan. Both run that stop as the end of a run (trunk upright, the arm
    swing's shoulders, the running stabiliser): the same joint targets."""
    cfg = resolve(parse_scenario(RUN_THEN_STOP))
    inproc = InProcessChain(cfg)
    f0 = inproc.plan.footsteps[0]
    ctrl = KinematicController.from_robot(cfg.robot, cfg.swing_height_m, DELTA_S, terrain=cfg.scenario.terrain)
    feet = initial_feet(inproc.plan, cfg.planner.foot_distance_m)
    ctrl.reset(feet["left"], feet["right"], com_position_m=np.array([f0.x_m, f0.y_m, f0.z_m + f0.com_height_m]))
    plant = VhipPlant(np.array([f0.x_m, f0.y_m, f0.z_m + f0.com_height_m]), np.zeros(3), cfg.mpc.mass_kg)
    worst, after_run = 0.0, 0
    with FmuChain(cfg) as chain:
        for k in range(int(round(4.0 / DELTA_S))):
            t = round(k * DELTA_S, 9)
            a, _ = inproc.tick(t, plant.state())
            b, _ = chain.tick(t, plant.state())
            j = a.next_footstep_index
            row = {int(i): r for i, r in zip(a.footstep_indices, a.footsteps_m)}.get(j)
            nxt = None if row is None else FootPose(*row, inproc.plan.footsteps[j].slope_rad)
            ref = ctrl.step(round(t + DELTA_S, 9), a.com_position_m, a.com_velocity_mps, inproc.plan, nxt,
                            PhaseInfo(a.phase, a.support_side if a.support_side != "none" else "both",
                                      a.phase_time_left_s))
            q = chain.joint_targets(t, b)
            worst = max(worst, max(abs(q[n] - ref.joint_positions_rad[n]) for n in q))
            after_run += all(f.mode == "walk" for f in chain.plan.footsteps)
            plant.apply(a)
    assert after_run > 50 and not plant.fell(a)
    assert worst <= 1e-9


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
        assert "mpc.fmu: fmi2DoStep at t = 0.020000 s returned fmi2Error" in text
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


def test_every_planner_and_mpc_setting_is_an_fmu_parameter(monkeypatch):
    assert {f.name for f in fields(PlannerParams)} == {n for n, *_ in fmi_planner_io.SETTINGS}
    assert {f.name for f in fields(MpcParams)} == {n for n, *_ in fmi_mpc_io.SETTINGS} | {"footstep_adaptation"}
    cfg = _config("{t_s: 0.0, vx_mps: 0.3}", "planner:\n  foot_distance_m: 0.2\n")
    cfg = replace(cfg, planner=cfg.planner.with_overrides({"overhang_margin_steps": 0, "first_support_side": "left"}),
                  mpc=cfg.mpc.with_overrides({"kin_sigma": 0.4, "max_footsteps": 3, "solver": "proxqp"}))
    check_fmu_parameters(cfg)
    # a setting without its parameter is refused, naming it, before anything is loaded
    settings = tuple(x for x in fmi_planner_io.SETTINGS if x[0] != "foot_distance_m")
    monkeypatch.setattr(fmi_planner_io, "SETTINGS", settings)
    with pytest.raises(ConfigError) as info:
        check_fmu_parameters(cfg)
    assert "planner.foot_distance_m = 0.2 (the FMU would use 0.25)" in str(info.value)
    with pytest.raises(IsmpcError):
        FmuChain(cfg, kinematics=False)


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


def _spy_plans(chain: InProcessChain) -> list[Plan]:
    """The plans InProcessChain's MPC ticks on, one per tick."""
    plans, step = [], chain.mpc.step

    def spy(t_s, com, plan, swing_foot_xy=None):
        plans.append(plan)
        return step(t_s, com, plan, swing_foot_xy)

    chain.mpc.step = spy
    return plans


def _run(chain, cfg, seconds: float):
    """Closed loop on the VH-IP point mass with the scenario's pushes (velocity impulses at the
    tick, as the runner's model plant): CoM after each tick, (output, replanned, plan)."""
    f0 = chain.plan.footsteps[0]
    plant = VhipPlant(np.array([f0.x_m, f0.y_m, f0.z_m + f0.com_height_m]), np.zeros(3), cfg.mpc.mass_kg)
    pushes = sorted(cfg.scenario.pushes, key=lambda p: p.t_s)
    coms, rows = [], []
    for k in range(int(round(seconds / cfg.mpc.delta_s))):
        t = round(k * cfg.mpc.delta_s, 9)
        while pushes and pushes[0].t_s <= t + 1e-9:
            push = pushes.pop(0)
            plant.push(np.asarray(push.force_N, float), push.duration_s)
        out, replanned = chain.tick(t, plant.state())
        plant.apply(out)
        coms.append(plant.position_m.copy())
        rows.append((out, replanned, chain.plan))
    return np.array(coms), rows


def _footstep_difference(a, b) -> float:
    """Largest difference of the numbers of two footsteps; AssertionError if anything else differs."""
    assert (a.side, a.mode, a.region is None) == (b.side, b.mode, b.region is None)
    numbers = [(getattr(a, f), getattr(b, f)) for f in ("x_m", "y_m", "z_m", "yaw_rad", "start_s",
               "single_support_s", "transition_s", "com_height_m", "slope_rad")]
    if a.region is not None:
        numbers += [(getattr(a.region, f.name), getattr(b.region, f.name)) for f in fields(a.region)]
    return max(abs(x - y) for x, y in numbers)


@pytest.mark.parametrize("path", SCENARIO_FILES, ids=lambda p: p.stem)
def test_every_scenario_file_runs_alike_through_the_fmus(path):
    """FmuChain == InProcessChain on the point mass: CoM, MPC outputs and the plan window the
    MPC ticks on, tick by tick, over the first seconds of every scenario file."""
    cfg = resolve(load_scenario(path))
    seconds = SECONDS.get(path.stem, 4.0)
    inproc = InProcessChain(cfg)
    plans = _spy_plans(inproc)
    ref, ref_rows = _run(inproc, cfg, seconds)
    with FmuChain(cfg, kinematics=False) as chain:
        got, rows = _run(chain, cfg, seconds)
        fallbacks = chain.mpc.state.fallbacks
    assert np.max(np.abs(got - ref)) <= 1e-9
    assert fallbacks == inproc.mpc.state.fallbacks
    horizon_s = cfg.mpc.preview_horizon_s + cfg.mpc.delta_s
    worst = 0.0
    for k, ((a, _, _), (b, _, window_b), plan_a) in enumerate(zip(ref_rows, rows, plans)):
        t = a.t_s
        # the steps the MPC previews (the footstep after them, which the preview does not
        # reach, may be missing in-process, or carry the CoM height of an older plan: cosim.py)
        window_a = [f for f in window(plan_a, t, horizon_s).footsteps if f.start_s <= t + horizon_s]
        window_fmu = [f for f in window_b.footsteps if f.start_s <= t + horizon_s]
        assert len(window_a) == len(window_fmu) and len(window_b.footsteps) <= N_PLAN, t
        worst = max([worst] + [_footstep_difference(fa, fb) for fa, fb in zip(window_a, window_fmu)])
        assert (a.phase, a.support_side, a.fallback) == (b.phase, b.support_side, b.fallback), t
        assert abs(a.f_z_N - b.f_z_N) <= 1e-6 and abs(a.com_height_ref_m - b.com_height_ref_m) <= 1e-9
        assert np.allclose(a.zmp_m, b.zmp_m, atol=1e-9, equal_nan=True)
        # the adapted footsteps, matched by their start times
        start_a = {plan_a.footsteps[int(i)].start_s: r for i, r in zip(a.footstep_indices, a.footsteps_m)
                   if i < len(plan_a.footsteps)}
        start_b = {window_b.footsteps[int(i)].start_s: r for i, r in zip(b.footstep_indices, b.footsteps_m)}
        for s_b, r_b in start_b.items():
            if s_b in start_a:
                worst = max(worst, float(np.max(np.abs(start_a[s_b] - r_b))))
        assert plan_a.footsteps[a.next_footstep_index].start_s == window_b.footsteps[b.next_footstep_index].start_s
    assert worst <= 1e-9
    # the chains replanned alike: touchdowns one tick later through the FMUs, command changes
    # at their tick
    replans = [k for k, (_, r, _) in enumerate(ref_rows) if r]
    assert len(replans) == sum(r for _, r, _ in rows) == inproc.planner.replans
    if cfg.scenario.command is not None:
        assert len(replans) >= 2


@pytest.mark.parametrize("path", ALL_SCENARIO_FILES, ids=lambda p: p.stem)
def test_every_scenario_file_runs_alike_on_the_native_and_the_python_mpc(path, monkeypatch):
    """The C++ MPC (what runs) against the Python implementation it was ported from, on the point
    mass over the first seconds of every scenario file: the CoM to 1e-9 m, the ZMP, f_z and
    the phases tick by tick, the same fallbacks."""
    from ismpc.fmus.mpc import controller

    cfg = resolve(load_scenario(path))
    seconds = SECONDS.get(path.stem, 4.0)
    native = InProcessChain(cfg)
    assert native.mpc._native is not None
    got, rows = _run(native, cfg, seconds)
    monkeypatch.setattr(controller.IsMpc, "use_native_core", False)
    python = InProcessChain(cfg)
    assert python.mpc._native is None
    ref, ref_rows = _run(python, cfg, seconds)
    assert np.max(np.abs(got - ref)) <= 1e-9
    assert native.mpc.state.fallbacks == python.mpc.state.fallbacks
    for (a, _, _), (b, _, _) in zip(ref_rows, rows):
        assert (a.phase, a.support_side, a.fallback) == (b.phase, b.support_side, b.fallback), a.t_s
        assert abs(a.f_z_N - b.f_z_N) <= 1e-6 and np.allclose(a.zmp_m, b.zmp_m, atol=1e-9, equal_nan=True)
        assert np.max(np.abs(a.footsteps_m - b.footsteps_m)) <= 1e-9


def test_the_in_process_planner_knows_only_the_commands_received():
    """Before a command changes the plan is the one of the earlier command; at the change the
    plan is replanned, before the MPC tick, from the feet on the ground."""
    straight = _config("{t_s: 0.0, vx_mps: 0.3}")
    turning = _config("{t_s: 0.0, vx_mps: 0.3}\n  - {t_s: 2.0, vx_mps: 0.3, yaw_rate_radps: 0.2}")
    a, b = InProcessChain(straight), InProcessChain(turning)
    plans_a, plans_b = _spy_plans(a), _spy_plans(b)
    _, rows_a = _run(a, straight, 2.5)
    _, rows_b = _run(b, turning, 2.5)
    change = 200
    assert all(pa == pb for pa, pb in zip(plans_a[:change], plans_b[:change]))
    assert rows_b[change][1] and not rows_a[change][1]     # replanned at the change
    before, after = plans_b[change - 1], plans_b[change]
    kept = [f for f in after.footsteps if f.start_s <= 2.0]
    assert kept == [f for f in before.footsteps if f.start_s <= 2.0]   # the feet on the ground stay
    # the steps after it turn by yaw_rate T each, T = 0.94 s (the stride of a step that
    # started before the change keeps its heading)
    later = [f for f in after.footsteps if f.start_s > 2.0]
    yaw_steps = np.diff([f.yaw_rad for f in later[:4]])
    assert np.allclose(yaw_steps, 0.2 * 0.94, atol=1e-9)
