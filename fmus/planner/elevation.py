"""Elevation map of a world of stairs with ramps: ground surfaces, footprints, regions of eq. (14).

A surface is a horizontal patch or a ramp (axis-aligned rectangle in x, y; ramps rise along
+x). A terrain without patches is an infinite flat ground at z = 0 (its ramps lie on it). Where
surfaces overlap in (x, y), the highest one at the point is the ground there.

The C++ core computes every query (fmus/native/src/planner/elevation.cpp, through
ismpc._native); this module keeps the Python types.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ismpc.fmus.common.plan import Region
from ismpc.fmus.common.terrain import Terrain
from ismpc.fmus.planner._convert import core, terrain_in

_TOL_M = 1e-9
_INF = math.inf


@dataclass(frozen=True)
class Surface:
    """A ground surface: height z_m at x_m[0], rising along +x by slope_rad (0: a patch)."""

    x_m: tuple[float, float]
    y_m: tuple[float, float]
    z_m: float
    slope_rad: float = 0.0

    @property
    def bounded(self) -> bool:
        return all(math.isfinite(v) for v in (*self.x_m, *self.y_m))

    def contains(self, x_m: float, y_m: float) -> bool:
        return (self.x_m[0] - _TOL_M <= x_m <= self.x_m[1] + _TOL_M
                and self.y_m[0] - _TOL_M <= y_m <= self.y_m[1] + _TOL_M)

    def height_at_m(self, x_m: float) -> float:
        if self.slope_rad == 0.0:
            return self.z_m
        return self.z_m + (x_m - self.x_m[0]) * math.tan(self.slope_rad)


INFINITE_GROUND = Surface((-_INF, _INF), (-_INF, _INF), 0.0)


def footprint_half_extents_m(yaw_rad: float, foot_size_m: tuple[float, float]) -> tuple[float, float]:
    """Half extents (x, y) of the axis-aligned box around a foot rectangle rotated by yaw_rad."""
    return tuple(core.footprint_half_extents_m(yaw_rad, foot_size_m))


def footprint_corners_m(x_m: float, y_m: float, yaw_rad: float,
                        foot_size_m: tuple[float, float]) -> np.ndarray:
    """The 4 corners (4 x 2, world frame) of a foot rectangle centred at (x, y) with yaw."""
    return np.array(core.footprint_corners_m(x_m, y_m, yaw_rad, foot_size_m))


class ElevationMap:
    """Ground surfaces and overhangs of a terrain, with the queries the footstep planner needs.

    The queries run in the C++ core (its ElevationMap, the attribute core).
    """

    def __init__(self, terrain: Terrain | None = None, *, _core=None) -> None:
        terrain = terrain if terrain is not None else Terrain()
        self.core = _core if _core is not None else core.ElevationMap(terrain_in(terrain))
        self.surfaces: tuple[Surface, ...] = tuple(
            Surface((x0, x1), (y0, y1), z, slope) for x0, x1, y0, y1, z, slope in self.core.surfaces())
        self.overhangs = tuple(terrain.overhangs)

    def _surface(self, index: int | None) -> Surface | None:
        return None if index is None else self.surfaces[index]

    # -- points ---------------------------------------------------------------------------
    def surface_at(self, x_m: float, y_m: float) -> Surface | None:
        """The ground surface at (x, y): the highest one containing the point; None off the map."""
        return self._surface(self.core.surface_at(x_m, y_m))

    def height_at_m(self, x_m: float, y_m: float) -> float:
        """Ground height (m) at (x, y); PlanError off the map."""
        return self.core.height_at_m(x_m, y_m)

    def slope_at_rad(self, x_m: float, y_m: float) -> float:
        """Pitch of the ground at (x, y), rising along +x (0 on patches and off the map)."""
        return self.core.slope_at_rad(x_m, y_m)

    # -- footprints -----------------------------------------------------------------------
    def footprint_surface(self, x_m: float, y_m: float, yaw_rad: float,
                          foot_size_m: tuple[float, float]) -> Surface | None:
        """The surface that wholly holds the foot rectangle (and is the ground under all of it).

        The ground under the foot is sampled just inside its corners: a foot flush with the
        riser of a higher step stands on the lower patch.
        """
        return self._surface(self.core.footprint_surface(x_m, y_m, yaw_rad, foot_size_m))

    def fits(self, x_m: float, y_m: float, yaw_rad: float, foot_size_m: tuple[float, float]) -> bool:
        """Whether the foot rectangle is wholly inside one ground surface."""
        return self.core.fits(x_m, y_m, yaw_rad, foot_size_m)

    def fit_toward(self, x_m: float, y_m: float, yaw_rad: float, toward_xy_m: tuple[float, float],
                   foot_size_m: tuple[float, float]) -> tuple[float, float] | None:
        """Move (x, y) along the segment toward toward_xy_m until the foot fits (section 6).

        Returns the first point of the segment where the foot rectangle is wholly inside one
        surface, or None when no point of it fits. A foot translated along a line stays inside
        a rectangle over one interval of the line, so each surface gives its interval exactly.
        """
        point = self.core.fit_toward(x_m, y_m, yaw_rad, tuple(toward_xy_m), foot_size_m)
        return None if point is None else (point[0], point[1])

    def footstep_region(self, x_m: float, y_m: float, yaw_rad: float,
                        foot_size_m: tuple[float, float]) -> Region | None:
        """Region of eq. (14): the footstep's surface shrunk by the footprint (Minkowski difference).

        The footprint is bounded by its axis-aligned box at yaw_rad. None on the infinite
        ground (unconstrained). When the foot does not fit wholly in one surface, the surface
        under the centre is used and the region is widened to contain (x, y), so that the
        footstep as planned stays feasible.
        """
        region = self.core.footstep_region(x_m, y_m, yaw_rad, foot_size_m)
        return None if region is None else Region(*region)

    # -- overhangs ------------------------------------------------------------------------
    def overhang_bottom_m(self, x_min_m: float, x_max_m: float,
                          y_min_m: float = -_INF, y_max_m: float = _INF) -> float | None:
        """Lowest bottom (m) of the overhangs over the box [x_min, x_max] x [y_min, y_max]; None if none."""
        return self.core.overhang_bottom_m(x_min_m, x_max_m, y_min_m, y_max_m)
