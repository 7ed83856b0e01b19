"""Riser clearance of swing feet: when a swing may move horizontally, from the terrain under the sole.

A swing between ground patches at different heights must pass the riser with the
sole above the higher tread. Along the straight path from the foot's current pose
to its landing pose, the ground under the sole (the axis-aligned box around the
sole rectangle) gives at each point of the path the height the sole must stay
above: the highest ground under it, plus margin_m where the sole straddles ground
of different heights or lies over ground higher than both ends of the swing. A ramp counts
with its surface: under a sole that overlaps it, the heights of the ramp at the two ends of the
overlap; its tilt within the sole is not a riser (a sole landing on a ramp is tilted with it).
The ends of the path are where the sole is and where it lands: they need no more than their own
height.
``SoleClearance.move_window`` then picks the widest window of horizontal motion
inside the remaining swing whose foot heights meet that profile, the vertical
trajectory (rise to the apex, descent to the target) being given. On level ground
the window is the whole remaining swing.
"""
from __future__ import annotations

import math
from typing import Callable

import numpy as np

from ismpc.fmus.common.terrain import Terrain

LEVEL_M = 0.005          # ground height differences below this are level
PATH_SAMPLES = 33        # points along the path where the ground is read
TIME_SAMPLES = 25        # instants of the swing where the clearance is checked
MAX_TRIM = 0.6           # the window keeps at least 40 % of the remaining swing
# candidate (delay of the start, advance of the end) as fractions of the remaining swing, widest first
_STEPS = np.linspace(0.0, MAX_TRIM, 13)
_CANDIDATES = sorted(((a, b) for a in _STEPS for b in _STEPS if a + b <= MAX_TRIM + 1e-9),
                     key=lambda ab: (round(ab[0] + ab[1], 9), abs(ab[0] - ab[1])))


def rest_to_rest(tau: np.ndarray) -> np.ndarray:
    """Normalised quintic 10 tau^3 - 15 tau^4 + 6 tau^5 on [0, 1] (0 before, 1 after)."""
    tau = np.clip(tau, 0.0, 1.0)
    return tau**3 * (10.0 + tau * (-15.0 + 6.0 * tau))


class SoleClearance:
    """Ground under a sole of foot_length_m x foot_width_m (m) on terrain; margin_m (m) above risers."""

    def __init__(self, terrain: Terrain, foot_length_m: float, foot_width_m: float,
                 margin_m: float = 0.02) -> None:
        self.terrain, self.foot_length_m, self.foot_width_m = terrain, foot_length_m, foot_width_m
        self.half_m = (0.5 * foot_length_m, 0.5 * foot_width_m)
        self.margin_m = margin_m
        # (x0, x1, y0, y1, height at x0, dz/dx): patches are level, ramps rise along +x
        boxes = [(p.x_m[0], p.x_m[1], p.y_m[0], p.y_m[1], p.z_m, 0.0) for p in terrain.patches]
        for r in terrain.ramps:
            boxes.append((r.x_m[0], r.x_m[1], r.y_m[0], r.y_m[1], r.z_m, math.tan(math.radians(r.slope_deg))))
        self._boxes = np.array(boxes, dtype=float).reshape(-1, 6)
        self._plane = not terrain.patches       # infinite ground at z = 0 under everything
        b = self._boxes
        heights = np.r_[b[:, 4], b[:, 4] + (b[:, 1] - b[:, 0]) * b[:, 5], [0.0] if self._plane else []]
        self.level = bool(np.ptp(heights) < LEVEL_M) if heights.size else True

    def heights_m(self, poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(highest, lowest) ground (m) under the sole at each (x, y, yaw) row of poses."""
        high, low, _ = self._ground_m(poses)
        return high, low

    def _ground_m(self, poses: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(highest, lowest, largest rise within one ramp) of the ground under the sole, m."""
        x, y, yaw = poses[:, 0:1], poses[:, 1:2], poses[:, 2:3]
        c, s = np.abs(np.cos(yaw)), np.abs(np.sin(yaw))
        hx = c * self.half_m[0] + s * self.half_m[1]
        hy = s * self.half_m[0] + c * self.half_m[1]
        b = self._boxes
        eps = 1e-6
        over = ((b[:, 0] < x + hx - eps) & (b[:, 1] > x - hx + eps)
                & (b[:, 2] < y + hy - eps) & (b[:, 3] > y - hy + eps))
        # the ground's height at both ends of the overlap of the sole's x range with each box
        z_a = b[:, 4] + (np.maximum(x - hx, b[:, 0]) - b[:, 0]) * b[:, 5]
        z_b = b[:, 4] + (np.minimum(x + hx, b[:, 1]) - b[:, 0]) * b[:, 5]
        high = np.where(over, np.maximum(z_a, z_b), -np.inf).max(axis=1, initial=-np.inf)
        low = np.where(over, np.minimum(z_a, z_b), np.inf).min(axis=1, initial=np.inf)
        tilt = np.where(over, np.abs(z_b - z_a), 0.0).max(axis=1, initial=0.0)
        if self._plane:
            high, low = np.maximum(high, 0.0), np.minimum(low, 0.0)
        low = np.where(np.isfinite(low), low, high)
        return high, low, tilt

    def required_z_m(self, start: np.ndarray, goal: np.ndarray, start_ground_z_m: float) -> np.ndarray:
        """Lowest sole height (m) at PATH_SAMPLES points from start to goal, (x, y, yaw) each."""
        s = np.linspace(0.0, 1.0, PATH_SAMPLES)[:, None]
        high, low, tilt = self._ground_m(start + s * (goal - start))
        ends_m = max(start_ground_z_m, high[-1])
        riser = (high - low - tilt > LEVEL_M) | (high > ends_m + LEVEL_M)
        return high + np.where(riser, self.margin_m, 0.0)

    def move_window(self, t_s: float, touchdown_s: float, start: np.ndarray, goal: np.ndarray,
                    start_ground_z_m: float, z_at: Callable[[np.ndarray], np.ndarray]) -> tuple[float, float]:
        """(start, end) in s of the horizontal motion from (x, y, yaw) start at t_s to goal at
        touchdown_s; z_at(times) gives the planned sole heights (m)."""
        if self.level or touchdown_s <= t_s:
            return t_s, touchdown_s
        required = self.required_z_m(np.asarray(start, float), np.asarray(goal, float), start_ground_z_m)
        # the sole is at its start and lands at its goal: the ends need no more than that
        z_start, z_goal = z_at(np.array([t_s, touchdown_s]))
        required[0], required[-1] = min(required[0], z_start), min(required[-1], z_goal)
        if required.max() <= max(required[0], required[-1]) + 1e-9:
            return t_s, touchdown_s      # no riser to pass: the rise and the descent clear the ground
        times = np.linspace(t_s, touchdown_s, TIME_SAMPLES)
        z = z_at(times)
        # between two path points the sole needs the higher of their heights; at the start, its own
        interval = np.maximum(required[1:], required[:-1])
        duration_s = touchdown_s - t_s
        best, best_slack = (t_s, touchdown_s), -math.inf
        for a, b in _CANDIDATES:
            t_a, t_b = t_s + a * duration_s, touchdown_s - b * duration_s
            s = rest_to_rest((times - t_a) / (t_b - t_a))
            k = np.clip(np.ceil(s * (PATH_SAMPLES - 1) - 1e-9).astype(int), 0, PATH_SAMPLES - 1)
            need = np.where(k == 0, required[0], interval[np.maximum(k - 1, 0)])
            need = np.where(s >= 1.0 - 1e-9, required[-1], need)
            slack = float(np.min(z - need))
            if slack >= -1e-4:
                return t_a, t_b
            if slack > best_slack:
                best, best_slack = (t_a, t_b), slack
        return best
