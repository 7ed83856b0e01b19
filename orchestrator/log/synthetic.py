"""A synthetic run with known signals, for testing the log, the plots and Foxglove layouts.

Steps of STEP_S = 0.5 s alternate left and right, 0.25 m apart along x, the
last ones running (flight instead of double support). The CoM follows closed
form sinusoids (see `com_state`), the MPC's f_z is m (g + z''), zero in flight,
and each footstep "lands" LANDING_OFFSET_M further along x than first planned,
so the plan windows show how a step's final position replaces its plan.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Iterator

from ismpc.orchestrator.log.mcap_log import McapLog

STEP_S = 0.5
SINGLE_S = 0.4
STEP_LENGTH_M = 0.25
FOOT_Y_M = 0.1
LANDING_OFFSET_M = 0.01
MASS_KG = 38.0
GRAVITY_MPS2 = 9.81
RUN_FROM_STEP = 4      # steps from this index on run
PUSH_T_S = 1.0
PLANT_OFFSET_M = 0.002  # the plant's CoM lags the MPC's by this in x


def com_state(t_s: float) -> tuple[list[float], list[float], list[float]]:
    """Closed-form CoM position (m), velocity (m/s), acceleration (m/s^2) at t_s."""
    w = 2.0 * math.pi / STEP_S
    position = [0.5 * t_s, 0.05 * math.sin(w * t_s / 2), 0.75 + 0.01 * math.sin(w * t_s)]
    velocity = [0.5, 0.05 * (w / 2) * math.cos(w * t_s / 2), 0.01 * w * math.cos(w * t_s)]
    acceleration = [0.0, -0.05 * (w / 2) ** 2 * math.sin(w * t_s / 2), -0.01 * w ** 2 * math.sin(w * t_s)]
    return position, velocity, acceleration


def footstep(j: int, landed: bool) -> dict:
    """Footstep j as a /planner/plan item; landed adds the landing offset to x."""
    return {
        "x_m": STEP_LENGTH_M * j + (LANDING_OFFSET_M if landed else 0.0),
        "y_m": FOOT_Y_M if j % 2 == 0 else -FOOT_Y_M,
        "z_m": 0.0,
        "yaw_rad": 0.05 * j,
        "start_s": STEP_S * j,
        "single_support_s": SINGLE_S,
        "transition_s": STEP_S - SINGLE_S,
        "mode": "run" if j >= RUN_FROM_STEP else "walk",
        "com_height_m": 0.75,
        "side": "left" if j % 2 == 0 else "right",
    }


def commanded_vx_mps(t_s: float) -> float:
    return 0.5 if t_s < 1.5 else 0.8


def phase_at(t_s: float) -> tuple[int, str]:
    """(current step index, phase) at t_s."""
    j = int(math.floor(t_s / STEP_S + 1e-9))
    if t_s - j * STEP_S < SINGLE_S - 1e-9:
        return j, "single"
    return j, "flight" if j >= RUN_FROM_STEP else "double"


def tick_messages(k: int, delta_s: float) -> list[tuple[str, float, dict]]:
    """The messages of tick k (t_s = k delta_s) on the five per-tick topics."""
    t_s = k * delta_s
    j, phase = phase_at(t_s)
    position, velocity, acceleration = com_state(t_s)
    support = footstep(j, landed=True)
    side = None if phase == "flight" else support["side"]
    f_z_N = 0.0 if phase == "flight" else MASS_KG * (GRAVITY_MPS2 + acceleration[2])
    zmp = [support["x_m"], support["y_m"], 0.0]
    next_step = footstep(j + 1, landed=False)
    phase_end_s = j * STEP_S + (SINGLE_S if phase == "single" else STEP_S)
    left_N = f_z_N if side == "left" else (f_z_N / 2 if phase == "double" else 0.0)
    right_N = f_z_N - left_N if phase != "flight" else 0.0
    messages = [
        ("/mpc/output", t_s, {
            "com_position_m": position, "com_velocity_mps": velocity, "com_acceleration_mps2": acceleration,
            "zmp_m": zmp, "f_z_N": f_z_N, "lambda_1ps2": f_z_N / (MASS_KG * position[2]),
            "com_height_ref_m": 0.75, "phase": phase, "support_side": side,
            "phase_time_left_s": phase_end_s - t_s,
            "next_footstep_m": [next_step["x_m"], next_step["y_m"], next_step["z_m"]],
            "next_footstep_yaw_rad": next_step["yaw_rad"], "qp_z_status": "solved",
            "qp_xy_status": "solved", "fallback": False, "tick_ms": 0.3}),
        ("/planner/plan", t_s, {
            "footsteps": [footstep(j, landed=True)] + [footstep(i, landed=False) for i in range(j + 1, j + 4)],
            "commanded_vx_mps": commanded_vx_mps(t_s), "commanded_vy_mps": 0.0,
            "commanded_yaw_rate_radps": 0.0}),
        ("/plant/state", t_s, {
            "com_position_m": [position[0] - PLANT_OFFSET_M, position[1], position[2]],
            "com_velocity_mps": velocity, "base_position_m": [position[0], position[1], position[2] + 0.1],
            "base_orientation_quat_xyzw": [0.0, 0.0, 0.0, 1.0], "left_force_N": left_N, "right_force_N": right_N,
            "zmp_measured_m": None if phase == "flight" else zmp,
            "joint_positions_rad": {"L_KNEE_P": 0.3, "R_KNEE_P": 0.3}}),
        ("/kinematics/command", t_s, {
            "joint_targets_rad": {"L_KNEE_P": 0.3, "R_KNEE_P": 0.3}, "com_error_m": 1e-5, "foot_error_m": 2e-5}),
    ]
    if k > 0 and phase_at((k - 1) * delta_s)[1] != phase:
        messages.append(("/events", t_s, {"kind": "phase_change", "detail": f"{phase} on step {j}",
                                          "data": {"step": j, "phase": phase}}))
    if abs(t_s - PUSH_T_S) < delta_s / 2:
        messages.append(("/events", t_s, {"kind": "push", "detail": "push (50, 75, 0) N for 0.1 s",
                                          "data": {"force_N": [50.0, 75.0, 0.0], "duration_s": 0.1}}))
    return messages


def run_info(foot_length_m: float = 0.22, foot_width_m: float = 0.12) -> dict:
    return {"name": "synthetic", "robot": "hrp4", "foot_length_m": foot_length_m,
            "foot_width_m": foot_width_m, "delta_s": 0.01, "plant": "synthetic"}


def synthetic_messages(duration_s: float = 3.0, delta_s: float = 0.01,
                       info: dict | None = None) -> Iterator[tuple[str, float, dict]]:
    """(topic, t_s, payload) of a whole synthetic run, /run/info first (unless info is {})."""
    info = run_info() if info is None else info
    if info:
        yield "/run/info", 0.0, info
    for k in range(int(round(duration_s / delta_s)) + 1):
        yield from tick_messages(k, delta_s)


def write_synthetic_log(path: str | Path, duration_s: float = 3.0, delta_s: float = 0.01,
                        info: dict | None = None, skip_topics: tuple[str, ...] = ()) -> int:
    """Write a synthetic run to `path`; returns the number of messages."""
    with McapLog(path) as log:
        for topic, t_s, payload in synthetic_messages(duration_s, delta_s, info):
            if topic not in skip_topics:
                log.write(topic, t_s, payload)
        return log.message_count
