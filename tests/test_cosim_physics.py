"""The kinematics FMU beside the PyBullet plant's in-process kinematic controller, in a physics run."""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from ismpc.fmus.mpc import ComState
from ismpc.orchestrator.cosim.inprocess_chain import InProcessChain
from ismpc.orchestrator.config import resolve
from ismpc.orchestrator.cosim.fmu_chain import FmuChain
from ismpc.orchestrator.plant.adapters import make_plant
from ismpc.orchestrator.scenario.load import load_scenario

SCENARIO = Path(__file__).resolve().parent.parent / "scenarios" / "hrp4_walk_flat.yaml"


def test_the_fmu_chain_gives_the_physics_plant_the_in_process_joint_targets():
    """2 s of HRP-4 walking in PyBullet (the weight shift and the first swing): the plant
    runs on the in-process chain and its own KinematicController; FmuChain, given the same
    CoM state each tick, computes the same MPC outputs and, through kinematics.fmu, the same
    joint targets (from the same start posture on the plan's start feet)."""
    cfg = resolve(load_scenario(SCENARIO))
    delta = cfg.mpc.delta_s
    inproc = InProcessChain(cfg)
    plant = make_plant("pybullet", cfg, inproc.plan)
    worst_q, worst_com, lifted, heights = 0.0, 0.0, [], []
    try:
        with FmuChain(cfg, kinematics=True) as chain:
            start = chain.initial_joint_targets()
            assert max(abs(start[n] - q) for n, q in plant.joint_targets.items()) <= 1e-9
            pred = None
            for k in range(int(round(2.0 / delta))):
                t = round(k * delta, 9)
                ps = plant.state()
                if pred is None:   # as the runner: the measurement first, then the MPC's own model
                    com = ComState(ps.com_position_m, ps.com_velocity_mps)
                else:
                    g = cfg.plant.com_filter_gain
                    com = ComState(pred[0] + g * (ps.com_position_m - pred[0]),
                                   pred[1] + g * (ps.com_velocity_mps - pred[1]))
                a, _ = inproc.tick(t, com)
                b, _ = chain.tick(t, com)
                worst_com = max(worst_com, float(np.max(np.abs(a.com_position_m - b.com_position_m))))
                plant.step(a, inproc)
                q = chain.joint_targets(t, b)
                worst_q = max(worst_q, max(abs(q[n] - v) for n, v in plant.joint_targets.items()))
                if not chain.kinematics_outputs["left_on_ground"]:
                    lifted.append(chain.kinematics_outputs["left_sole_z_m"])
                heights.append(plant.state().com_position_m[2])
                pred = (a.com_position_m, a.com_velocity_mps)
    finally:
        plant.close()
    assert worst_com <= 1e-9 and worst_q <= 1e-9
    # the physics walked it: standing, the left foot swung clear of the ground, the CoM held
    # near its reference height (the stance 0.76 m) without a fall
    assert not plant.state().fallen
    assert len(lifted) > 30 and max(lifted) > 0.03
    assert np.max(np.abs(np.array(heights) - cfg.planner.com_height_m)) < 0.03


RUN_FLAT = SCENARIO.parent / "paper" / "run_flat.yaml"


def test_the_kinematics_fmu_applies_the_running_stabiliser_as_in_process(monkeypatch):
    """3.5 s of paper 7.2 in PyBullet (the walking step, then 1.1 s of running): the plant's
    measured CoM and centre of pressure go to kinematics.fmu through the host ports and the
    MPC's ZMP through the wiring; its joint targets (the C++ controller) equal the in-process
    Python controller's within 1e-9, whose running stabiliser moved the CoM target (so the FMU's
    did too)."""
    from ismpc.fmus.kinematics.controller import KinematicController

    monkeypatch.setattr(KinematicController, "use_native_core", False)   # its state: the offset
    cfg = resolve(load_scenario(RUN_FLAT))
    delta = cfg.mpc.delta_s
    inproc = InProcessChain(cfg)
    plant = make_plant("pybullet", cfg, inproc.plan)
    worst_q, offsets = 0.0, []
    try:
        with FmuChain(cfg, kinematics=True) as chain:
            pred = None
            for k in range(int(round(3.5 / delta))):
                t = round(k * delta, 9)
                ps = plant.state()
                com = (ComState(ps.com_position_m, ps.com_velocity_mps) if pred is None
                       else ComState(*pred))
                a, _ = inproc.tick(t, com)
                b, _ = chain.tick(t, com)
                feedback = plant._feedback(a)     # the measurement both controllers get
                plant.step(a, inproc)
                q = chain.joint_targets(t, b, feedback)
                worst_q = max(worst_q, max(abs(q[n] - v) for n, v in plant.joint_targets.items()))
                offsets.append(float(np.hypot(*plant.kin.state.com_offset_m)))
                pred = (a.com_position_m, a.com_velocity_mps)
    finally:
        plant.close()
    assert worst_q <= 1e-9
    assert max(offsets) > 1e-3 and not plant.state().fallen


def test_ismpc_run_through_the_fmus_is_the_in_process_run_to_the_bit(tmp_path):
    """3.2 s of paper 7.2 through the runner (PyBullet, the MPC on its own model), by both
    routes: the FMUs run the same cores (the native planner and MPC the C++ ones the in-process
    route calls through ismpc._native) on the same values, each tick at the
    time the runner gives it (t = round(k delta, 9), which k delta misses by its last bit at
    some k, 0.35 s the first), so the two runs' MPC outputs, joint targets and plant states are
    equal to the bit. The physics grows a difference of one rounding: through the weight shift
    and the first step it is 1e-6 m in the CoM at 1 s, and the run falls at its end. The time
    compared reaches the first running steps (from 2.4 s): flights, and on their supports the
    running stabiliser and the heading correction fed by the measured CoP and sole yaws."""
    from ismpc.orchestrator.log.mcap_log import read_log
    from ismpc.orchestrator.runner import run_scenario

    seconds, delta = 3.2, 0.01
    assert any(k * delta != round(k * delta, 9) for k in range(int(round(seconds / delta))))
    scenario = replace(load_scenario(RUN_FLAT), duration_s=seconds)
    logs = {}
    for route in ("inprocess", "fmu"):
        result = run_scenario(scenario, tmp_path / route, plant="pybullet", controllers=route)
        assert result.summary["status"] == "completed"
        logs[route] = read_log(result.run_dir / "log.mcap")
    a, b = logs["inprocess"], logs["fmu"]
    checked = {"/mpc/output": ("com_position_m", "com_velocity_mps", "zmp_m", "f_z_N", "phase_time_left_s"),
               "/kinematics/command": ("joint_targets_rad",),
               "/plant/state": ("com_position_m", "com_velocity_mps", "joint_positions_rad")}
    for topic, names in checked.items():
        assert len(a[topic]) == len(b[topic]) == 320
        for (ta, pa), (tb, pb) in zip(a[topic], b[topic]):
            assert ta == tb and all(pa[n] == pb[n] for n in names), (topic, ta)
    # the compared time holds the first step and the first running steps with their flights
    assert {p["phase"] for _, p in a["/mpc/output"]} == {"double", "single", "flight"}
