"""The CoM state the MPC starts each tick from, on a plant that measures it.

The MPC integrates its own VH-IP model (its prediction of the tick before) and is pulled toward
the measurement by the plant's com_filter_gain (0 by default: open loop). In a flight the
measurement is clean: no sole touches the ground, so the CoM is ballistic whatever the joints
do, and its height and vertical velocity decide when the robot lands. flight_com_z_gain pulls
the MPC's vertical state (z, vz) toward the measured one on such ticks, so that the MPC plans
the next stance, and the kinematic controller places the landing foot, from the flight the
robot really takes. A tick with a sole contact (an early touchdown, a scuff) is not ballistic
and is left out.

On the single support of a running step (a flight follows it) running_stance_vz_gain pulls the
MPC's vertical velocity alone toward the measured one: the MPC then plans the rest of the
stance and the take-off from the vertical velocity the robot really has. Positions are left
to the MPC there (the joint servos sag under load, a constant offset the MPC would chase).

flight_com_vx_gain and flight_com_vy_gain pull the MPC's horizontal velocity toward the measured
one on the same clean flight ticks: no force but gravity acts on the robot then, so its horizontal velocity
is constant and measured exactly, and an external push that changed it (one that comes in a
flight, which no stance leg absorbs) reaches the MPC, which can then adapt the next footsteps.
Horizontal positions stay the MPC's: the IK's world follows the stance feet (the heading
correction), not the world frame.

While no running step is within a preview horizon of the tick, before or after it
(walking_com_velocity_gain, 0.3 by default), the MPC's horizontal velocity is pulled toward the
estimated one on every tick, by the part of the error beyond walking_velocity_band_mps (0.05
m/s, the estimate's noise: 0.04 m/s rms with plant.sensor_noise, which fed back whole made the
walks fall at 3.7 s): a push, a slip, a stance foot tipping reach the MPC, which replans the
CoM and the footsteps from that state; an undisturbed walk stays inside the band, open loop. The estimator's
disturbance state (com_filter.py) tracks what no force sensor measures, so a push's velocity
change is seen within about 0.05 m/s. Positions stay the MPC's (the servos' sag, a constant
offset the MPC would chase), and so does everything while running, where the estimate is noisier
(a flight's impacts) and the flight and stance feedbacks above act, and in the first walking steps
after a run (with the feedback there run_flat's stop fell: the robot braked harder than the model,
the MPC saw it, found no feasible footsteps before the final stance and its fallback drove the CoM
forward). Measured on HRP-4 in
PyBullet (docs/physics.md): the walks with (0, 60, 0), (0, 100, 0) and (80, 0, 0) N pushes pass
with it and fall open loop.

On the PyBullet plant "measured" is the state estimator's (controller_measurement): the CoM from
the leg kinematics and a Kalman filter over the sensors, not the ground truth.
"""
from __future__ import annotations

import numpy as np

from ismpc.fmus.mpc import ComState
from ismpc.orchestrator.config import PlantConfig


def mpc_com_state(predicted: tuple[np.ndarray, np.ndarray], measured, plant: PlantConfig,
                  in_flight: bool, running_stance: bool = False, walking: bool = False) -> ComState:
    """MPC state at the tick from its prediction (position m, velocity m/s) and the plant's
    measurement (com_position_m, com_velocity_mps, sole_contact); in_flight: the MPC's phase of
    the tick before was a flight; running_stance: it was the single support of a running step;
    walking: no running step is within a preview horizon of the tick (WalkingTicks)."""
    p_pred, v_pred = (np.asarray(a, dtype=float) for a in predicted)
    p_meas, v_meas = np.asarray(measured.com_position_m, float), np.asarray(measured.com_velocity_mps, float)
    g = np.full(3, plant.com_filter_gain)
    gv = g.copy()
    clean_flight = in_flight and not measured.sole_contact
    if clean_flight:
        gv[:2] = np.maximum(gv[:2], (plant.flight_com_vx_gain, plant.flight_com_vy_gain))
    elif walking and plant.walking_com_velocity_gain > 0.0:
        gv[:2] = np.maximum(gv[:2], plant.walking_com_velocity_gain)
    if clean_flight and plant.flight_com_z_gain > 0.0:
        g[2] = gv[2] = max(g[2], plant.flight_com_z_gain)
    elif running_stance and plant.running_stance_vz_gain > 0.0:
        gv[2] = max(gv[2], plant.running_stance_vz_gain)
    dv = v_meas - v_pred
    if walking and plant.walking_com_velocity_gain > 0.0 and not clean_flight:
        # the walking feedback acts on what exceeds the estimate's noise band
        band = plant.walking_velocity_band_mps
        dv[:2] = np.sign(dv[:2]) * np.maximum(np.abs(dv[:2]) - band, 0.0)
    return ComState(p_pred + g * (p_meas - p_pred), v_pred + gv * dv)


def controller_measurement(plant, plant_state):
    """What the controllers read of the plant for mpc_com_state: a PyBullet plant's state estimate
    (its sensors through the state estimator, ismpc.fmus.estimator), never its ground truth; a plant without an
    estimator (the point-mass model) is its state."""
    estimate = getattr(plant, "estimate", None)
    return plant_state if estimate is None else estimate


class WalkingTicks:
    """Whether a tick is walking for walking_com_velocity_gain: no running step within horizon_s of
    it, before or after. The plan may be a window that starts at the current support (mpc.fmu's),
    so the end of the last running step seen within the look-ahead is remembered."""

    def __init__(self, horizon_s: float) -> None:
        self.horizon_s = float(horizon_s)
        self.last_run_end_s = -np.inf

    def walking(self, plan, t_s: float) -> bool:
        for f in plan.footsteps:
            if f.mode == "run" and f.start_s <= t_s + self.horizon_s:
                self.last_run_end_s = max(self.last_run_end_s, f.end_s)
        return t_s - self.last_run_end_s > self.horizon_s


def is_running_stance(out, plan) -> bool:
    """out (an MpcOutput) is a single support on a footstep of plan left by a flight."""
    i = int(out.next_footstep_index) - 1
    return out.phase == "single" and 0 <= i < len(plan.footsteps) and plan.footsteps[i].mode == "run"
