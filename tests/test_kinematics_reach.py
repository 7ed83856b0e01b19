"""The kinematic controller on the paper's ramp plan, fed the MPC's own trajectory (the model plant,
no physics): within HRP-4's joint range it must still meet its sole targets."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ismpc.fmus.kinematics import controller as controller_module
from ismpc.fmus.kinematics.controller import KinematicController, PhaseInfo
from ismpc.fmus.mpc import ComState
from ismpc.orchestrator.cosim.inprocess_chain import InProcessChain
from ismpc.orchestrator.config import resolve
from ismpc.orchestrator.plant.adapters import adapted_next_footstep, initial_feet, make_plant
from ismpc.orchestrator.scenario.load import load_scenario

RUN_RAMPS = Path(__file__).resolve().parents[1] / "scenarios" / "paper" / "run_ramps.yaml"


def _worst_sole_error_m(until_s: float) -> tuple[float, float]:
    """(largest sole position error of the IK, its time) along run_ramps' MPC trajectory."""
    cfg = resolve(load_scenario(RUN_RAMPS), False)
    chain = InProcessChain(cfg)
    plant = make_plant("model", cfg, chain.plan)
    kin = KinematicController.from_robot(cfg.robot, cfg.swing_height_m, cfg.mpc.delta_s,
                                         terrain=cfg.scenario.terrain)
    f0 = chain.plan.footsteps[0]
    feet = initial_feet(chain.plan, cfg.planner.foot_distance_m)
    kin.reset(left_sole=feet["left"], right_sole=feet["right"],
              com_position_m=np.array([f0.x_m, f0.y_m, f0.z_m + f0.com_height_m]))
    worst = (0.0, 0.0)
    for k in range(int(round(until_s / cfg.mpc.delta_s))):
        t = round(k * cfg.mpc.delta_s, 9)
        state = plant.state()
        out, _ = chain.tick(t, ComState(state.com_position_m, state.com_velocity_mps))
        plant.step(out, chain)
        side = out.support_side if out.support_side in ("left", "right", "both") else "both"
        result = kin.step(round(t + cfg.mpc.delta_s, 9), out.com_position_m, out.com_velocity_mps, chain.plan,
                          adapted_next_footstep(out, chain.plan), PhaseInfo(out.phase, side, out.phase_time_left_s))
        error = max(result.errors.left_sole_m, result.errors.right_sole_m)
        worst = max(worst, (error, t))
    return worst


@pytest.mark.usefixtures("python_kinematics")     # RUNNING_SWING_TOE_DOWN_RAD changed: the Python twin
def test_the_rear_foot_of_a_running_swing_stays_within_reach_on_the_ramps(monkeypatch):
    # the ramps lie under the running steps of 6.4-8.8 s; the plan's own CoM, no physics
    error_m, t_s = _worst_sole_error_m(9.0)
    assert error_m < 0.015, (error_m, t_s)                    # 1.0 cm at 6.80 s measured
    # held flat or at the ramp's tilt behind the body, the rear foot is out of the ankle's range
    monkeypatch.setattr(controller_module, "RUNNING_SWING_TOE_DOWN_RAD", 0.0)
    error_m, t_s = _worst_sole_error_m(9.0)
    assert error_m > 0.02 and 6.4 < t_s < 8.8, (error_m, t_s)    # 2.7 cm at 6.85 s measured
