"""The swing leg's angular momentum in the ZMP: where the MPC puts its ZMP so that the robot's
centre of pressure lands on the moving constraint (Python twin of fmus/native/src/mpc/swing_momentum.cpp).

The VH-IP has no angular momentum about the CoM. A swing foot accelerated forward (and its leg,
and the trunk that the whole-body IK moves back to hold the CoM on the MPC's trajectory) needs a
pitch moment from the ground: with the CoM where the MPC plans it, the centre of pressure lies
ahead of the model's ZMP by about k a_sw, a_sw the swing foot's horizontal acceleration and k a
constant of the robot (`swing_zmp_gain_m_per_mps2`: HRP-4 0.0099 m per m/s^2, fitted to the
measured CoP of a 0.3 m/s walk in PyBullet against the swing acceleration, correlation 0.92).
Early in each swing the real CoP sat 3-10 cm ahead of the MPC's ZMP, on the stance toe at
0.5 m/s, late in it on the heel; with the offset its rms distance from the footstep's centre in
single support fell from 5.1 to 2.2 cm in the same walk.

So the moving constraint centre of each support sample (eq. (8)) is offset by -k a_sw(t): the
QP's ZMP tracks and stays in the region shifted back by what the swing adds, and the CoP the
robot makes tracks the footstep. a_sw is the swing foot's plan: the x and y quintics of the
kinematic controller (fmus/kinematics/swing.py, at rest at both ends) from the footstep before
(j - 1) to the next one (j + 1), from lift-off to touchdown (the same times as footsteps.py's).
A swing to a final stance ("both") moves along x only; the last footsteps of the window (the
standing padding) have no swing. Only walking swings are offset (from the single support of a
walking step to the next walking footstep): the running stances' CoP follows other terms (the
stance leg's extension), and offsetting them made run_flat fall in its first flights.
"""
from __future__ import annotations

import numpy as np

from ismpc.fmus.mpc.timeline import SIDE_BOTH, SINGLE, Timeline


def swing_zmp_offset(tl: Timeline, gain_m_per_mps2: float, xy_m: np.ndarray,
                     previous_support: tuple[float, float, int, bool] | None = None) -> np.ndarray | None:
    """(P + 1, 2) offsets of the moving constraint centre (m, world x and y), or None when the
    gain is 0 (the paper's VH-IP alone). xy_m: the footsteps' positions from the current support
    on (FootstepVars.xy_m: where the landed ones stand, the plan's candidates for the others; row
    n is window footstep tl.step[0] + n). previous_support: (x m, y m, side code, whether the step
from it ran) of the footstep
    the robot stood on before the current one (the MPC's memory, MpcState.previous_support): the
    current swing lifted off there. The plan window need not hold it (mpc.fmu's starts at the
    current support); without it the current single support has no offset."""
    if gain_m_per_mps2 == 0.0:
        return None
    w = tl.window
    n = w.start.shape[0]
    j0 = int(tl.step[0])
    t_end_s = tl.t_s[-1]
    out = np.zeros((tl.t_s.shape[0], 2))
    for i in range(tl.t_s.shape[0]):
        j = int(tl.step[i])
        # the swing's target must be a footstep of the preview (mpc.fmu's window need not hold later ones)
        if tl.phase[i] != SINGLE or j + 1 >= n - 1 or w.run[j] or w.start[j + 1] > t_end_s + 1e-9:
            continue
        if j == j0:
            if previous_support is None:
                continue
            x_prev, y_prev, side_prev, run_prev = previous_support
        else:
            x_prev, y_prev, side_prev, run_prev = xy_m[j - 1 - j0, 0], xy_m[j - 1 - j0, 1], w.side[j - 1], w.run[j - 1]
        if run_prev or w.side[j] == SIDE_BOTH or side_prev == SIDE_BOTH:
            continue
        # the foot that lands as j + 1 swings over the single support of j (footsteps.py)
        T = w.ss[j]
        if T <= 1e-6:
            continue
        s = min(max((tl.t_s[i] - w.start[j]) / T, 0.0), 1.0)
        d2 = (60.0 * s - 180.0 * s * s + 120.0 * s * s * s) / (T * T)
        out[i, 0] = -gain_m_per_mps2 * (xy_m[j + 1 - j0, 0] - x_prev) * d2
        if w.side[j + 1] != SIDE_BOTH:
            out[i, 1] = -gain_m_per_mps2 * (xy_m[j + 1 - j0, 1] - y_prev) * d2
    return out
