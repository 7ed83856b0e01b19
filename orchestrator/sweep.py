"""Top running speed: HRP-4 on flat ground commanded to ever faster speeds, 10 m each.

Each speed is one scenario (built as YAML text and checked by the scenario loader like any
file): the robot walks at 0.3 m/s for WALK_S, then the command steps to the speed under test,
which makes the velocity-driven planner (paper section 6) run once L = v T exceeds L_max. The
run passes when the robot covers DISTANCE_M without falling; the top speed is the highest
commanded speed that passes with every slower speed of the sweep passing too.
"""
from __future__ import annotations

from dataclasses import dataclass

DISTANCE_M = 10.0
WALK_S = 2.0            # walking at WALK_MPS before the command step
WALK_MPS = 0.3
MARGIN_S = 3.0          # time allowed beyond WALK_S + DISTANCE_M / v
DEFAULT_SPEEDS_MPS = (0.8, 1.0, 1.15, 1.25, 1.4, 1.6, 1.8, 2.0)


def sweep_scenario_yaml(speed_mps: float, robot: str = "hrp4") -> str:
    """The scenario of one sweep speed: flat ground, walk then run at speed_mps."""
    if not speed_mps > 0.0:
        raise ValueError(f"sweep speeds must be positive, got {speed_mps}")
    duration_s = WALK_S + DISTANCE_M / speed_mps + MARGIN_S
    return (f"name: top_speed_{speed_mps:.2f}mps\n"
            f"robot: {robot}\n"
            f"duration_s: {duration_s:.2f}\n"
            "com_height_m: 0.70\n"
            "command:\n"
            f"  - {{t_s: 0.0, vx_mps: {WALK_MPS}}}\n"
            f"  - {{t_s: {WALK_S}, vx_mps: {speed_mps}}}\n"
            "criteria:\n"
            "  no_fall: true\n"
            f"  min_progress_m: {DISTANCE_M}\n")


@dataclass(frozen=True)
class SweepResult:
    rows: list[dict]                 # one per speed: speed_mps, passed, progress_m, fell_at_s, ...
    top_speed_mps: float | None      # None: the slowest speed already failed


def sweep_result(speeds_mps: list[float], summaries: list[dict]) -> SweepResult:
    """Rows of the sweep from the run summaries (same order as the speeds) and its top speed."""
    rows, top = [], None
    prefix_passed = True
    for v, s in sorted(zip(speeds_mps, summaries), key=lambda vs: vs[0]):
        m = s.get("metrics", {})
        passed = bool(s.get("passed"))
        rows.append({"speed_mps": v, "passed": passed, "progress_m": m.get("progress_m"),
                     "max_speed_mps": m.get("max_speed_mps"), "fell_at_s": m.get("fell_at_s"),
                     "status": s.get("status"), "reason": s.get("reason", ""),
                     "run_dir": s.get("run_dir")})
        prefix_passed = prefix_passed and passed
        if prefix_passed:
            top = v
    return SweepResult(rows, top)


def format_sweep(result: SweepResult) -> str:
    head = ("command m/s", "result", "progress m", "max speed m/s", "fell at s")
    lines = ["  ".join(f"{h:>14s}" for h in head)]
    for r in result.rows:
        cells = (f"{r['speed_mps']:.2f}", "pass" if r["passed"] else "fail",
                 _num(r["progress_m"]), _num(r["max_speed_mps"]), _num(r["fell_at_s"]))
        lines.append("  ".join(f"{c:>14s}" for c in cells))
    top = result.top_speed_mps
    lines.append(f"top speed over {DISTANCE_M:g} m without a fall: "
                 + (f"{top:.2f} m/s" if top is not None else "none of the speeds tried"))
    return "\n".join(lines)


def _num(v) -> str:
    return "-" if v is None else f"{v:.2f}"
