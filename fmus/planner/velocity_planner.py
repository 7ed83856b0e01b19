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

The C++ core plans (fmus/native/src/planner/velocity_planner.cpp, through ismpc._native): the
one implementation that planner.fmu runs too.
"""
from __future__ import annotations

from typing import Sequence

from ismpc.fmus.common.plan import Footstep, Plan
from ismpc.fmus.common.terrain import Terrain

from ismpc.fmus.planner._convert import (commands_in, core, footsteps_in, params_in, plan_out,
                                         start_in, terrain_in)
from ismpc.fmus.planner.commands import CommandSchedule, VelocityCommand
from ismpc.fmus.planner.elevation import ElevationMap
from ismpc.fmus.planner.params import PlannerParams
from ismpc.fmus.planner.reach import TerrainStop
from ismpc.fmus.planner.stance import StartFeet


class VelocityPlanner:
    """Turns a velocity command schedule and the terrain into footstep plans (the C++ core's
    VelocityPlanner, the attribute core)."""

    def __init__(self, params: PlannerParams, terrain: Terrain | None = None) -> None:
        self.params = params
        self.core = core.VelocityPlanner(params_in(params), terrain_in(terrain))
        self.elevation = ElevationMap(terrain, _core=self.core.elevation())

    @property
    def stops(self) -> list[TerrainStop]:
        """The footsteps of the last plan that the terrain refused, first first."""
        return [TerrainStop(*stop) for stop in self.core.stops()]

    def nominal_com_height_m(self, command: VelocityCommand) -> float:
        """The command's com_height_m, or the default."""
        return self.params.com_height_m if command.com_height_m is None else command.com_height_m

    def plan_from_standing(self, t_s: float, start: StartFeet, commands: CommandSchedule) -> Plan:
        """Plan for a robot standing at `start` at t_s (s): stance, first support foot, steps."""
        return plan_out(self.core.plan_from_standing(t_s, start_in(start), commands_in(commands)))

    def plan(self, t_s: float, support: Footstep | Sequence[Footstep],
             commands: CommandSchedule) -> Plan:
        """Plan from the footsteps on the ground at t_s, covering at least the preview horizon.

        support: the current support footstep (and, in a walking double support, the next one
        already landed), actual positions, timing being executed. commands: the schedule;
        entries before t_s give the strides of steps that started earlier. The plan holds
        every step that overlaps [t_s, t_s + preview_horizon_s] and the footstep after them.
        """
        fixed = [support] if isinstance(support, Footstep) else list(support)
        return plan_out(self.core.plan(t_s, footsteps_in(fixed), commands_in(commands)))
