"""QP-z: the vertical ground reaction force over the control horizon (paper section 5.2).

Decision vector w = f_z / (m g) for the C intervals of the control horizon
(f_z^k ... f_z^{k+C-1}, see NOTES on the paper's truncated vector); the
dimensionless scaling keeps the Hessian well conditioned. The cost is the
paper's, with f_z in newtons:
    ||Z_c - Z_c*||^2 + alpha_z ||Zdot_c||^2 + beta_z ||Delta F_z||^2
over the predicted states z^{k+1} ... z^{k+C}. Constraints: f_z >= f_min in
support (9), raised on tilted patches (section 9), f_z = 0 in flight (10).

Tilted patches (section 9) in world coordinates: f_z is the vertical component of the ground
reaction force and gravity stays vertical, z'' = f_z / m - g. The paper measures the CoM height
along the patch normal, h above the patch plane; in world coordinates that is h above the ramp
under the CoM: on a tilted single support the reference of eq. (11) is raised by
tan(slope) (x_c - x_f), the ramp's rise from the footstep x_f to the CoM's x_c, predicted at
the current horizontal velocity (QP-z is solved before the horizontal QP). A stance on a ramp
rising by 8 deg then starts 2 cm lower and ends 2 cm higher than one on its footstep's height:
the legs stay as bent as on level ground instead of bending deeper as the ground rises.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ismpc.fmus.mpc.jit import kernel
from ismpc.fmus.mpc.params import MpcParams
from ismpc.fmus.mpc.qp import INF, Problem
from ismpc.fmus.mpc.timeline import Timeline


@dataclass   # built every tick: a plain dataclass builds 4x faster than a frozen one
class VerticalPrediction:
    """Result of QP-z over the control horizon."""

    f_z_N: np.ndarray          # (C,) inputs
    z_m: np.ndarray            # (C+1,) predicted CoM height z^k ... z^{k+C}
    zdot_mps: np.ndarray       # (C+1,)
    lambda_1ps2: np.ndarray    # (C,) sample-and-hold lambda of eq. (12), 0 in flight


class VerticalModel:
    """Constant matrices of the vertical prediction (depend only on C and delta)."""

    def __init__(self, params: MpcParams) -> None:
        C, d = params.C, params.delta_s
        n = np.arange(1, C + 1)[:, None]
        i = np.arange(C)[None, :]
        Sv = np.where(i < n, d, 0.0)                         # zdot^{k+n} = zdot^k + Sv a
        Sz = np.where(i < n, d * d * (n - i - 0.5), 0.0)     # z^{k+n} = z^k + n d zdot^k + Sz a
        n_delta = d * np.arange(1, C + 1)
        Dm = np.eye(C) - np.eye(C, k=-1)                     # differences, first against previous
        self.params = params
        g, mg = params.gravity_mps2, params.mass_kg * params.gravity_mps2
        Az, Av = Sz * g, Sv * g                              # sensitivities of z, zdot to w
        self.beta_w = params.beta_z * mg * mg                # beta_z in N^-2 -> per (f/(m g))^2
        # the Hessian depends on nothing that changes between ticks
        self.H = 2.0 * (Az.T @ Az + params.alpha_z * Av.T @ Av + self.beta_w * Dm.T @ Dm)
        AzT, AvT = Az.T.copy(), Av.T.copy()
        self.eye = np.eye(C)
        self.no_rows, self.no_rhs = np.zeros((0, C)), np.zeros(0)
        self.no_rise = np.zeros(C + 1)     # no ramp rise on level ground
        self.no_rise.setflags(write=False)
        # the QP-z gradient is linear in (z^k, zdot^k, Z_c*) and gravity:
        # grad = z^k grad_z0 + zdot^k grad_zdot0 - grad_ref Z_c* - grad_gravity
        self.grad_ref = 2.0 * AzT
        self.grad_gravity = 2.0 * (AzT @ Sz + params.alpha_z * AvT @ Sv) @ np.full(C, g)
        self.grad_z0 = 2.0 * AzT @ np.ones(C)
        self.grad_zdot0 = 2.0 * (AzT @ n_delta + params.alpha_z * AvT @ np.ones(C))


def ramp_rise_m(tl: Timeline, x0_m: float, vx0_mps: float) -> np.ndarray:
    """Per sample, the rise of the supporting ramp from the footstep to the CoM (m): tan(slope)
    (x_c - x_f) with x_c = x0 + vx0 (t - t_k); 0 off tilted single supports."""
    x_com_m = x0_m + vx0_mps * (tl.t_s - tl.t_s[0])
    return np.tan(tl.slope_rad) * (x_com_m - tl.window.x[tl.step])


@kernel
def _qp_z_terms(grad_ref, grad_gravity, grad_z0, grad_zdot0, z_mc, h, rise, z0_m,
                zdot0_mps, beta_w, w_prev, flight, slope_rad, w_min_level, w_per_sin):
    """Gradient and bounds of QP-z in w = f_z / (m g); z_mc, h, rise (ramp_rise_m), flight,
    slope_rad: the samples of the timeline (the first C + 1 are used)."""
    C = grad_z0.shape[0]
    z_ref = z_mc[1:C + 1] + h[1:C + 1] + rise[1:C + 1]   # eq. (11), on a ramp h above it
    grad = z0_m * grad_z0 + zdot0_mps * grad_zdot0 - grad_ref @ z_ref - grad_gravity
    grad[0] -= 2.0 * beta_w * w_prev
    lo = np.empty(C)
    hi = np.empty(C)
    for i in range(C):
        if flight[i]:           # (10)
            lo[i] = hi[i] = 0.0
        else:                   # (9) with the slope-raised minimum
            lo[i] = w_min_level + w_per_sin * abs(np.sin(slope_rad[i]))
            hi[i] = INF
    return grad, lo, hi


def build_qp_z(model: VerticalModel, tl: Timeline, z0_m: float, zdot0_mps: float,
               f_prev_N: float, rise_m: np.ndarray | None = None) -> Problem:
    """QP-z at the CoM state (z0, zdot0); rise_m: ramp_rise_m of the timeline (None: level)."""
    p = model.params
    g, mg = p.gravity_mps2, p.mass_kg * p.gravity_mps2
    rise = model.no_rise if rise_m is None else rise_m
    grad, lo, hi = _qp_z_terms(model.grad_ref, model.grad_gravity, model.grad_z0, model.grad_zdot0,
                               tl.z_mc_m, tl.h_m, rise,
                               float(z0_m), float(zdot0_mps), model.beta_w, f_prev_N / mg,
                               tl.flight, tl.slope_rad, p.f_min_N / mg,
                               p.mass_kg * g / p.friction_coefficient / mg)
    return Problem(H=model.H, g=grad, A=model.no_rows, b=model.no_rhs, C=model.eye, l=lo, u=hi)


@kernel
def _prediction(delta_s, z_mc, flight, z0_m, zdot0_mps, w, g):
    """Heights and velocities z^k .. z^{k+C} under the inputs w (constant accelerations
    g w - g over each interval), and lambda of (6), (12)."""
    C = w.shape[0]
    z = np.empty(C + 1)
    v = np.empty(C + 1)
    lam = np.zeros(C)
    z[0], v[0] = z0_m, zdot0_mps
    for i in range(C):
        a = g * w[i] - g
        z[i + 1] = z[i] + delta_s * v[i] + 0.5 * delta_s * delta_s * a
        v[i + 1] = v[i] + delta_s * a
        if not flight[i]:
            lam[i] = g * w[i] / max(z[i] - z_mc[i], 1e-3)
    return z, v, lam


def vertical_prediction(model: VerticalModel, tl: Timeline, z0_m: float, zdot0_mps: float,
                        w: np.ndarray) -> VerticalPrediction:
    """Predicted heights, velocities and lambda from the QP-z solution w."""
    p = model.params
    g = p.gravity_mps2
    z, v, lam = _prediction(p.delta_s, tl.z_mc_m, tl.flight,
                            float(z0_m), float(zdot0_mps),
                            np.ascontiguousarray(w, dtype=float), g)
    return VerticalPrediction(f_z_N=w * p.mass_kg * g, z_m=z, zdot_mps=v, lambda_1ps2=lam)
