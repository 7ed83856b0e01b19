"""The state estimator's C++ core against its Python implementation on recorded sensor readings:
the readings of short in-process runs on PyBullet (walking with noisy sensors, running with
flights, on stairs with a terrain map) replayed through both give the same Estimates."""
from __future__ import annotations

import time
from dataclasses import fields
from functools import partial
from pathlib import Path

import numpy as np
import pytest

from ismpc.fmus.common.terrain import Patch, Ramp, Terrain, ground_height_m
from ismpc.fmus.estimator import StateEstimator
from ismpc.orchestrator.plant import adapters

ROOT = Path(__file__).resolve().parents[1]
# (scenario file, overrides): what each run exercises
RUNS = {
    "walk_noisy": ("hrp4_walk_flat.yaml", ["duration_s=2", "plant.sensor_noise=true"]),
    "run_flights": ("paper/run_flat.yaml", ["duration_s=3.4"]),
    "stairs": ("hrp4_stairs.yaml", ["duration_s=5"]),
    "op3_walk": ("op3_walk.yaml", ["duration_s=1.5"]),
}


class _Recorder:
    """The physics plant's estimator, keeping the readings it is given."""

    def __init__(self, inner: StateEstimator) -> None:
        self.inner, self.base, self.readings = inner, None, []
        self.period_s = inner.period_s

    def reset(self, readings, base_position_m):
        self.base, self.readings = np.array(base_position_m, dtype=float), [readings]
        return self.inner.reset(readings, base_position_m)

    def update(self, readings):
        self.readings.append(readings)
        return self.inner.update(readings)


@pytest.fixture(scope="module")
def recordings(tmp_path_factory):
    """{run: (cfg, start base, readings)}, from in-process runs on PyBullet."""
    from ismpc.orchestrator.runner import run_scenario
    from ismpc.orchestrator.scenario.load import load_scenario

    out = {}
    for name, (path, overrides) in RUNS.items():
        made = []

        def record(cfg, made=made):
            made.append((cfg, _Recorder(original(cfg))))
            return made[-1][1]

        original = adapters.state_estimator
        adapters.state_estimator = record
        try:
            run_scenario(load_scenario(ROOT / "scenarios" / path, overrides), tmp_path_factory.mktemp(name),
                         plant="pybullet")
        finally:
            adapters.state_estimator = original
        cfg, recorder = made[-1]
        out[name] = (cfg, recorder.base, recorder.readings)
    return out


def _replay(cfg, base, readings, native: bool, horizontal=None, terrain=None):
    """The Estimates of the readings and the mean time of an update (ms), by the estimator of the
    run (adapters.state_estimator) or of another horizontal model or terrain."""
    robot = cfg.robot
    saved = StateEstimator.use_native_core
    StateEstimator.use_native_core = native
    try:
        estimator = StateEstimator(robot.urdf_path, robot.left_sole_frame, robot.right_sole_frame,
                                   robot.joint_names, cfg.mpc.delta_s, robot.foot_length_m, robot.foot_width_m,
                                   adapters.estimator_force_noise_std_N(cfg), horizontal,
                                   partial(ground_height_m, cfg.scenario.terrain if terrain is None else terrain))
    finally:
        StateEstimator.use_native_core = saved
    assert (estimator._native is not None) == native
    estimates = [estimator.reset(readings[0], base)]
    t0 = time.perf_counter()
    estimates += [estimator.update(r) for r in readings[1:]]
    return estimates, (time.perf_counter() - t0) * 1e3 / max(len(readings) - 1, 1)


def _difference(a, b) -> float:
    """The largest difference of two Estimates' numbers (NaN only where the other is NaN);
    AssertionError where a flag or the stance differs."""
    worst = 0.0
    for f in fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, bool) or f.name == "stance":
            assert x == y, f.name
            continue
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        np.testing.assert_array_equal(np.isnan(x), np.isnan(y), err_msg=f.name)
        if np.any(~np.isnan(x)):
            worst = max(worst, float(np.max(np.abs(x[~np.isnan(x)] - y[~np.isnan(y)]))))
    return worst


@pytest.mark.parametrize("run", list(RUNS))
def test_the_native_estimator_gives_the_python_estimates_to_1e_9(recordings, run):
    cfg, base, readings = recordings[run]
    python, python_ms = _replay(cfg, base, readings, native=False)
    native, native_ms = _replay(cfg, base, readings, native=True)
    assert [e.t_s for e in python] == [e.t_s for e in native]
    worst = max(_difference(a, b) for a, b in zip(python, native))
    assert worst <= 1e-9
    flights = sum(1 for e in python if not e.stance)
    top = np.nanmax([[e.left_sole_position_m[2], e.right_sole_position_m[2]] for e in python])
    print(f"{run}: {len(readings)} readings ({flights} without a stance, soles up to z {top:.3f} m), "
          f"largest difference {worst:.3g}; "
          f"update {python_ms:.3f} ms in Python, {native_ms:.3f} ms native")


def test_a_terrain_map_of_its_own_keeps_the_python_estimator():
    from ismpc.robots import load_robot

    spec = load_robot("op3")
    args = (spec.urdf_path, spec.left_sole_frame, spec.right_sole_frame, spec.joint_names, 0.01,
            spec.foot_length_m, spec.foot_width_m)
    assert StateEstimator(*args, ground_height_m=lambda x, y: 0.0)._native is None
    assert StateEstimator(*args)._native is not None


@pytest.mark.parametrize("run", ["walk_noisy", "run_flights"])
def test_the_native_pendulum_model_and_ramps_give_the_python_estimates(recordings, run):
    """The same readings through the pendulum model on a terrain of a ramp and a patch under the
    feet (not the run's ground: both place the feet on it alike)."""
    cfg, base, readings = recordings[run]
    ground = Terrain(patches=(Patch((-1.0, 0.1), (-1.0, 1.0), 0.0), Patch((0.1, 3.0), (-1.0, 0.0), 0.01)),
                     ramps=(Ramp((0.1, 3.0), (0.0, 1.0), 0.0, 2.0),))
    python, _ = _replay(cfg, base, readings, False, "pendulum", ground)
    native, _ = _replay(cfg, base, readings, True, "pendulum", ground)
    worst = max(_difference(a, b) for a, b in zip(python, native))
    assert worst <= 1e-9
    print(f"{run}, pendulum on a ramp: largest difference {worst:.3g}")
