"""The estimator's C++ core (ismpc._native.estimator, fmus/native/src/estimator) and the
conversions to it: the robot model as model_data's description, the terrain map as its ground
(patches and ramps), SensorReadings as their fields, the core's estimate (a dict of fields)
back to an Estimate."""
from __future__ import annotations

from functools import partial

import numpy as np

from ismpc.fmus.common import terrain
from ismpc.fmus.estimator.model_data import model_description

_CANNOT = object()   # a terrain map the core cannot take (a Python function of its own)


def ground_in(ground_height_m):
    """The core's ground of a terrain map: None for no map, (patches, ramps) for
    partial(ismpc.fmus.common.terrain.ground_height_m, Terrain), _CANNOT for any other function."""
    if ground_height_m is None:
        return None
    g = ground_height_m
    if not (isinstance(g, partial) and g.func is terrain.ground_height_m and len(g.args) == 1
            and not g.keywords and isinstance(g.args[0], terrain.Terrain)):
        return _CANNOT
    t = g.args[0]
    return ([(p.x_m[0], p.x_m[1], p.y_m[0], p.y_m[1], p.z_m) for p in t.patches],
            [(r.x_m[0], r.x_m[1], r.y_m[0], r.y_m[1], r.z_m, r.slope_deg) for r in t.ramps])


def make_core(model, left_sole_frame: str, right_sole_frame: str, joint_names, period_s: float,
              foot_length_m: float, foot_width_m: float, force_noise_std_N: float, horizontal: str,
              ground_height_m):
    """The core's StateEstimator of the Python pinocchio.Model, or None when the terrain map is
    a function the core cannot take."""
    ground = ground_in(ground_height_m)
    if ground is _CANNOT:
        return None
    from ismpc._native import estimator as core

    joints, frames = model_description(model)
    return core.StateEstimator(joints, frames, left_sole_frame, right_sole_frame, list(joint_names), float(period_s),
                               float(foot_length_m), float(foot_width_m), float(force_noise_std_N), horizontal,
                               ground)


def readings_in(r) -> tuple:
    """The core's arguments of a SensorReadings (the fields the estimator reads)."""
    return (float(r.t_s), np.asarray(r.joint_positions_rad, dtype=float),
            np.asarray(r.imu_orientation_quat_xyzw, dtype=float), np.asarray(r.left_force_N, dtype=float),
            np.asarray(r.right_force_N, dtype=float), np.asarray(r.left_cop_m, dtype=float),
            np.asarray(r.right_cop_m, dtype=float))
