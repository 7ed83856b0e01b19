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
    support = lam > _LAMBDA_FLIGHT
    omega = np.sqrt(np.where(support, lam, 1.0))
    ch = np.cosh(omega * delta_s)
    sh = np.sinh(omega * delta_s)
    phi = np.empty((n, 2, 2))
    phi[:, 0, 0] = np.where(support, ch, 1.0)
    phi[:, 0, 1] = np.where(support, sh / omega, delta_s)
    phi[:, 1, 0] = np.where(support, sh * omega, 0.0)
    phi[:, 1, 1] = phi[:, 0, 0]
    b = np.empty((n, 2))
    b[:, 0] = np.where(support, 1.0 - ch, 0.0)
    b[:, 1] = np.where(support, -sh * omega, 0.0)
    d = np.empty((n, 2))
    # integral of Phi(delta - s) (0, 1)^T ds over the interval
    d[:, 0] = np.where(support, (ch - 1.0) / np.where(support, lam, 1.0), 0.5 * delta_s**2)
    d[:, 1] = np.where(support, sh / omega, delta_s)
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
    # suffix products T_i = Phi_{n-1} ... Phi_i by a log-depth scan (7 batched 2x2 products
    # for n = 70 instead of n sequential ones)
    T = phi.copy()
    span = 1
    while span < n:
        T[:-span] = T[span:] @ T[:-span]
        span *= 2
    g_row = np.array([1.0, 1.0 / omega_lip])
    after = np.empty((n, 2))
    after[:-1] = g_row @ T[1:]      # G Phi(t_{k+C}, t_{k+i+1})
    after[-1] = g_row
    c_state = g_row @ T[0]          # G Phi(t_{k+C}, t_k)
    c_zmp = np.einsum("ij,ij->i", after, b)
    c_dist = np.einsum("ij,ij->i", after, d)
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
