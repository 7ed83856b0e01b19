"""The CoM state the MPC starts each tick from, on a plant that measures it.

The MPC integrates its own VH-IP model (its prediction of the tick before) and is pulled toward
the measurement by the plant's com_filter_gain (0 by default: open loop). In a flight the
measurement is clean: no sole touches the ground, so the CoM is ballistic whatever the joints
do, and its height and vertical velocity decide when the robot lands. flight_com_z_gain pulls
the MPC's vertical state (z, vz) toward the measured one on such ticks, so that the MPC plans
the next stance, and the kinematic controller places the landing foot, from the flight the
robot really takes. A tick with a sole contact (an early touchdown, a scuff) is not ballistic
and is left out.
"""
from __future__ import annotations

import numpy as np

from ..fmus.mpc import ComState
from .config import PlantConfig


def mpc_com_state(predicted: tuple[np.ndarray, np.ndarray], measured, plant: PlantConfig,
                  in_flight: bool) -> ComState:
    """MPC state at the tick from its prediction (position m, velocity m/s) and the plant's
    measurement (com_position_m, com_velocity_mps, sole_contact); in_flight: the MPC's phase of
    the tick before was a flight."""
    p_pred, v_pred = (np.asarray(a, dtype=float) for a in predicted)
    p_meas, v_meas = np.asarray(measured.com_position_m, float), np.asarray(measured.com_velocity_mps, float)
    g = np.full(3, plant.com_filter_gain)
    if in_flight and not measured.sole_contact and plant.flight_com_z_gain > 0.0:
        g[2] = max(g[2], plant.flight_com_z_gain)
    return ComState(p_pred + g * (p_meas - p_pred), v_pred + g * (v_meas - v_pred))
