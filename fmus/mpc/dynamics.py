"""Exact discretisation of the VH-IP model over one interval of length delta (paper section 5.3.5).

With lambda held over the interval (sample and hold, eq. (12)) and a constant
ZMP x_z, the state (x, xdot) evolves as  x(delta) = Phi x(0) + B x_z.  Support
intervals have lambda > 0, flight intervals lambda = 0 (eq. (7)):
Phi = [[1, delta], [0, 1]], B = 0. In world coordinates gravity has no horizontal
component, on tilted patches too (section 9, see horizontal.py).
"""
from __future__ import annotations

import numpy as np

from ismpc.fmus.mpc.jit import kernel

_LAMBDA_FLIGHT = 1e-12  # below this lambda the interval is ballistic


@kernel
def interval_matrices(lambda_1ps2: np.ndarray, delta_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Phi (N,2,2), B (N,2) for each lambda in lambda_1ps2 (1/s^2), interval delta_s (s)."""
    n = lambda_1ps2.shape[0]
    phi = np.empty((n, 2, 2))
    b = np.empty((n, 2))
    for i in range(n):
        lam = lambda_1ps2[i]
        if lam <= _LAMBDA_FLIGHT:   # ballistic interval
            phi[i, 0, 0], phi[i, 0, 1], phi[i, 1, 0], phi[i, 1, 1] = 1.0, delta_s, 0.0, 1.0
            b[i, 0] = b[i, 1] = 0.0
            continue
        omega = np.sqrt(lam)
        ch = np.cosh(omega * delta_s)
        sh = np.sinh(omega * delta_s)
        phi[i, 0, 0], phi[i, 0, 1], phi[i, 1, 0], phi[i, 1, 1] = ch, sh / omega, sh * omega, ch
        b[i, 0], b[i, 1] = 1.0 - ch, -sh * omega
    return phi, b


def propagate_horizontal(x0: np.ndarray, phi: np.ndarray, b: np.ndarray, zmp: np.ndarray) -> np.ndarray:
    """States (N+1, 2) from x0 = (x, xdot) through N intervals with ZMP samples."""
    n = phi.shape[0]
    out = np.empty((n + 1, 2))
    out[0] = x0
    for i in range(n):
        out[i + 1] = phi[i] @ out[i] + b[i] * zmp[i]
    return out


@kernel
def stability_row(phi: np.ndarray, b: np.ndarray, omega_lip: float) -> tuple[np.ndarray, np.ndarray]:
    """Coefficients of the stability constraint (22) over a control horizon of N = len(phi).

    Returns (c_zmp (N,), c_state (2,)) such that the divergent component at the
    end of the horizon, x_u^{k+C} = G x^{k+C} with G = (1, 1/omega_lip), equals
    c_state . x^k + c_zmp . X_z.
    The product Phi(t_{k+C}, t_{k+i+1}) multiplies the input of interval i.
    """
    n = phi.shape[0]
    c_zmp = np.empty(n)
    # the row G Phi_{n-1} ... Phi_{i+1} for i = n-1 .. 0 by the backward recursion r <- r Phi_i
    r0, r1 = 1.0, 1.0 / omega_lip
    for i in range(n - 1, -1, -1):
        c_zmp[i] = r0 * b[i, 0] + r1 * b[i, 1]
        r0, r1 = r0 * phi[i, 0, 0] + r1 * phi[i, 1, 0], r0 * phi[i, 0, 1] + r1 * phi[i, 1, 1]
    c_state = np.empty(2)    # G Phi(t_{k+C}, t_k)
    c_state[0], c_state[1] = r0, r1
    return c_zmp, c_state


@kernel
def tail_weights(omega_lip: float, delta_s: float, n_tail: int) -> np.ndarray:
    """Weights of the anticipative tail (23)-(24): n_tail piecewise-constant samples then a constant.

    omega * integral_{t_C}^inf e^{-omega (tau - t_C)} x~(tau) dtau
      = sum_i x~_i (e^{-omega i delta} - e^{-omega (i+1) delta}) + x~_last e^{-omega n_tail delta}.
    Returns n_tail + 1 weights (they sum to 1).
    """
    w = np.empty(n_tail + 1)
    edge = 1.0
    for i in range(n_tail):
        nxt = np.exp(-omega_lip * delta_s * (i + 1))
        w[i] = edge - nxt
        edge = nxt
    w[n_tail] = edge
    return w
