"""Typed form of a scenario file (see SCENARIOS.md): what the loader returns.

Every length in metres, time in seconds, force in newtons, world frame with
z up. Gait-parameter sections (`planner`, `mpc`, `plant`) are kept as the
overrides written in the file; the runner applies them on top of the robot's
defaults.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.common.terrain import Terrain

Mode = Literal["walk", "run"]


@dataclass(frozen=True)
class CommandSegment:
    """Velocity command held constant from t_s until the next segment (paper section 6)."""

    t_s: float                    # start of the segment, simulated time
    vx_mps: float                 # sagittal velocity
    vy_mps: float = 0.0           # lateral velocity
    yaw_rate_radps: float = 0.0   # turning rate, positive counter-clockwise
    com_height_m: float | None = None   # reference CoM height over the ZMP; None: the scenario's


@dataclass(frozen=True)
class FootstepSpec:
    """One explicit footstep: the step that lands on (x_m, y_m); z comes from the terrain."""

    x_m: float
    y_m: float
    single_support_s: float       # single support on this footstep
    transition_s: float           # double support (walk) or flight (run) that follows
    mode: Mode
    yaw_rad: float = 0.0
    com_height_m: float | None = None   # None: the scenario's reference CoM height


@dataclass(frozen=True)
class Push:
    """External force on the robot's base, world frame, held for duration_s from t_s."""

    t_s: float
    duration_s: float
    force_N: tuple[float, float, float]


@dataclass(frozen=True)
class Criteria:
    """Pass conditions; None (or False for the flags) means not checked.

    no_fall defaults to True: a run that falls fails unless the file says
    `no_fall: false`.
    """

    no_fall: bool = True
    min_progress_m: float | None = None           # CoM x at the end minus at the start >= this
    no_overhang_contact: bool = False             # True: touching an overhang fails the run
    max_com_height_error_m: float | None = None   # max |plant CoM z - MPC reference z| <= this
    max_speed_error_mps: float | None = None      # mean |CoM vx - commanded vx|, last half <= this
    min_airborne_fraction: float | None = None    # share of the flights with no sole on the ground >= this


@dataclass(frozen=True)
class Scenario:
    """A validated scenario. Exactly one of `command` and `footsteps` is not None."""

    name: str
    robot: str
    duration_s: float
    seed: int = 0
    terrain: Terrain = field(default_factory=Terrain)
    command: tuple[CommandSegment, ...] | None = None
    planner: dict[str, Any] = field(default_factory=dict)
    footsteps: tuple[FootstepSpec, ...] | None = None
    com_height_m: float | None = None   # resolved: the file's value, else the robot's default
    pushes: tuple[Push, ...] = ()
    criteria: Criteria = field(default_factory=Criteria)
    mpc: dict[str, Any] = field(default_factory=dict)
    plant: dict[str, Any] = field(default_factory=dict)
    source_path: Path | None = None


@dataclass(frozen=True)
class Problem:
    """One thing wrong with a scenario, located in its file (or in a `--set` override).

    line is 1-based; None when the source has no lines (a `--set` value, a
    missing file). key_path is like `terrain.ramps[0].slope_deg`; empty for
    the document as a whole.
    """

    file: str
    line: int | None
    key_path: str
    message: str

    def __str__(self) -> str:
        where = self.file if self.line is None else f"{self.file}:{self.line}"
        if self.key_path:
            return f"{where}: {self.key_path}: {self.message}"
        return f"{where}: {self.message}"


class ScenarioError(ConfigError):
    """A scenario could not be loaded; `problems` lists everything wrong with it."""

    def __init__(self, problems: list[Problem]):
        self.problems = list(problems)
        super().__init__("\n".join(str(p) for p in self.problems))
