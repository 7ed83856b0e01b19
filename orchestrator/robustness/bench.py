"""A robustness bench: FILE x perturbation runs, their pass rates, the table and the JSON.

expand() loads every file under every perturbation (all of them first: a bad file or a
perturbation a file cannot take is invalid input, and nothing runs). Each run's scenario is
renamed <scenario>--<perturbation>, so the run directories of one file do not collide.
aggregate() turns the runs' summaries into the report `ismpc robustness --json` prints.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

from ismpc.orchestrator.robustness.perturbations import Perturbation
from ismpc.orchestrator.scenario.load import ScenarioError, load_scenario
from ismpc.orchestrator.scenario.types import Scenario

SEPARATOR = "--"   # <scenario>--<perturbation>: '-' is allowed in scenario names, '--' marks the split


@dataclass(frozen=True)
class BenchRun:
    """One run of the bench: the file's scenario name, the perturbation, the perturbed scenario."""

    scenario: str
    perturbation: str
    run_scenario: Scenario


def expand(files: list[str], perturbations: list[Perturbation],
           overrides: list[str] | tuple[str, ...] = ()) -> tuple[list[BenchRun], list[str]]:
    """(runs in file order then perturbation order, problems). overrides (the user's `--set`)
    apply before each perturbation's own. Any problem: the bench must not run."""
    runs: list[BenchRun] = []
    problems: list[str] = []
    seen: dict[str, str] = {}
    for path in files:
        try:
            base = load_scenario(path, overrides)
        except ScenarioError as exc:
            problems.extend(str(p) for p in exc.problems)
            continue
        if base.name in seen:
            problems.append(f"{path}: scenario name {base.name!r} is also {seen[base.name]}'s: their runs "
                            f"would collide in <out>/{base.name}{SEPARATOR}*; give them distinct `name:` keys")
            continue
        seen[base.name] = path
        chosen = [p for p in perturbations if base.pushes or not p.needs_pushes]
        if not chosen:
            problems.append(f"{path}: none of the perturbations asked for applies (they move pushes and "
                            f"the file has none)")
            continue
        for p in chosen:
            try:
                s = load_scenario(path, [*overrides, *p.overrides])
            except ScenarioError as exc:
                problems.extend(f"perturbation {p.name}: {q}" for q in exc.problems)
                continue
            runs.append(BenchRun(base.name, p.name, replace(s, name=f"{base.name}{SEPARATOR}{p.name}")))
    return runs, problems


def run_record(run: BenchRun, summary: dict) -> dict:
    """One entry of the report's "runs"."""
    metrics = summary.get("metrics") or {}
    return {"scenario": run.scenario, "perturbation": run.perturbation, "passed": bool(summary.get("passed")),
            "fell_at_s": metrics.get("fell_at_s"), "progress_m": metrics.get("progress_m"),
            "status": summary.get("status")}


def _rate(records: list[dict]) -> float:
    return sum(r["passed"] for r in records) / len(records) if records else 0.0


def aggregate(records: list[dict], min_pass_rate: float) -> dict:
    """The report: the runs, the overall pass rate, the rate of each scenario and of each
    perturbation (in first-seen order), and whether every scenario reaches min_pass_rate."""
    scenarios = list(dict.fromkeys(r["scenario"] for r in records))
    perturbations = list(dict.fromkeys(r["perturbation"] for r in records))
    by_scenario = {s: _rate([r for r in records if r["scenario"] == s]) for s in scenarios}
    by_perturbation = {p: _rate([r for r in records if r["perturbation"] == p]) for p in perturbations}
    below = [s for s, rate in by_scenario.items() if rate < min_pass_rate]
    return {"runs": records, "pass_rate": _rate(records), "by_scenario": by_scenario,
            "by_perturbation": by_perturbation, "min_pass_rate": min_pass_rate,
            "passed": bool(records) and not below}


def exit_code(report: dict) -> int:
    """0 when every scenario reaches the report's min_pass_rate, else 1."""
    return 0 if report["passed"] else 1


def _cell(record: dict | None) -> str:
    if record is None:
        return "-"
    if record["passed"]:
        return "pass"
    if record.get("fell_at_s") is not None:
        return f"FAIL fell {record['fell_at_s']:.2f} s"
    return "ERROR" if record.get("status") == "error" else "FAIL"


def format_report(report: dict) -> str:
    """Perturbations down, scenarios across, each one's pass rate at the end of its row or column;
    then the overall rate and the scenarios below the minimum ("-": not run, the file has no pushes)."""
    scenarios, perturbations = list(report["by_scenario"]), list(report["by_perturbation"])
    cells = {(r["scenario"], r["perturbation"]): r for r in report["runs"]}
    header = ("perturbation", *scenarios, "pass rate")
    rows = [(p, *(_cell(cells.get((s, p))) for s in scenarios), f"{report['by_perturbation'][p]:.2f}")
            for p in perturbations]
    rows.append(("pass rate", *(f"{report['by_scenario'][s]:.2f}" for s in scenarios), f"{report['pass_rate']:.2f}"))
    widths = [max(len(str(r[i])) for r in rows + [header]) for i in range(len(header))]
    line = lambda r: "  ".join(str(c).ljust(w) for c, w in zip(r, widths)).rstrip()
    out = [line(header), line(tuple("-" * w for w in widths))] + [line(r) for r in rows[:-1]]
    out += [line(tuple("-" * w for w in widths)), line(rows[-1]), ""]
    n, passed = len(report["runs"]), sum(r["passed"] for r in report["runs"])
    below = [f"{s} ({rate:.2f})" for s, rate in report["by_scenario"].items() if rate < report["min_pass_rate"]]
    out.append(f"overall pass rate {report['pass_rate']:.2f} ({passed}/{n} runs); "
               + (f"below --min-pass-rate {report['min_pass_rate']:g}: {', '.join(below)}" if below
                  else f"every scenario reaches --min-pass-rate {report['min_pass_rate']:g}"))
    return "\n".join(out)
