"""Cameras that track the robot, and their view and projection matrices (OpenGL conventions).

Every camera looks at the robot's CoM, smoothed over SMOOTHING_S (a centred moving average: the
whole log is known, so the camera neither lags nor shakes with the steps), from a direction
set relative to the robot's smoothed heading, at a distance proportional to its height:

- follow: three-quarter view from the front right, slightly above
- side:   from the robot's right side (it walks left to right across the image)
- front:  from straight ahead
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

SMOOTHING_S = 1.0
FOV_DEG = 40.0
NEAR_M, FAR_M = 0.05, 60.0
# mode -> (azimuth from the heading deg, elevation deg, distance in robot heights)
CAMERAS: dict[str, tuple[float, float, float]] = {
    "follow": (-55.0, 20.0, 2.6),
    "side": (-90.0, 8.0, 2.6),
    "front": (0.0, 10.0, 2.6),
}


@dataclass(frozen=True)
class Camera:
    eye_m: np.ndarray
    target_m: np.ndarray
    width: int
    height: int
    fov_deg: float = FOV_DEG

    @cached_property
    def view(self) -> np.ndarray:
        """4 x 4 world -> camera matrix (camera looks along its -z, y up)."""
        f = self.target_m - self.eye_m
        f = f / np.linalg.norm(f)
        up = np.array([0.0, 0.0, 1.0])
        s = np.cross(f, up)
        s = s / np.linalg.norm(s)
        u = np.cross(s, f)
        m = np.eye(4)
        m[0, :3], m[1, :3], m[2, :3] = s, u, -f
        m[:3, 3] = -m[:3, :3] @ self.eye_m
        return m

    @cached_property
    def projection(self) -> np.ndarray:
        """4 x 4 perspective projection (vertical field of view fov_deg)."""
        f = 1.0 / math.tan(math.radians(self.fov_deg) / 2)
        aspect = self.width / self.height
        m = np.zeros((4, 4))
        m[0, 0], m[1, 1] = f / aspect, f
        m[2, 2] = (FAR_M + NEAR_M) / (NEAR_M - FAR_M)
        m[2, 3] = 2 * FAR_M * NEAR_M / (NEAR_M - FAR_M)
        m[3, 2] = -1.0
        return m

    def gl_matrices(self) -> tuple[list[float], list[float]]:
        """(view, projection) as the column-major 16-lists PyBullet's getCameraImage takes."""
        return self.view.T.reshape(-1).tolist(), self.projection.T.reshape(-1).tolist()

    @cached_property
    def _world_to_clip(self) -> np.ndarray:
        return self.projection @ self.view

    def project(self, points_m) -> tuple[np.ndarray, np.ndarray]:
        """Pixel coordinates (n, 2) (x right, y down) of world points (n, 3), and which lie in
        front of the camera."""
        p = np.atleast_2d(np.asarray(points_m, float))
        clip = p @ self._world_to_clip[:, :3].T + self._world_to_clip[:, 3]
        w = clip[:, 3]
        front = w > NEAR_M
        w = np.where(front, w, 1.0)
        px = np.c_[(clip[:, 0] / w + 1.0) * 0.5 * self.width, (1.0 - clip[:, 1] / w) * 0.5 * self.height]
        return px, front


def _smooth(times: np.ndarray, values: np.ndarray, window_s: float) -> callable:
    """t -> centred moving average of values over window_s (values held beyond the ends)."""
    if len(times) == 0:
        return lambda t: values[0] if len(values) else None
    dt = float(np.median(np.diff(times))) if len(times) > 1 else 1.0
    half = max(0, int(round(window_s / 2 / dt)))
    padded = np.concatenate([np.repeat(values[:1], half, axis=0), values, np.repeat(values[-1:], half, axis=0)])
    kernel = np.ones(2 * half + 1) / (2 * half + 1)
    if values.ndim == 1:
        smooth = np.convolve(padded, kernel, mode="valid")
    else:
        smooth = np.stack([np.convolve(padded[:, j], kernel, mode="valid") for j in range(values.shape[1])], axis=1)

    def at(t_s: float):
        i = int(np.clip(np.searchsorted(times, t_s + 1e-9) - 1, 0, len(times) - 1))
        return smooth[i]

    return at


class CameraTrack:
    """The camera of a mode at any time of a run (see the module docstring)."""

    def __init__(self, mode: str, com_times, com_m, heading_times, heading_rad,
                 robot_height_m: float, width: int, height: int):
        if mode not in CAMERAS:
            raise ValueError(f"unknown camera {mode!r}; choose one of {', '.join(CAMERAS)}")
        self.mode = mode
        self.azimuth_deg, self.elevation_deg, heights = CAMERAS[mode]
        self.distance_m = heights * robot_height_m
        self.width, self.height = width, height
        com_m = np.asarray(com_m, float).reshape(-1, 3)
        if len(com_m) == 0:
            com_times, com_m = np.array([0.0]), np.array([[0.0, 0.0, 0.5 * robot_height_m]])
        self._target = _smooth(np.asarray(com_times, float), com_m, SMOOTHING_S)
        self._heading = _smooth(np.asarray(heading_times, float), np.asarray(heading_rad, float), 2 * SMOOTHING_S)

    def at(self, t_s: float) -> Camera:
        target = np.array(self._target(t_s), float)
        az = float(self._heading(t_s)) + math.radians(self.azimuth_deg)
        el = math.radians(self.elevation_deg)
        eye = target + self.distance_m * np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az),
                                                   math.sin(el)])
        return Camera(eye, target, self.width, self.height)
