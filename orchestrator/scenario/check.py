"""Check a located scenario tree against the key table and the cross-key rules of SCENARIOS.md.

`check_document(root)` returns the plain values (dicts, lists, floats) and
every problem found; it never stops at the first one. Values that fail a
check are left out of the returned dicts, so later rules skip them.
"""
from __future__ import annotations

import difflib
import math
import re
from typing import Any

from ismpc.orchestrator.scenario.keys import (SCENARIO, Boolean, Integer, Interval, Kind, ListOf, Number, String,
                            Table, Vector3)
from ismpc.orchestrator.scenario.types import Problem
from ismpc.orchestrator.scenario.timing import timing_problems
from ismpc.orchestrator.scenario.yaml_tree import Invalid, Node, Origin, describe, format_key_path

BAD = object()   # a value that failed its check (already reported)
_OVERLAP_EPS_M = 1e-9


def did_you_mean(word: str, choices: list[str] | tuple[str, ...]) -> str:
    """`; did you mean 'x'?` for the closest choice, or '' when nothing is close."""
    match = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f"; did you mean {match[0]!r}?" if match else ""


class _Checker:
    def __init__(self) -> None:
        self.problems: list[Problem] = []

    def report(self, origin: Origin, path: str, message: str) -> None:
        self.problems.append(Problem(origin.file, origin.line, path, message))

    def check(self, node: Node, kind: Kind, path: str) -> Any:
        if isinstance(node.value, Invalid):
            return BAD   # unreadable YAML value, already reported
        method = getattr(self, f"_{type(kind).__name__.lower()}")
        return method(node, kind, path)

    def _number(self, node: Node, kind: Number, path: str) -> Any:
        v = node.value
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            self.report(node.origin, path, f"expected a number, got {describe(v)}")
            return BAD
        try:
            x = float(v)
        except OverflowError:   # an integer beyond the float range
            x = math.inf
        if not math.isfinite(x):
            self.report(node.origin, path, f"expected a finite number, got {describe(v)[:40]}")
            return BAD
        rules = [(kind.minimum, lambda b: x >= b, ">="),
                 (kind.exclusive_minimum, lambda b: x > b, ">"),
                 (kind.exclusive_maximum, lambda b: x < b, "<"),
                 (kind.maximum, lambda b: x <= b, "<=")]
        if any(b is not None and not ok(b) for b, ok, _ in rules):
            limits = " and ".join(f"{op} {b:g}" for b, _, op in rules if b is not None)
            self.report(node.origin, path, f"must be {limits}, got {v!r}")
            return BAD
        return x

    def _integer(self, node: Node, kind: Integer, path: str) -> Any:
        v = node.value
        if isinstance(v, bool) or not isinstance(v, int):
            self.report(node.origin, path, f"expected an integer, got {describe(v)}")
            return BAD
        if kind.minimum is not None and v < kind.minimum:
            self.report(node.origin, path, f"must be >= {kind.minimum}, got {v}")
            return BAD
        return v

    def _boolean(self, node: Node, kind: Boolean, path: str) -> Any:
        if not isinstance(node.value, bool):
            self.report(node.origin, path, f"expected true or false, got {describe(node.value)}")
            return BAD
        return node.value

    def _string(self, node: Node, kind: String, path: str) -> Any:
        v = node.value
        if not isinstance(v, str):
            self.report(node.origin, path, f"expected a string, got {describe(v)}")
            return BAD
        if kind.choices is not None and v not in kind.choices:
            self.report(node.origin, path, f"unknown {kind.what} {v!r}"
                        f"{did_you_mean(v, kind.choices)} (valid: {', '.join(kind.choices)})")
            return BAD
        if kind.pattern is not None and not re.fullmatch(kind.pattern.strip("^$"), v):
            self.report(node.origin, path, f"invalid {kind.what} {v!r}: use letters, digits, "
                        f"'.', '_' and '-', starting with a letter or digit")
            return BAD
        return v

    def _numbers(self, node: Node, count: int, what: str, path: str) -> Any:
        if not node.is_list or len(node.value) != count:
            got = (f"a list of {len(node.value)}" if node.is_list else describe(node.value))
            self.report(node.origin, path, f"expected {what}, got {got}")
            return BAD
        values = [self.check(item, Number(), f"{path}[{i}]") for i, item in enumerate(node.value)]
        return BAD if any(v is BAD for v in values) else tuple(values)

    def _interval(self, node: Node, kind: Interval, path: str) -> Any:
        values = self._numbers(node, 2, "an interval [low, high] of two numbers", path)
        if values is not BAD and not values[0] < values[1]:
            self.report(node.origin, path, f"reversed or empty interval [{values[0]:g}, "
                        f"{values[1]:g}]: low must be < high")
            return BAD
        return values

    def _vector3(self, node: Node, kind: Vector3, path: str) -> Any:
        return self._numbers(node, 3, "a 3-vector [x, y, z] of numbers", path)

    def _table(self, node: Node, kind: Table, path: str) -> Any:
        if not node.is_mapping:
            self.report(node.origin, path,
                        f"expected a mapping of keys, got {describe(node.value)}")
            return BAD
        out: dict[str, Any] = {}
        prefix = f"{path}." if path else ""
        for name, child in node.value.items():
            key = kind.get(name)
            if key is None:
                hint = (did_you_mean(name, kind.names())
                        or f"; valid keys: {', '.join(kind.names())}")
                self.report(node.key_origins[name], prefix + name, f"unknown key {name!r}{hint}")
            elif child.value is None:
                continue   # null means the default; a required null is reported below
            else:
                value = self.check(child, key.kind, prefix + name)
                if value is not BAD:
                    out[name] = value
        for key in kind.keys:
            if key.required and name_missing(node, key.name):
                where = node.key_origins.get(key.name, node.origin)
                self.report(where, prefix + key.name, "required key is missing" if
                            key.name not in node.value else "required, got null")
        return out

    def _listof(self, node: Node, kind: ListOf, path: str) -> Any:
        if not node.is_list:
            self.report(node.origin, path, f"expected a list, got {describe(node.value)}")
            return BAD
        if len(node.value) < kind.min_items:
            self.report(node.origin, path, f"needs at least {kind.min_items} entry")
            return BAD
        return [self.check(item, kind.item, f"{path}[{i}]") for i, item in enumerate(node.value)]


def name_missing(node: Node, name: str) -> bool:
    return name not in node.value or node.value[name].value is None


def node_at(root: Node, tokens: list[str | int]) -> Node:
    """The deepest existing node along a path (the root when nothing matches)."""
    cur = root
    for tok in tokens:
        if isinstance(tok, str) and cur.is_mapping and tok in cur.value:
            cur = cur.value[tok]
        elif isinstance(tok, int) and cur.is_list and 0 <= tok < len(cur.value):
            cur = cur.value[tok]
        else:
            break
    return cur


def check_document(root: Node) -> tuple[dict[str, Any], list[Problem]]:
    """All problems of one document (key table and cross-key rules) and its checked values."""
    checker = _Checker()
    if not root.is_mapping:
        checker.report(root.origin, "", "the document must be a mapping of keys (robot, "
                       f"duration_s, command, ...), got {describe(root.value)}")
        return {}, checker.problems
    values = checker.check(root, SCENARIO, "")
    _check_gait_source(root, values, checker)
    _check_command_times(root, values, checker)
    _check_patch_overlaps(root, values, checker)
    _check_mpc(root, values, checker)
    _check_timing(root, values, checker)
    return values, checker.problems


def _check_gait_source(root: Node, values: dict, checker: _Checker) -> None:
    given = [k for k in ("command", "footsteps") if not name_missing(root, k)]
    if len(given) == 2:
        later = max(given, key=lambda k: root.key_origins[k].line or 0)
        checker.report(root.key_origins[later], later, "`command` and `footsteps` are both given;"
                       " the gait comes from exactly one of them: remove one")
    elif not given:
        checker.report(root.origin, "", "neither `command` nor `footsteps` is given; the gait "
                       "comes from exactly one of them")
    crit = values.get("criteria", {})
    if "max_speed_error_mps" in crit and given == ["footsteps"]:
        checker.report(node_at(root, ["criteria", "max_speed_error_mps"]).origin,
                       "criteria.max_speed_error_mps", "needs a `command` (the commanded vx); "
                       "this scenario uses `footsteps`")


def _check_command_times(root: Node, values: dict, checker: _Checker) -> None:
    previous = None
    for i, seg in enumerate(values.get("command") or []):
        t_s = seg.get("t_s") if isinstance(seg, dict) else None
        if t_s is None:
            continue
        if previous is not None and not t_s > previous[1]:
            checker.report(node_at(root, ["command", i, "t_s"]).origin, f"command[{i}].t_s",
                           f"times must increase: {t_s:g} s is not after command[{previous[0]}]"
                           f".t_s = {previous[1]:g} s")
        previous = (i, t_s)


def _check_patch_overlaps(root: Node, values: dict, checker: _Checker) -> None:
    patches = [(i, p) for i, p in enumerate(values.get("terrain", {}).get("patches") or [])
               if isinstance(p, dict) and {"x_m", "y_m", "z_m"} <= p.keys()]
    for n, (j, b) in enumerate(patches):
        for i, a in patches[:n]:
            dx = min(a["x_m"][1], b["x_m"][1]) - max(a["x_m"][0], b["x_m"][0])
            dy = min(a["y_m"][1], b["y_m"][1]) - max(a["y_m"][0], b["y_m"][0])
            if dx > _OVERLAP_EPS_M and dy > _OVERLAP_EPS_M and a["z_m"] != b["z_m"]:
                first = node_at(root, ["terrain", "patches", i]).origin.line
                checker.report(node_at(root, ["terrain", "patches", j]).origin,
                               f"terrain.patches[{j}]", f"overlaps terrain.patches[{i}] (line "
                               f"{first}) in x-y at a different height ({b['z_m']:g} m vs "
                               f"{a['z_m']:g} m); make patches only touch, or give them one height")


def _check_mpc(root: Node, values: dict, checker: _Checker) -> None:
    """Overrides must name an installed solver and make valid MpcParams for the robot."""
    overrides = values.get("mpc") or {}
    if "solver" in overrides:
        name, solvers = overrides["solver"], installed_solvers()
        if name not in solvers:
            checker.report(node_at(root, ["mpc", "solver"]).origin, "mpc.solver",
                           f"unknown or not installed QP solver {name!r}"
                           f"{did_you_mean(name, solvers)} (installed: {', '.join(solvers)})")
            return
    if (not overrides or values.get("robot") is None
            or any(p.key_path.startswith("mpc") for p in checker.problems)):
        return
    try:
        robot_mpc_params(values["robot"]).with_overrides(overrides)
    except Exception as exc:   # any rejection by MpcParams is a problem of the file, not a crash
        checker.report(node_at(root, ["mpc"]).origin, "mpc", str(exc))


def _check_timing(root: Node, values: dict, checker: _Checker) -> None:
    """Control period and pushes in whole physics steps (scenario/timing.py)."""
    if any(p.key_path.startswith(("mpc", "plant", "pushes")) for p in checker.problems):
        return

    def robot_delta_s(robot: str) -> float | None:
        try:
            return robot_mpc_params(robot).delta_s
        except Exception:   # unknown robot: reported by the key table
            return None
    for tokens, message in timing_problems(values, robot_delta_s):
        checker.report(node_at(root, tokens).origin, format_key_path(tokens), message)


def robot_mpc_params(robot: str):
    """The robot's MpcParams: from ismpc.robots.load_robot when it loads, else the paper's table."""
    try:
        from ismpc.robots import load_robot
        return load_robot(robot).mpc_params()
    except Exception:   # robot package unavailable or incomplete: the built-in defaults
        from ismpc.fmus.mpc.params import DEFAULT_MPC
        return DEFAULT_MPC[robot]


def installed_solvers() -> list[str]:
    """QP solvers the MPC can use here: proxqp (own workspace) plus qpsolvers' available ones."""
    try:
        import qpsolvers
        names = set(qpsolvers.available_solvers)
    except Exception:   # qpsolvers missing or broken: only the built-in name is known
        names = set()
    return sorted(names | {"proxqp"})
