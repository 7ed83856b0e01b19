"""Terrain and footstep lists as text, for the planner FMU's String parameters.

The text is YAML or JSON (JSON is YAML) with the keys of the scenario file's
`terrain` and `footsteps` sections (SCENARIOS.md): patches {x_m, y_m, z_m},
ramps {x_m, y_m, z_m, slope_deg}, overhangs {x_m, y_m, z_m: [bottom, top]}. An
empty text is flat ground at z = 0, or no explicit footsteps.
"""
from __future__ import annotations

import json
from typing import Any

import yaml

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.common.terrain import Overhang, Patch, Ramp, Terrain

_KEYS = {"patches": ("x_m", "y_m", "z_m"), "ramps": ("x_m", "y_m", "z_m", "slope_deg"),
         "overhangs": ("x_m", "y_m", "z_m")}
_PAIRS = {"patches": ("x_m", "y_m"), "ramps": ("x_m", "y_m"), "overhangs": ("x_m", "y_m", "z_m")}
_CLASSES = {"patches": Patch, "ramps": Ramp, "overhangs": Overhang}


def _load(text: str, what: str) -> Any:
    try:
        return yaml.safe_load(text) if text.strip() else None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{what}: not valid YAML or JSON: {exc}") from None


def _entry(kind: str, i: int, item: Any):
    where = f"terrain.{kind}[{i}]"
    if not isinstance(item, dict):
        raise ConfigError(f"{where}: expected a mapping with keys {', '.join(_KEYS[kind])}")
    unknown = sorted(set(item) - set(_KEYS[kind]))
    missing = [k for k in _KEYS[kind] if k not in item]
    if unknown or missing:
        raise ConfigError(f"{where}: unknown keys {unknown}, missing keys {missing}; "
                          f"expected {', '.join(_KEYS[kind])}")
    values = {}
    try:
        for k in _KEYS[kind]:
            if k in _PAIRS[kind]:
                lo, hi = (float(x) for x in item[k])
                if not lo < hi:
                    raise ConfigError(f"{where}.{k}: [{lo}, {hi}] must be an increasing interval")
                values[k] = (lo, hi)
            else:
                values[k] = float(item[k])
    except (TypeError, ValueError):
        raise ConfigError(f"{where}: {item!r} has a value of the wrong type (numbers; "
                          f"{', '.join(_PAIRS[kind])} as [min, max])") from None
    return _CLASSES[kind](**values)


def terrain_from_text(text: str) -> Terrain:
    """The Terrain described by a YAML/JSON mapping; ConfigError names the bad entry."""
    data = _load(text, "terrain")
    if data is None:
        return Terrain()
    if not isinstance(data, dict):
        raise ConfigError("terrain: expected a mapping with keys patches, ramps, overhangs")
    unknown = sorted(set(data) - set(_KEYS))
    if unknown:
        raise ConfigError(f"terrain: unknown keys {unknown}; valid: {', '.join(_KEYS)}")
    parts = {}
    for kind in _KEYS:
        items = data.get(kind) or []
        if not isinstance(items, list):
            raise ConfigError(f"terrain.{kind}: expected a list")
        parts[kind] = tuple(_entry(kind, i, item) for i, item in enumerate(items))
    return Terrain(**parts)


def terrain_to_text(terrain: Terrain) -> str:
    """JSON text of a Terrain, readable by terrain_from_text."""
    out: dict[str, list] = {}
    for kind, objs in (("patches", terrain.patches), ("ramps", terrain.ramps),
                       ("overhangs", terrain.overhangs)):
        if objs:
            out[kind] = [{k: list(getattr(o, k)) if k in _PAIRS[kind] else getattr(o, k)
                          for k in _KEYS[kind]} for o in objs]
    return json.dumps(out)


def footsteps_from_text(text: str) -> list[dict[str, Any]]:
    """The explicit footstep list (scenario `footsteps` entries) of a YAML/JSON list; [] if empty."""
    data = _load(text, "footsteps")
    if data is None:
        return []
    if not isinstance(data, list) or not all(isinstance(x, dict) for x in data):
        raise ConfigError("footsteps: expected a list of mappings such as "
                          "{x_m: 0.15, y_m: -0.09, single_support_s: 0.5, transition_s: 0.2, mode: walk}")
    return data
