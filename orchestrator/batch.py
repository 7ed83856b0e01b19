"""Batches of scenario runs: in parallel processes, a progress line, a table and a JUnit report."""
from __future__ import annotations

import json
import sys
import time
import xml.etree.ElementTree as ET
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

from ismpc.orchestrator.scenario.types import Scenario


@dataclass(frozen=True)
class RunRequest:
    scenario: Scenario
    runs_dir: str
    plant: str
    gui: bool | None
    plots: bool
    controllers: str


def run_one(req: RunRequest) -> dict:
    """Run one scenario (in this or a worker process) and make its plots; returns the summary."""
    from ismpc.orchestrator.runner import run_scenario

    result = run_scenario(req.scenario, req.runs_dir, plant=req.plant, gui=req.gui,
                          controllers=req.controllers)
    summary = dict(result.summary)
    summary["run_dir"] = str(result.run_dir)
    if req.plots:
        try:
            from ismpc.orchestrator.log.plots import make_plots

            summary["plots"] = [str(p) for p in make_plots(result.run_dir / "log.mcap",
                                                           on_note=lambda note: None)]
        except Exception as exc:   # a plot must never hide the run's result
            summary["plots_error"] = str(exc)
    return summary


def run_batch(requests: list[RunRequest], jobs: int = 1, stream=None) -> list[dict]:
    """Run the requests, `jobs` at a time, printing progress (to stderr by default); summaries in
    request order."""
    stream = sys.stderr if stream is None else stream
    results: list[dict | None] = [None] * len(requests)
    t0 = time.perf_counter()
    if jobs <= 1 or len(requests) == 1:
        for i, req in enumerate(requests):
            print(f"[{i + 1}/{len(requests)}] running {req.scenario.name} ...", file=stream, flush=True)
            results[i] = run_one(req)
            _report(results[i], i + 1, len(requests), t0, stream)
            if results[i].get("status") == "interrupted":   # a stop request ends the batch
                print("interrupted: the remaining scenarios were not run", file=stream, flush=True)
                break
    else:
        with ProcessPoolExecutor(max_workers=jobs) as pool:
            futures = {pool.submit(run_one, req): i for i, req in enumerate(requests)}
            print(f"running {len(requests)} scenarios, {jobs} at a time ...", file=stream, flush=True)
            done = 0
            for fut in as_completed(futures):
                i = futures[fut]
                done += 1
                try:
                    results[i] = fut.result()
                except Exception as exc:   # a crashed worker is a failed run, not a crashed batch
                    results[i] = {"name": requests[i].scenario.name, "passed": False, "criteria": {},
                                  "metrics": {}, "status": "error", "reason": f"worker failed: {exc}"}
                _report(results[i], done, len(requests), t0, stream)
    return [r for r in results if r is not None]


def _report(summary: dict, done: int, total: int, t0: float, stream) -> None:
    verdict = "PASS" if summary["passed"] else "FAIL"
    print(f"[{done}/{total}] {verdict} {summary['name']} ({time.perf_counter() - t0:.0f} s elapsed)",
          file=stream, flush=True)


def failing_criterion(summary: dict) -> str:
    if summary.get("status") in ("error", "interrupted"):
        return f"{summary['status']}: {summary.get('reason', '')}"[:60]
    failed = [k for k, c in summary.get("criteria", {}).items() if not c["passed"]]
    return ", ".join(failed) if failed else ""


def format_table(summaries: list[dict]) -> str:
    header = ("name", "result", "failing criterion", "distance m", "speed m/s", "RTF")
    rows = []
    for s in summaries:
        m = s.get("metrics", {})
        rows.append((s["name"], "pass" if s["passed"] else "FAIL", failing_criterion(s) or "-",
                     _fmt(m.get("progress_m")), _fmt(m.get("max_speed_mps")), _fmt(m.get("real_time_factor"))))
    widths = [max(len(str(r[i])) for r in rows + [header]) for i in range(len(header))]
    line = lambda r: "  ".join(str(c).ljust(w) for c, w in zip(r, widths))
    return "\n".join([line(header), line(tuple("-" * w for w in widths))] + [line(r) for r in rows])


def _fmt(v) -> str:
    return "-" if v is None else f"{v:.2f}"


def write_junit(path: str | Path, summaries: list[dict]) -> None:
    suite = ET.Element("testsuite", name="ismpc", tests=str(len(summaries)),
                       failures=str(sum(not s["passed"] for s in summaries)))
    for s in summaries:
        case = ET.SubElement(suite, "testcase", classname="ismpc.scenarios", name=s["name"],
                             time=f"{s.get('metrics', {}).get('wall_time_s') or 0:.3f}")
        if not s["passed"]:
            failure = ET.SubElement(case, "failure", message=failing_criterion(s) or "failed")
            failure.text = json.dumps(s, indent=1, default=str)
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    ET.ElementTree(suite).write(path, encoding="utf-8", xml_declaration=True)
