"""Velocity-driven footstep planner (paper section 6), replanned from where the feet landed.

Each step j lasts T^j = T_bar (alpha + v_bar) / (alpha + v) for the command v in force when it
starts, and runs when L = v T > L_max. The footsteps alternate left/right around a centre line
at +/- foot_distance / 2 in the heading frame. Over step j the centre line moves by
(vx, vy) T^j in the heading frame and turns by yaw_rate T^j; it follows the chord of the arc,
so with a constant command it stays on a circle of radius v / yaw_rate. Footstep j + 1 gets
yaw^j + yaw_rate T^j. A candidate that does not fit wholly in one ground surface is moved back
along its stride until it does (section 6). z, slope and the region of eq. (14) come from the
elevation map; the reference CoM height is lowered under overhangs (com_height.py).

Starting from standing (plan_from_standing): a stance footstep at the feet midpoint
(single_support_s = 0, transition_s = initial_double_support_s, walk), then the first support
foot where it stands (params.first_support_side, right by default) with a walking step
(paper 7.2: a walking step prepares running), then the regular steps: the other foot swings
first. A walking step never exceeds L_max (this only matters for that first step and for
steps whose timing was fixed under an earlier command).

Replanning (plan): the footsteps passed as `support` are the ones on the ground now, with
their actual landed positions and the timing they are executing; they are kept verbatim, and
every later footstep is regenerated from the last of them.
"""
from __future__ import annotations

import math
from dataclasses import replace
from typing import Sequence

from ismpc.fmus.common.errors import PlanError
from ismpc.fmus.common.plan import Footstep, Plan
from ismpc.fmus.common.terrain import Terrain

from ismpc.fmus.planner.com_height import com_heights_m
from ismpc.fmus.planner.commands import CommandSchedule, VelocityCommand
from ismpc.fmus.planner.elevation import ElevationMap
from ismpc.fmus.planner.params import PlannerParams
from ismpc.fmus.planner.reach import TerrainStop, footstep_stop, last_admissible_m
from ismpc.fmus.planner.stance import (StartFeet, centre_of_foot_m, foot_footstep, foot_of_centre_m, other_side,
                     stance_footstep)
from ismpc.fmus.planner.step_timing import step_timing

_MAX_FOOTSTEPS = 10_000
_EPS_S = 1e-9


def _sinc(x: float) -> float:
    return 1.0 if abs(x) < 1e-12 else math.sin(x) / x


class VelocityPlanner:
    """Turns a velocity command schedule and the terrain into footstep plans."""

    def __init__(self, params: PlannerParams, terrain: Terrain | None = None) -> None:
        self.params = params
        self.elevation = ElevationMap(terrain)
        self.stops: list[TerrainStop] = []   # footsteps of the last plan refused by the terrain

    def nominal_com_height_m(self, command: VelocityCommand) -> float:
        """The command's com_height_m, or the default."""
        return self.params.com_height_m if command.com_height_m is None else command.com_height_m

    def plan_from_standing(self, t_s: float, start: StartFeet, commands: CommandSchedule) -> Plan:
        """Plan for a robot standing at `start` at t_s (s): stance, first support foot, steps."""
        stance = stance_footstep(t_s, start, self.elevation, self.params,
                                 self.nominal_com_height_m(commands.at(t_s)))
        return self.plan(t_s, (stance,), commands)

    def plan(self, t_s: float, support: Footstep | Sequence[Footstep],
             commands: CommandSchedule) -> Plan:
        """Plan from the footsteps on the ground at t_s, covering at least the preview horizon.

        support: the current support footstep (and, in a walking double support, the next one
        already landed), actual positions, timing being executed. commands: the schedule;
        entries before t_s give the strides of steps that started earlier. The plan holds
        every step that overlaps [t_s, t_s + preview_horizon_s] and the footstep after them.
        """
        fixed = [support] if isinstance(support, Footstep) else list(support)
        if not fixed:
            raise PlanError("plan() needs the current support footstep (pass the footstep the robot stands on)")
        if fixed[0].start_s > t_s + _EPS_S or t_s > fixed[-1].end_s + _EPS_S:
            raise PlanError(
                f"the support footsteps span [{fixed[0].start_s:.4f}, {fixed[-1].end_s:.4f}] s, which "
                f"does not contain t_s = {t_s:.4f} s: pass the footsteps on the ground at t_s")
        horizon_end_s = t_s + self.params.preview_horizon_s
        steps, nominal = list(fixed), [f.com_height_m for f in fixed]
        stops: list[tuple[int, TerrainStop]] = []
        keep = None
        while keep is None or len(steps) < keep + self.params.overhang_margin_steps:
            if len(steps) >= _MAX_FOOTSTEPS:
                raise PlanError(f"more than {_MAX_FOOTSTEPS} footsteps in the preview horizon: "
                                f"check planner.preview_horizon_s and the step timing parameters")
            footstep, h_m, stop = self._next_footstep(steps[-1], commands)
            if stop is not None:
                stops.append((len(steps), stop))
            steps.append(footstep)
            nominal.append(h_m)
            if keep is None and footstep.start_s > horizon_end_s:
                keep = len(steps)
        self.stops = [stop for j, stop in stops if j < keep]
        heights = com_heights_m(steps, nominal, self.elevation, self.params)
        planned = [f if j < len(fixed) else replace(f, com_height_m=heights[j])
                   for j, f in enumerate(steps[:keep])]
        return Plan(tuple(planned))

    # -- one footstep ---------------------------------------------------------------------
    def _next_footstep(self, prev: Footstep,
                       commands: CommandSchedule) -> tuple[Footstep, float, TerrainStop | None]:
        """The footstep after prev, its nominal CoM height, and why the terrain refused where the
        command would have put it (None: it did not)."""
        p = self.params
        start_s = prev.end_s
        command = commands.at(start_s)
        timing = step_timing(command.speed_mps, p)          # T, L, mode of section 6
        h_m = self.nominal_com_height_m(command)
        if prev.side == "both":
            return foot_footstep(prev, p.first_support_side, self.elevation, p, start_s,  # type: ignore[arg-type]
                                 timing.single_support_s, timing.transition_s, "walk", h_m), h_m, None
        side = other_side(prev.side)
        x_m, y_m, yaw_rad, stop = self._stride_target(prev, side, commands.at(prev.start_s))
        surface = self.elevation.footprint_surface(x_m, y_m, yaw_rad, p.foot_size_m)
        z_m = surface.height_at_m(x_m) if surface else self.elevation.height_at_m(x_m, y_m)
        slope_rad = surface.slope_rad if surface else self.elevation.slope_at_rad(x_m, y_m)
        footstep = Footstep(
            x_m=x_m, y_m=y_m, z_m=z_m, yaw_rad=yaw_rad, start_s=start_s,
            single_support_s=timing.single_support_s, transition_s=timing.transition_s,
            mode=timing.mode, com_height_m=h_m, side=side,
            region=self.elevation.footstep_region(x_m, y_m, yaw_rad, p.foot_size_m),
            slope_rad=slope_rad,
        )
        return footstep, h_m, stop

    def _stride_target(self, prev: Footstep, side: str,
                       command: VelocityCommand) -> tuple[float, float, float, TerrainStop | None]:
        """Where the `side` foot lands after step prev: (x_m, y_m, yaw_rad), moved back to fit,
        and why the terrain refused the command's target (ismpc.fmus.planner.reach; None: it did
        not)."""
        p = self.params
        duration_s = prev.single_support_s + prev.transition_s
        dx_m, dy_m = command.vx_mps * duration_s, command.vy_mps * duration_s   # L = v T
        length_m = math.hypot(dx_m, dy_m)
        if prev.mode == "walk" and length_m > p.L_max_m:
            dx_m, dy_m = dx_m * p.L_max_m / length_m, dy_m * p.L_max_m / length_m
        dyaw_rad = command.yaw_rate_radps * duration_s
        yaw_rad = prev.yaw_rad + dyaw_rad
        cx_m, cy_m = centre_of_foot_m(prev.x_m, prev.y_m, prev.yaw_rad, prev.side, p.foot_distance_m)
        # chord of the centre line's arc: heading at mid-turn, length v T sinc(yaw_rate T / 2)
        chord_heading = prev.yaw_rad + 0.5 * dyaw_rad
        k = _sinc(0.5 * dyaw_rad)
        c, s = math.cos(chord_heading), math.sin(chord_heading)
        nx_m, ny_m = cx_m + k * (c * dx_m - s * dy_m), cy_m + k * (s * dx_m + c * dy_m)
        x_m, y_m = foot_of_centre_m(nx_m, ny_m, yaw_rad, side, p.foot_distance_m)  # type: ignore[arg-type]
        back = foot_of_centre_m(cx_m, cy_m, yaw_rad, side, p.foot_distance_m)  # type: ignore[arg-type]
        target, stop = (x_m, y_m), None
        if not self.elevation.fits(x_m, y_m, yaw_rad, p.foot_size_m):
            # section 6: translate the footstep back toward the previous one until it fits
            fitted = self.elevation.fit_toward(x_m, y_m, yaw_rad, back, p.foot_size_m)
            bx_m, by_m = fitted if fitted is not None else back
            stride_m = math.hypot(x_m - back[0], y_m - back[1])
            # moved back to (almost) no stride at a patch edge (a riser shorter than the foot):
            # stepping back would stand still forever, so take the nearest fit ahead instead,
            # at most L_max further than the candidate
            if stride_m > 1e-6 and math.hypot(bx_m - back[0], by_m - back[1]) < 0.5 * stride_m:
                ux, uy = (x_m - back[0]) / stride_m, (y_m - back[1]) / stride_m
                ahead = (x_m + ux * p.L_max_m, y_m + uy * p.L_max_m)
                forward = self.elevation.fit_toward(x_m, y_m, yaw_rad, ahead, p.foot_size_m)
                if forward is not None:
                    bx_m, by_m = forward
            x_m, y_m = bx_m, by_m
            stayed = math.hypot(x_m - back[0], y_m - back[1]) < 1e-6
            if stayed and stride_m > 1e-6 and self.elevation.surface_at(*target) is None:
                stop = TerrainStop("gap", *target)   # no ground ahead: the foot stays beside prev
        refused = footstep_stop(prev, x_m, y_m, yaw_rad, self.elevation, p)
        if refused is not None:   # terrain the robot cannot take: stop before it
            x_m, y_m = last_admissible_m(prev, (x_m, y_m), back, yaw_rad, self.elevation, p)
            stop = refused
        return x_m, y_m, yaw_rad, stop
