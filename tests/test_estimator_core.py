"""The state estimator's C++ core (ismpc._native.estimator, fmus/native/src/estimator) against
the Python implementation (fmus/estimator/): the CoM filter on random but physical inputs."""
from __future__ import annotations

import math

import numpy as np
import pytest

from ismpc._native import estimator as core
from ismpc.fmus.common.constants import GRAVITY_MPS2
from ismpc.fmus.estimator.com_filter import ComFilter, pendulum_transition

STEP_S = 0.01
MASS_KG = 39.0


def _filter_inputs(rng, n: int):
    """n periods of (CoP or None, ground force N, kinematic CoM or None): walking on the ground
    (vertical force about m g, horizontal forces of tens of N, a CoP under the CoM) with flights
    (no force, no CoP, no CoM) and now and then a period without a measured CoM."""
    com = np.array([0.02, -0.01, 0.78])
    out = []
    for k in range(n):
        com = com + rng.normal(0.0, [0.004, 0.003, 0.0005])
        if k % 40 >= 34:   # a flight
            out.append((None, np.zeros(3), None))
            continue
        force = np.array([rng.normal(0, 40), rng.normal(0, 30), MASS_KG * GRAVITY_MPS2 * rng.uniform(0.6, 1.5)])
        cop = np.array([com[0] + rng.normal(0, 0.03), com[1] + rng.normal(0, 0.05), rng.normal(0.0, 0.002)])
        measured = None if rng.uniform() < 0.1 else com + rng.normal(0, 0.002, 3)
        out.append((cop, force, measured))
    return out


@pytest.mark.parametrize("lam", [0.0, 1e-7, 0.5, 12.0, 400.0, -3.0])
def test_the_pendulum_transition_is_pythons(lam):
    f, g = core.pendulum_transition(lam, STEP_S)
    f_py, g_py = pendulum_transition(lam, STEP_S)
    np.testing.assert_array_equal(f, f_py)
    np.testing.assert_array_equal(g, g_py)


@pytest.mark.parametrize("horizontal, disturbance", [("force", 0.0), ("force", 5.0), ("pendulum", 0.0),
                                                      ("pendulum", 5.0)])
def test_the_com_filter_is_pythons_to_1e_12(horizontal, disturbance):
    rng = np.random.default_rng(7)
    start, velocity = (0.02, -0.01, 0.78), (0.1, -0.05, 0.0)
    accel = (0.2, 0.3, math.hypot(0.1, 0.05))
    py = ComFilter(STEP_S, MASS_KG, start, velocity, accel_std_mps2=accel, horizontal=horizontal,
                   disturbance_std_mps2=disturbance)
    cpp = core.ComFilter(STEP_S, MASS_KG, start, velocity, accel, horizontal=horizontal,
                         disturbance_std_mps2=disturbance)
    worst = 0.0
    for k, (cop, force, measured) in enumerate(_filter_inputs(rng, 400)):
        if k == 200:   # the estimator weighs the robot: a new mass
            py.mass_kg = cpp.mass_kg = MASS_KG * 1.03
        guess = cpp.predicted_position_m(None, force)
        np.testing.assert_allclose(guess, py.predicted_position_m(None, force), rtol=0, atol=1e-12)
        py.predict(cop, force)
        cpp.predict(cop, force)
        if measured is not None:
            py.update(measured)
            cpp.update(measured)
        for i, axis in enumerate(py.axes):
            for a, b in ((cpp.state(i), axis.state), (cpp.cov(i), axis.cov)):
                np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)
                worst = max(worst, float(np.max(np.abs(a - b))))
    np.testing.assert_allclose(cpp.position_m, py.position_m, rtol=0, atol=1e-12)
    np.testing.assert_allclose(cpp.velocity_mps, py.velocity_mps, rtol=0, atol=1e-12)
    print(f"{horizontal}, d {disturbance}: largest state or covariance difference {worst:.3g}")


def test_an_unknown_horizontal_model_is_a_value_error():
    with pytest.raises(ValueError, match="horizontal must be one of"):
        core.ComFilter(STEP_S, MASS_KG, (0.0, 0.0, 0.8), horizontal="spring")
