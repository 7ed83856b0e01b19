"""A Kalman filter on the CoM state (position, velocity; horizontally a disturbance too) of each axis.

Each axis follows x'' = lambda x + u over one control period, with lambda and u constant in it,
from the ankle force/torque sensors' period means (centre of pressure p, total ground force f):

- horizontally, one of two models:
  - "pendulum": the VH-IP of the MPC (eq. 6), x'' = lambda (x - p), lambda = f_z / (m (z - p_z))
    (g / h, the LIP, at a constant height), so u = -lambda p: what the lab's IS-MPC code does;
  - "force" (the default): Newton's law with the measured horizontal force, x'' = f_x / m
    (lambda = 0, u = f_x / m). It holds whatever the limbs' angular momentum does, which the
    pendulum leaves out: on HRP-4 walking flat its residual is 0.5 m/s^2 rms along x, as large as
    the CoM's acceleration itself (docs/sensors.md);
  in a flight (no force) the velocity is constant in both;
- vertically lambda = 0 and u = f_z / m - g: Newton's law (-g in a flight, ballistic).

Horizontally the state also carries a disturbance acceleration d (x'' = lambda x + u + d), a
random walk: what the ankle sensors cannot measure, an external force on the body (a push). The
kinematic CoM's position tells it on the ground: with DISTURBANCE_STD_MPS2 5 (the default),
under a (0, 60, 0) N push on walking HRP-4 the lateral velocity estimate stays within 0.045 m/s
of the truth, 0.14 m/s off without d (the force model then holds the velocity the feet's forces
give: under an (80, 0, 0) N push it fell while the robot sped up, the stance toe braking it). In a flight nothing measures a position, and no force but gravity acts: d is reset to 0
there.

The discrete transition is exact for constant lambda >= 0 and u: with w = sqrt(lambda) and a
period T, x(T) = x cosh wT + x' sinh(wT)/w + u (cosh wT - 1)/lambda and x'(T) = x w sinh wT +
x' cosh wT + u sinh(wT)/w (the limits T^2/2 and T as lambda -> 0). The position is measured
(the leg-kinematics CoM), when there is one, with standard deviation position_std_m; the
process noise is a white acceleration of standard deviation ACCEL_STD_MPS2 over each period, the
model's error (the pendulum's residual; for Newton's law the force noise and a mass error). The
mass is the controllers' (the URDF's).
"""
from __future__ import annotations

import math

import numpy as np

from ismpc.fmus.common.constants import GRAVITY_MPS2

# process noise (x, y, z) of each horizontal model, m/s^2 (the vertical is Newton's in both)
ACCEL_STD_MPS2 = {"pendulum": (3.0, 3.0, 0.1), "force": (0.1, 0.1, 0.1)}
HORIZONTAL_MODEL = "force"    # the default horizontal model
POSITION_STD_M = 0.002        # measurement noise of the kinematic CoM
# random walk of the horizontal disturbance acceleration (a push), m/s^2 per sqrt(s): 20 tracks
# a push's velocity within 0.015 m/s but turns 2 mm of position noise into 0.07 m/s of velocity
# noise; 5 tracks it within 0.045 m/s, with 0.03-0.04 m/s of noise. The walking MPC reads the
# estimated velocity (orchestrator/plant/mpc_state.py: walking_com_velocity_gain)
DISTURBANCE_STD_MPS2 = 5.0
MAX_LAMBDA_1PS2 = 400.0       # lambda bound (a CoP level with the CoM would make it infinite)


def pendulum_transition(lambda_1ps2: float, period_s: float) -> tuple[np.ndarray, np.ndarray]:
    """(F 2x2, g 2) with state(T) = F state(0) + g u, for x'' = lambda x + u, lambda >= 0."""
    lam, t = max(float(lambda_1ps2), 0.0), float(period_s)
    wt2 = lam * t * t
    if wt2 < 1e-8:   # series: exact to the rounding
        ch, sh_w = 1.0 + wt2 / 2, t * (1.0 + wt2 / 6)
        ch1_lam = t * t / 2 * (1.0 + wt2 / 12)
    else:
        w = math.sqrt(lam)
        ch, sh_w = math.cosh(w * t), math.sinh(w * t) / w
        ch1_lam = (ch - 1.0) / lam
    return np.array([[ch, sh_w], [lam * sh_w, ch]]), np.array([ch1_lam, sh_w])


class AxisKalman:
    """The filter of one axis: state (position m, velocity m/s, disturbance acceleration m/s^2)
    and its covariance. The disturbance is what no sensor measures (a push: an external force
    on the body, which the ankle sensors do not see), a random walk of disturbance_std_mps2 per
    square root of a second; 0 leaves it at 0, the two-state filter."""

    def __init__(self, period_s: float, position_m: float, velocity_mps: float = 0.0,
                 accel_std_mps2: float = 1.0, position_std_m: float = POSITION_STD_M,
                 disturbance_std_mps2: float = 0.0) -> None:
        self.period_s = float(period_s)
        self.state = np.array([float(position_m), float(velocity_mps), 0.0])
        self.cov = np.diag([position_std_m ** 2, 0.01 ** 2, 0.0])
        t = self.period_s
        self._q = np.zeros((3, 3))
        self._q[:2, :2] = accel_std_mps2 ** 2 * np.array([[t ** 4 / 4, t ** 3 / 2], [t ** 3 / 2, t ** 2]])
        self._q[2, 2] = disturbance_std_mps2 ** 2 * t
        self._r = position_std_m ** 2

    def predict(self, lambda_1ps2: float, u_mps2: float) -> None:
        f2, g = pendulum_transition(lambda_1ps2, self.period_s)
        f = np.eye(3)
        f[:2, :2], f[:2, 2] = f2, g        # the disturbance acts as the input does
        self.state = f @ self.state
        self.state[:2] += g * u_mps2
        self.cov = f @ self.cov @ f.T + self._q

    def forget_disturbance(self) -> None:
        """The disturbance to 0, known exactly (a flight: no position is measured that would
        tell it, and no force but gravity acts)."""
        self.state[2] = 0.0
        self.cov[2, :] = self.cov[:, 2] = 0.0

    def update(self, position_m: float) -> None:
        """Fuse a position measurement (H = [1, 0, 0])."""
        innovation = position_m - self.state[0]
        s = self.cov[0, 0] + self._r
        gain = self.cov[:, 0] / s
        self.state = self.state + gain * innovation
        self.cov = self.cov - np.outer(gain, self.cov[0, :])
        self.cov = 0.5 * (self.cov + self.cov.T)


class ComFilter:
    """The three axes of the CoM state: x and y on the horizontal model (None: HORIZONTAL_MODEL)
    with a disturbance acceleration each (disturbance_std_mps2; reset to 0 in a flight), z on the
    measured vertical force."""

    def __init__(self, period_s: float, mass_kg: float, com_position_m, com_velocity_mps=(0.0, 0.0, 0.0),
                 accel_std_mps2: tuple[float, float, float] | None = None,
                 position_std_m: float = POSITION_STD_M, horizontal: str | None = None,
                 disturbance_std_mps2: float = DISTURBANCE_STD_MPS2) -> None:
        horizontal = HORIZONTAL_MODEL if horizontal is None else horizontal
        if horizontal not in ACCEL_STD_MPS2:
            raise ValueError(f"horizontal must be one of {sorted(ACCEL_STD_MPS2)}, got {horizontal!r}")
        self.mass_kg = float(mass_kg)
        self.horizontal = horizontal
        stds = ACCEL_STD_MPS2[horizontal] if accel_std_mps2 is None else accel_std_mps2
        self.axes = [AxisKalman(period_s, p, v, a, position_std_m, disturbance_std_mps2 if i < 2 else 0.0)
                     for i, (p, v, a) in enumerate(zip(com_position_m, com_velocity_mps, stds))]

    @property
    def position_m(self) -> np.ndarray:
        return np.array([a.state[0] for a in self.axes])

    @property
    def velocity_mps(self) -> np.ndarray:
        return np.array([a.state[1] for a in self.axes])

    def _inputs(self, cop_m: np.ndarray | None, force_N) -> list[tuple[float, float]]:
        """(lambda 1/s^2, u m/s^2) of each axis over a period with its mean centre of pressure
        (None or NaN: no contact, a flight) and total ground force (N, world frame)."""
        force_N = np.asarray(force_N, dtype=float)
        vertical_N = max(float(force_N[2]), 0.0)
        lam = 0.0
        supported = cop_m is not None and bool(np.all(np.isfinite(cop_m))) and vertical_N > 0.0
        if self.horizontal == "force":
            horizontal = [(0.0, float(force_N[i]) / self.mass_kg if vertical_N > 0.0 else 0.0) for i in range(2)]
        else:
            if supported:
                height_m = self.axes[2].state[0] - float(cop_m[2])
                lam = min(vertical_N / (self.mass_kg * height_m), MAX_LAMBDA_1PS2) if height_m > 0 else 0.0
            horizontal = [(lam, -lam * float(cop_m[i]) if supported else 0.0) for i in range(2)]
        return horizontal + [(0.0, vertical_N / self.mass_kg - GRAVITY_MPS2)]

    def predict(self, cop_m: np.ndarray | None, force_N) -> None:
        """Over one period (see _inputs)."""
        airborne = not float(np.asarray(force_N, dtype=float)[2]) > 0.0
        for axis, (lam, u) in zip(self.axes, self._inputs(cop_m, force_N)):
            if airborne:
                axis.forget_disturbance()   # before the prediction (no d in it) and after (no growth)
            axis.predict(lam, u)
            if airborne:
                axis.forget_disturbance()

    def predicted_position_m(self, cop_m: np.ndarray | None, force_N) -> np.ndarray:
        """Where predict() would put the CoM, the filter left as it is."""
        out = []
        for axis, (lam, u) in zip(self.axes, self._inputs(cop_m, force_N)):
            f, g = pendulum_transition(lam, axis.period_s)
            out.append(f[0] @ axis.state[:2] + g[0] * (u + axis.state[2]))
        return np.array(out)

    def update(self, com_position_m: np.ndarray) -> None:
        """Fuse a measured CoM position (the leg kinematics')."""
        for axis, p in zip(self.axes, com_position_m):
            axis.update(float(p))
