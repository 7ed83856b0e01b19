"""Scenario files (SCENARIOS.md): load, validate, override with `--set`.

    scenario = load_scenario("stairs.yaml", ["mpc.solver=osqp", "command[1].vx_mps=1.0"])

Order of precedence: the robot's defaults (reference CoM height), then the
file, then each `--set key.path=value` in order. Every problem of a file is
collected and reported at once as `FILE:LINE: key.path: what is wrong`; a
file that has any raises ScenarioError carrying them all.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Iterable

import yaml

from ismpc.fmus.common.terrain import Overhang, Patch, Ramp, Terrain

from ismpc.orchestrator.scenario.check import check_document
from ismpc.orchestrator.scenario.keys import ROBOT_NAMES, keys_markdown
from ismpc.orchestrator.scenario.types import (CommandSegment, Criteria, FootstepSpec, Problem, Push, Scenario,
                             ScenarioError)
from ismpc.orchestrator.scenario.yaml_tree import apply_override, parse_yaml

__all__ = [
    "CommandSegment", "Criteria", "FootstepSpec", "Problem", "Push", "Scenario", "ScenarioError",
    "ROBOT_NAMES", "default_com_height_m", "keys_markdown", "load_scenario", "parse_scenario",
    "validate_file", "validate_text",
]


def default_com_height_m(robot: str) -> float | None:
    """The robot's default reference CoM height in m: ismpc.robots.load_robot(robot).com_height_m,
    else the `com_height_m` of robots/<robot>/robot.yaml, else None."""
    try:
        from ismpc.robots import load_robot
    except ImportError:
        load_robot = None
    if load_robot is not None:
        try:
            value = getattr(load_robot(robot), "com_height_m", None)
        except Exception:   # a robot package that cannot load yet: fall back to its yaml
            value = None
        if value is not None:
            return float(value)
    path = Path(__file__).resolve().parents[2] / "robots" / robot / "robot.yaml"
    try:
        value = (yaml.safe_load(path.read_text()) or {}).get("com_height_m")
    except (OSError, yaml.YAMLError, AttributeError):
        return None
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else None


def _read_text(path: Path, file: str) -> tuple[str | None, list[Problem]]:
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        return None, [Problem(file, None, "", "no such file")]
    except IsADirectoryError:
        return None, [Problem(file, None, "", "is a directory, not a scenario file")]
    except OSError as exc:
        return None, [Problem(file, None, "", f"cannot read the file: {exc.strerror or exc}")]
    try:
        return data.decode("utf-8-sig"), []
    except UnicodeDecodeError as exc:
        line = data[:exc.start].count(b"\n") + 1
        return None, [Problem(file, line, "", "not a YAML text file (not valid UTF-8)")]


def _check(text: str, file: str, overrides: Iterable[str]) -> tuple[dict[str, Any], list[Problem]]:
    values, problems, _ = _check_tree(text, file, overrides)
    return values, problems


def _check_tree(text: str, file: str, overrides: Iterable[str]):
    """(values, problems, located tree with the overrides applied)."""
    root, problems = parse_yaml(text, file)
    if root is None:
        return {}, problems, None
    for override in overrides:
        problem = apply_override(root, override)
        if problem is not None:
            problems.append(problem)
    values, more = check_document(root)
    problems = problems + more
    # the file's problems by line first, then those of the --set overrides
    problems.sort(key=lambda p: (p.file != file, p.line if p.file == file and p.line else 0))
    return values, problems, root


def validate_text(text: str, file: str = "<string>",
                  overrides: Iterable[str] = ()) -> list[Problem]:
    """Every problem of a scenario given as YAML text (empty when it is valid)."""
    return _check(text, file, overrides)[1]


def validate_file(path: str | Path, overrides: Iterable[str] = ()) -> list[Problem]:
    """Every problem of a scenario file (empty when it is valid); never raises for bad input."""
    file = str(path)
    text, problems = _read_text(Path(path), file)
    return problems if text is None else validate_text(text, file, overrides)


def check_file(path: str | Path, overrides: Iterable[str] = ()) -> tuple[list[Problem], list[Problem]]:
    """(problems, warnings) of a scenario file. Warnings (scenario/reach.py: terrain the robot
    cannot take, commands beyond its speed range) are looked for only in a valid file; a plan
    that cannot be made at all (a listed footstep off the ground) is a problem."""
    from ismpc.fmus.common.errors import IsmpcError
    from ismpc.orchestrator.scenario.reach import scenario_warnings

    file, path = str(path), Path(path)
    text, problems = _read_text(path, file)
    if text is None:
        return problems, []
    values, problems, root = _check_tree(text, file, overrides)
    if problems:
        return problems, []
    try:
        return [], scenario_warnings(_build(values, path.stem, path), root, file)
    except IsmpcError as exc:
        return [Problem(file, None, "", f"the scenario cannot run: {exc}")], []


def parse_scenario(text: str, file: str = "<string>", overrides: Iterable[str] = (),
                   default_name: str = "scenario", source_path: Path | None = None) -> Scenario:
    """A Scenario from YAML text; raises ScenarioError listing every problem."""
    values, problems = _check(text, file, overrides)
    if problems:
        raise ScenarioError(problems)
    return _build(values, default_name, source_path)


def load_scenario(path: str | Path, overrides: Iterable[str] = ()) -> Scenario:
    """A Scenario from a file and `--set key.path=value` overrides; raises ScenarioError."""
    path = Path(path)
    text, problems = _read_text(path, str(path))
    if text is None:
        raise ScenarioError(problems)
    return parse_scenario(text, str(path), overrides, default_name=path.stem, source_path=path)


def _build(v: dict[str, Any], default_name: str, source_path: Path | None) -> Scenario:
    terrain = v.get("terrain", {})
    com_height_m = v.get("com_height_m")
    if com_height_m is None:
        com_height_m = default_com_height_m(v["robot"])
    command = footsteps = None
    if "command" in v:
        command = tuple(CommandSegment(**seg) for seg in v["command"])
    else:
        footsteps = tuple(FootstepSpec(**step) for step in v["footsteps"])
    return Scenario(
        name=v.get("name", default_name),
        robot=v["robot"],
        duration_s=v["duration_s"],
        seed=v.get("seed", 0),
        terrain=Terrain(
            patches=tuple(Patch(**p) for p in terrain.get("patches", ())),
            ramps=tuple(Ramp(**r) for r in terrain.get("ramps", ())),
            overhangs=tuple(Overhang(**o) for o in terrain.get("overhangs", ())),
        ),
        command=command,
        planner=dict(v.get("planner", {})),
        footsteps=footsteps,
        com_height_m=com_height_m,
        pushes=tuple(Push(**p) for p in v.get("pushes", ())),
        criteria=Criteria(**v.get("criteria", {})),
        mpc=dict(v.get("mpc", {})),
        plant=dict(v.get("plant", {})),
        source_path=source_path,
    )
