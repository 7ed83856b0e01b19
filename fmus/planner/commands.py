"""Velocity command schedule: piecewise constant in time, in the robot's heading frame."""
from __future__ import annotations

import bisect
import math
from dataclasses import dataclass
from typing import Iterable

from ismpc.fmus.common.errors import ConfigError


@dataclass(frozen=True)
class VelocityCommand:
    """A command that holds from t_s until the next one.

    vx_mps forward and vy_mps leftward in the robot's heading frame, yaw_rate_radps about +z.
    com_height_m: reference CoM height over the ZMP; None means the planner's default.
    """

    t_s: float
    vx_mps: float = 0.0
    vy_mps: float = 0.0
    yaw_rate_radps: float = 0.0
    com_height_m: float | None = None

    @property
    def speed_mps(self) -> float:
        """Horizontal speed |(vx, vy)|: the v of section 6."""
        return math.hypot(self.vx_mps, self.vy_mps)


class CommandSchedule:
    """Commands with strictly increasing t_s; at(t) is the last one with t_s <= t.

    Before the first command's t_s the first command applies, so a schedule that starts at
    the current time still gives a command for a step that started earlier.
    """

    def __init__(self, commands: Iterable[VelocityCommand]) -> None:
        self.commands: tuple[VelocityCommand, ...] = tuple(commands)
        if not self.commands:
            raise ConfigError("a command schedule needs at least one command (e.g. {t_s: 0.0, vx_mps: 0.3})")
        for i, c in enumerate(self.commands):
            values = (c.t_s, c.vx_mps, c.vy_mps, c.yaw_rate_radps)
            if not all(math.isfinite(v) for v in values):
                raise ConfigError(f"command[{i}]: values must be finite numbers, got {c!r}")
            if c.com_height_m is not None and not c.com_height_m > 0:
                raise ConfigError(f"command[{i}].com_height_m must be positive, got {c.com_height_m!r}")
            if i > 0 and not c.t_s > self.commands[i - 1].t_s:
                raise ConfigError(
                    f"command[{i}].t_s = {c.t_s} must be greater than command[{i - 1}].t_s = "
                    f"{self.commands[i - 1].t_s}: commands must be in increasing time order")
        self._times = [c.t_s for c in self.commands]

    @classmethod
    def constant(cls, vx_mps: float = 0.0, vy_mps: float = 0.0, yaw_rate_radps: float = 0.0,
                 com_height_m: float | None = None) -> "CommandSchedule":
        """One command for all times."""
        return cls([VelocityCommand(0.0, vx_mps, vy_mps, yaw_rate_radps, com_height_m)])

    def at(self, t_s: float) -> VelocityCommand:
        """The command in force at t_s (s)."""
        i = bisect.bisect_right(self._times, t_s + 1e-9) - 1
        return self.commands[max(i, 0)]
