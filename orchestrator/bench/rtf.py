"""Real-time factor of a walking run in PyBullet, through the FMUs and with the cores in-process
(the "cosim" section of `ismpc bench`)."""
from __future__ import annotations

import tempfile

from ismpc.orchestrator.scenario.default import DEFAULT_SCENARIO_YAML

WALK_S = 4.0


def walking_rtf_rows(opts) -> list[dict]:
    """One row per controller route: the default HRP-4 walk for WALK_S simulated seconds (only
    when hrp4 is among the benchmarked robots)."""
    if "hrp4" not in opts.robots:
        return []
    from ismpc.orchestrator.runner import run_scenario
    from ismpc.orchestrator.scenario.load import parse_scenario

    scenario = parse_scenario(DEFAULT_SCENARIO_YAML, "<default scenario>",
                              [f"duration_s={WALK_S}", "criteria.min_progress_m=null"],
                              default_name="hrp4-walk-flat")
    rows = []
    for controllers in ("fmu", "inprocess"):
        if opts.progress is not None:
            opts.progress(f"cosim hrp4: {WALK_S:g} s walking run in PyBullet, controllers {controllers}")
        with tempfile.TemporaryDirectory() as tmp:
            s = run_scenario(scenario, tmp, plant="pybullet", controllers=controllers).summary
        m = s["metrics"]
        rows.append({"robot": "hrp4", "kind": f"walking_run_{controllers}", "solver": "proxqp",
                     "ticks": int(round(m["sim_time_s"] / 0.01)), "sim_time_s": m["sim_time_s"],
                     "wall_time_s": m["wall_time_s"], "real_time_factor": m["real_time_factor"],
                     "median_ms": 1e3 * m["wall_time_s"] / max(m["sim_time_s"] / 0.01, 1),
                     "passed": s["passed"]})
    return rows
