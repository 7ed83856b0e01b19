"""JSON Schema (draft 2020-12) of scenario files, generated from the key table, for editors.

The schema covers each key's type, bounds and required keys, and that exactly
one of `command` and `footsteps` is given. Rules across values (increasing
times, intervals with low < high, patches overlapping at different heights)
are in the descriptions only; `ismpc validate` checks them all.
"""
from __future__ import annotations

from typing import Any

from ismpc.orchestrator.scenario.keys import (SCENARIO, Boolean, Integer, Interval, Key, Kind, ListOf, Number,
                            String, Table, Vector3)

SCHEMA_URI = "https://json-schema.org/draft/2020-12/schema"


def _numbers(count: int) -> dict[str, Any]:
    return {"type": "array", "items": {"type": "number"}, "minItems": count, "maxItems": count}


def kind_schema(kind: Kind) -> dict[str, Any]:
    """The JSON Schema of one value kind."""
    if isinstance(kind, Number):
        out: dict[str, Any] = {"type": "number"}
        for attr, word in (("minimum", "minimum"), ("exclusive_minimum", "exclusiveMinimum"),
                           ("exclusive_maximum", "exclusiveMaximum"), ("maximum", "maximum")):
            if getattr(kind, attr) is not None:
                out[word] = getattr(kind, attr)
        return out
    if isinstance(kind, Integer):
        return {"type": "integer"} | ({"minimum": kind.minimum} if kind.minimum is not None else {})
    if isinstance(kind, Boolean):
        return {"type": "boolean"}
    if isinstance(kind, String):
        out = {"type": "string"}
        if kind.choices is not None:
            out["enum"] = list(kind.choices)
        if kind.pattern is not None:
            out["pattern"] = kind.pattern
        return out
    if isinstance(kind, Interval):
        return _numbers(2)
    if isinstance(kind, Vector3):
        return _numbers(3)
    if isinstance(kind, ListOf):
        return {"type": "array", "items": table_schema(kind.item), "minItems": kind.min_items}
    return table_schema(kind)


def _key_schema(key: Key) -> dict[str, Any]:
    out = kind_schema(key.kind)
    if not key.required:   # null means the default
        types = out["type"]
        out["type"] = [types, "null"]
    default = "" if key.required or not key.default else f" (default: {key.default})"
    return {"description": key.doc + default} | out


def table_schema(table: Table) -> dict[str, Any]:
    """An object schema with every key of the table and no others."""
    out: dict[str, Any] = {
        "type": "object",
        "properties": {key.name: _key_schema(key) for key in table.keys},
        "additionalProperties": False,
    }
    required = [key.name for key in table.keys if key.required]
    if required:
        out["required"] = required
    return out


def scenario_json_schema() -> dict[str, Any]:
    """The JSON Schema of a scenario file (SCENARIOS.md), draft 2020-12."""
    schema = {
        "$schema": SCHEMA_URI,
        "title": "ismpc scenario",
        "description": "A world, a gait (a velocity command or explicit footsteps), pushes and "
                       "pass criteria for one IS-MPC run. Units are in the key names.",
    } | table_schema(SCENARIO)
    schema["oneOf"] = [
        {"required": [name], "properties": {name: {"type": "array"}}}
        for name in ("command", "footsteps")
    ]
    return schema
