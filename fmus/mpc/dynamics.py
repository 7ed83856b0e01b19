"""Exact discretisation of the VH-IP model over one interval of length delta (paper section 5.3.5).

With lambda held over the interval (sample and hold, eq. (12)) and a constant
ZMP x_z and horizontal gravity component g_x' (section 9), the state (x, xdot)
evolves as  x(delta) = Phi x(0) + B x_z + D g_x'.  Support intervals have
lambda > 0, flight intervals lambda = 0 (eq. (7)): Phi = [[1, delta], [0, 1]],
B = 0, D = (delta^2 / 2, delta).
"""
from __future__ import annotations

import numpy as np

_LAMBDA_FLIGHT = 1e-12  # below this lambda the interval is ballistic


def interval_matrices(lambda_1ps2: np.ndarray, delta_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Phi (N,2,2), B (N,2), D (N,2) for each lambda in lambda_1ps2 (1/s^2), interval delta_s (s)."""
    lam = np.asarray(lambda_1ps2, dtype=float)
    n = lam.shape[0]
    flight = lam <= _LAMBDA_FLIGHT
    any_flight = bool(flight.any())
    omega = np.sqrt(np.where(flight, 1.0, lam) if any_flight else lam)
    ch = np.cosh(omega * delta_s)
    sh = np.sinh(omega * delta_s)
    sh_over = sh / omega
    sh_times = sh * omega
    phi = np.empty((n, 2, 2))
    phi[:, 0, 0] = ch
    phi[:, 0, 1] = sh_over
    phi[:, 1, 0] = sh_times
    phi[:, 1, 1] = ch
    b = np.empty((n, 2))
    b[:, 0] = 1.0 - ch
    b[:, 1] = -sh_times
    d = np.empty((n, 2))
    # integral of Phi(delta - s) (0, 1)^T ds over the interval
    d[:, 0] = (ch - 1.0) / (omega * omega)
    d[:, 1] = sh_over
    if any_flight:   # ballistic intervals
        phi[flight] = ((1.0, delta_s), (0.0, 1.0))
        b[flight] = 0.0
        d[flight] = (0.5 * delta_s**2, delta_s)
    return phi, b, d


def propagate_horizontal(x0: np.ndarray, phi: np.ndarray, b: np.ndarray, d: np.ndarray,
                         zmp: np.ndarray, g_tangential: np.ndarray) -> np.ndarray:
    """States (N+1, 2) from x0 = (x, xdot) through N intervals with ZMP samples and gravity terms."""
    n = phi.shape[0]
    out = np.empty((n + 1, 2))
    out[0] = x0
    for i in range(n):
        out[i + 1] = phi[i] @ out[i] + b[i] * zmp[i] + d[i] * g_tangential[i]
    return out


def stability_row(phi: np.ndarray, b: np.ndarray, d: np.ndarray, omega_lip: float
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Coefficients of the stability constraint (22)/(30) over a control horizon of N = len(phi).

    Returns (c_zmp (N,), c_state (2,), c_dist (N,)) such that the divergent
    component at the end of the horizon, x_u^{k+C} = G x^{k+C} with
    G = (1, 1/omega_lip), equals  c_state . x^k + c_zmp . X_z + c_dist . G_x'.
    The product Phi(t_{k+C}, t_{k+i+1}) multiplies the input of interval i.
    """
    n = phi.shape[0]
    # the row G Phi_{n-1} ... Phi_{i+1} for i = n-1 .. 0 by the backward recursion
    # r <- r Phi_i on plain floats (cheaper than any batched product at this size)
    p00, p01, p10 = phi[:, 0, 0].tolist(), phi[:, 0, 1].tolist(), phi[:, 1, 0].tolist()
    r0, r1 = 1.0, 1.0 / omega_lip
    rows = [None] * n
    for i in range(n - 1, -1, -1):
        rows[i] = (r0, r1)
        c = p00[i]      # Phi_i = [[c, s / w], [w s, c]]
        r0, r1 = r0 * c + r1 * p10[i], r0 * p01[i] + r1 * c
    after = np.array(rows)
    c_state = np.array([r0, r1])    # G Phi(t_{k+C}, t_k)
    c_zmp = after[:, 0] * b[:, 0] + after[:, 1] * b[:, 1]
    c_dist = after[:, 0] * d[:, 0] + after[:, 1] * d[:, 1]
    return c_zmp, c_state, c_dist


def tail_weights(omega_lip: float, delta_s: float, n_tail: int) -> np.ndarray:
    """Weights of the anticipative tail (23)-(24): n_tail piecewise-constant samples then a constant.

    omega * integral_{t_C}^inf e^{-omega (tau - t_C)} x~(tau) dtau
      = sum_i x~_i (e^{-omega i delta} - e^{-omega (i+1) delta}) + x~_last e^{-omega n_tail delta}.
    Returns n_tail + 1 weights (they sum to 1).
    """
    edges = np.exp(-omega_lip * delta_s * np.arange(n_tail + 1))
    w = np.empty(n_tail + 1)
    w[:n_tail] = edges[:-1] - edges[1:]
    w[n_tail] = edges[-1]
    return w
