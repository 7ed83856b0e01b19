"""Terrain description shared by the planner, the MPC and the plant.

All lengths in metres, world frame, z up. Patches and ramps are axis-aligned
rectangles in (x, y); ramps rise along +x.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Patch:
    """Horizontal ground patch: the top face of a box at height z_m."""

    x_m: tuple[float, float]
    y_m: tuple[float, float]
    z_m: float


@dataclass(frozen=True)
class Ramp:
    """Tilted rectangle: height z_m at x_m[0], rising along +x by slope_deg."""

    x_m: tuple[float, float]
    y_m: tuple[float, float]
    z_m: float
    slope_deg: float

    def height_at_m(self, x_m: float) -> float:
        return self.z_m + (x_m - self.x_m[0]) * math.tan(math.radians(self.slope_deg))


@dataclass(frozen=True)
class Overhang:
    """Box above the path, z_m = (bottom, top); the robot must pass below it."""

    x_m: tuple[float, float]
    y_m: tuple[float, float]
    z_m: tuple[float, float]


@dataclass(frozen=True)
class Terrain:
    """The world: patches, ramps and overhangs. Empty patches means flat ground at z = 0."""

    patches: tuple[Patch, ...] = field(default_factory=tuple)
    ramps: tuple[Ramp, ...] = field(default_factory=tuple)
    overhangs: tuple[Overhang, ...] = field(default_factory=tuple)


def ground_height_m(terrain: Terrain, x_m: float, y_m: float) -> float | None:
    """Height of the highest ground surface at (x, y); None where there is no ground."""
    heights = [] if terrain.patches else [0.0]
    heights += [p.z_m for p in terrain.patches
                if p.x_m[0] <= x_m <= p.x_m[1] and p.y_m[0] <= y_m <= p.y_m[1]]
    heights += [r.height_at_m(x_m) for r in terrain.ramps
                if r.x_m[0] <= x_m <= r.x_m[1] and r.y_m[0] <= y_m <= r.y_m[1]]
    return max(heights) if heights else None
