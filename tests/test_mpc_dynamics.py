"""The analytic VH-IP discretisation and the stability-constraint coefficients against integration."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ismpc.fmus.mpc.dynamics import interval_matrices, propagate_horizontal, stability_row, tail_weights


def integrate(x0, lam, zmp, delta):
    sol = solve_ivp(lambda t, s: [s[1], lam * (s[0] - zmp)], (0, delta), x0,
                    rtol=1e-12, atol=1e-14)
    return sol.y[:, -1]


@pytest.mark.parametrize("lam", [0.0, 4.0, 14.0, 31.0])
def test_interval_matrices_match_numerical_integration(lam):
    delta = 0.01
    phi, b = interval_matrices(np.array([lam]), delta)
    for x0, zmp in (([0.1, -0.3], 0.05), ([-0.02, 0.4], -0.1)):
        expected = integrate(x0, lam, zmp, delta)
        got = phi[0] @ np.array(x0) + b[0] * zmp
        np.testing.assert_allclose(got, expected, atol=1e-12)


def test_flight_is_ballistic():
    phi, b = interval_matrices(np.array([0.0]), 0.02)
    np.testing.assert_allclose(phi[0], [[1, 0.02], [0, 1]])
    np.testing.assert_allclose(b[0], [0, 0])


def test_stability_row_equals_divergent_component_of_propagation():
    rng = np.random.default_rng(3)
    n, delta = 70, 0.01
    lam = rng.uniform(8, 20, n)
    lam[30:45] = 0.0                       # a flight phase inside the horizon
    phi, b = interval_matrices(lam, delta)
    omega = np.sqrt(9.81 / 0.72)
    c_zmp, c_state = stability_row(phi, b, omega)
    x0 = np.array([0.03, 0.4])
    zmp = rng.uniform(-0.1, 0.1, n)
    states = propagate_horizontal(x0, phi, b, zmp)
    xu_end = states[-1, 0] + states[-1, 1] / omega
    assert c_state @ x0 + c_zmp @ zmp == pytest.approx(xu_end, abs=1e-12)
    assert np.all(c_zmp[30:45] == 0.0)       # no ZMP influence in flight


def test_tail_weights_are_the_exponential_integral():
    omega, delta, n = 3.7, 0.01, 110
    w = tail_weights(omega, delta, n)
    assert w.sum() == pytest.approx(1.0, abs=1e-12)
    # piecewise-constant signal: compare with a fine quadrature of omega * int e^{-omega t} x(t) dt
    x = np.sin(np.arange(n + 1) * 0.1)
    t = np.linspace(0, n * delta + 40 / omega, 400001)
    xt = np.where(t < n * delta, x[np.minimum((t / delta).astype(int), n)], x[n])
    integral = np.trapezoid(omega * np.exp(-omega * t) * xt, t)
    assert w @ x == pytest.approx(integral, abs=1e-4)
