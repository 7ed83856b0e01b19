"""Scenario files (SCENARIOS.md): the key table, YAML with locations, checks, types, criteria.

load.py is the entry point (load, validate, override with `--set`); keys.py is the one table of
keys that drives the checks (check.py), the JSON Schema (schema.py) and the README. criteria.py
judges a recorded run against a scenario's criteria. May import ismpc.fmus.common, the planner's
and the MPC's parameter types, and ismpc.robots; never the co-simulation, the plant or the log.
"""
