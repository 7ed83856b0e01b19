"""Elevation map of a world of stairs with ramps: ground surfaces, footprints, regions of eq. (14).

A surface is a horizontal patch or a ramp (axis-aligned rectangle in x, y; ramps rise along
+x). A terrain without patches is an infinite flat ground at z = 0 (its ramps lie on it). Where
surfaces overlap in (x, y), the highest one at the point is the ground there.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ismpc.fmus.common.errors import PlanError
from ismpc.fmus.common.plan import Region
from ismpc.fmus.common.terrain import Terrain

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
    c, s = abs(math.cos(yaw_rad)), abs(math.sin(yaw_rad))
    half_l, half_w = 0.5 * foot_size_m[0], 0.5 * foot_size_m[1]
    return (c * half_l + s * half_w, s * half_l + c * half_w)


def footprint_corners_m(x_m: float, y_m: float, yaw_rad: float,
                        foot_size_m: tuple[float, float]) -> np.ndarray:
    """The 4 corners (4 x 2, world frame) of a foot rectangle centred at (x, y) with yaw."""
    half = 0.5 * np.array(foot_size_m)
    local = np.array([[1, 1], [1, -1], [-1, -1], [-1, 1]]) * half
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    return local @ np.array([[c, s], [-s, c]]) + np.array([x_m, y_m])


class ElevationMap:
    """Ground surfaces and overhangs of a terrain, with the queries the footstep planner needs."""

    def __init__(self, terrain: Terrain | None = None) -> None:
        terrain = terrain if terrain is not None else Terrain()
        surfaces = [Surface(tuple(p.x_m), tuple(p.y_m), float(p.z_m)) for p in terrain.patches]
        surfaces += [Surface(tuple(r.x_m), tuple(r.y_m), float(r.z_m), math.radians(r.slope_deg))
                     for r in terrain.ramps]
        if not terrain.patches:
            surfaces.insert(0, INFINITE_GROUND)
        self.surfaces: tuple[Surface, ...] = tuple(surfaces)
        self.overhangs = tuple(terrain.overhangs)

    # -- points ---------------------------------------------------------------------------
    def surface_at(self, x_m: float, y_m: float) -> Surface | None:
        """The ground surface at (x, y): the highest one containing the point; None off the map."""
        best, best_z = None, -_INF
        for s in self.surfaces:
            if s.contains(x_m, y_m):
                z = s.height_at_m(x_m)
                if z > best_z + _TOL_M:
                    best, best_z = s, z
        return best

    def _top_height_m(self, x_m: float, y_m: float) -> float:
        s = self.surface_at(x_m, y_m)
        return -_INF if s is None else s.height_at_m(x_m)

    def height_at_m(self, x_m: float, y_m: float) -> float:
        """Ground height (m) at (x, y); PlanError off the map."""
        s = self.surface_at(x_m, y_m)
        if s is None:
            raise PlanError(
                f"no ground at ({x_m:.3f}, {y_m:.3f}) m: it is outside every terrain patch and ramp; "
                f"extend terrain.patches or keep the gait on them")
        return s.height_at_m(x_m)

    def slope_at_rad(self, x_m: float, y_m: float) -> float:
        """Pitch of the ground at (x, y), rising along +x (0 on patches and off the map)."""
        s = self.surface_at(x_m, y_m)
        return 0.0 if s is None else s.slope_rad

    # -- footprints -----------------------------------------------------------------------
    def footprint_surface(self, x_m: float, y_m: float, yaw_rad: float,
                          foot_size_m: tuple[float, float]) -> Surface | None:
        """The surface that wholly holds the foot rectangle (and is the ground under all of it)."""
        corners = footprint_corners_m(x_m, y_m, yaw_rad, foot_size_m)
        # the ground under the foot is sampled just inside its corners: a foot flush with the
        # riser of a higher step stands on the lower patch
        inner = footprint_corners_m(x_m, y_m, yaw_rad, (foot_size_m[0] - 2e-6, foot_size_m[1] - 2e-6))
        tops = [self._top_height_m(cx, cy) for cx, cy in inner]
        for s in self.surfaces:
            if all(s.contains(cx, cy) and s.height_at_m(ix) >= top - _TOL_M
                   for (cx, cy), (ix, _), top in zip(corners, inner, tops)):
                return s
        return None

    def fits(self, x_m: float, y_m: float, yaw_rad: float, foot_size_m: tuple[float, float]) -> bool:
        """Whether the foot rectangle is wholly inside one ground surface."""
        return self.footprint_surface(x_m, y_m, yaw_rad, foot_size_m) is not None

    def fit_toward(self, x_m: float, y_m: float, yaw_rad: float, toward_xy_m: tuple[float, float],
                   foot_size_m: tuple[float, float]) -> tuple[float, float] | None:
        """Move (x, y) along the segment toward toward_xy_m until the foot fits (section 6).

        Returns the first point of the segment where the foot rectangle is wholly inside one
        surface, or None when no point of it fits. A foot translated along a line stays inside
        a rectangle over one interval of the line, so each surface gives its interval exactly.
        """
        corners = footprint_corners_m(x_m, y_m, yaw_rad, foot_size_m)
        d = np.array(toward_xy_m, dtype=float) - (x_m, y_m)
        lows, highs = corners.min(axis=0), corners.max(axis=0)
        candidates = []
        for s in self.surfaces:
            a_lo, a_hi = 0.0, 1.0
            for axis, (s_lo, s_hi) in enumerate((s.x_m, s.y_m)):
                # s_lo <= low + a d and high + a d <= s_hi
                lo_gap, hi_gap = s_lo - lows[axis], s_hi - highs[axis]   # fits() allows _TOL_M more
                if abs(d[axis]) < 1e-15:
                    if lo_gap > _TOL_M or hi_gap < -_TOL_M:
                        a_lo = 2.0
                    continue
                if d[axis] > 0:
                    a_lo, a_hi = max(a_lo, lo_gap / d[axis]), min(a_hi, hi_gap / d[axis])
                else:
                    a_lo, a_hi = max(a_lo, hi_gap / d[axis]), min(a_hi, lo_gap / d[axis])
            if a_lo <= a_hi:
                candidates.append((a_lo, a_hi))
        for a_lo, a_hi in sorted(candidates):
            # the first point inside the rectangle; scan on if another surface lies above it there
            for a in np.linspace(a_lo, a_hi, max(2, int(math.hypot(*d) * (a_hi - a_lo) / 0.005) + 1)):
                px, py = x_m + a * d[0], y_m + a * d[1]
                if self.fits(px, py, yaw_rad, foot_size_m):
                    return (float(px), float(py))
        return None

    def footstep_region(self, x_m: float, y_m: float, yaw_rad: float,
                        foot_size_m: tuple[float, float]) -> Region | None:
        """Region of eq. (14): the footstep's surface shrunk by the footprint (Minkowski difference).

        The footprint is bounded by its axis-aligned box at yaw_rad. None on the infinite
        ground (unconstrained). When the foot does not fit wholly in one surface, the surface
        under the centre is used and the region is widened to contain (x, y), so that the
        footstep as planned stays feasible.
        """
        s = self.footprint_surface(x_m, y_m, yaw_rad, foot_size_m) or self.surface_at(x_m, y_m)
        if s is None or not s.bounded:
            return None
        hx, hy = footprint_half_extents_m(yaw_rad, foot_size_m)
        return Region(min(s.x_m[0] + hx, x_m), max(s.x_m[1] - hx, x_m),
                      min(s.y_m[0] + hy, y_m), max(s.y_m[1] - hy, y_m))

    # -- overhangs ------------------------------------------------------------------------
    def overhang_bottom_m(self, x_min_m: float, x_max_m: float,
                          y_min_m: float = -_INF, y_max_m: float = _INF) -> float | None:
        """Lowest bottom (m) of the overhangs over the box [x_min, x_max] x [y_min, y_max]; None if none."""
        bottoms = [o.z_m[0] for o in self.overhangs
                   if o.x_m[0] <= x_max_m and o.x_m[1] >= x_min_m
                   and o.y_m[0] <= y_max_m and o.y_m[1] >= y_min_m]
        return min(bottoms) if bottoms else None
