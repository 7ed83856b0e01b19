"""Batches of scenario runs: in parallel processes, a progress line, a table and a JUnit report."""
from __future__ import annotations

import contextlib
import json
import multiprocessing
import sys
import time
import xml.etree.ElementTree as ET
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

from ismpc.orchestrator.progress import ProgressCallback, ProgressLines, QueueDrain, queue_callback
from ismpc.orchestrator.scenario.types import Scenario


@dataclass(frozen=True)
class RunRequest:
    scenario: Scenario
    runs_dir: str
    plant: str
    gui: bool | None
    plots: bool
    controllers: str
    video: bool = False     # render runs/<name>/video.mp4 after the run (orchestrator/video)


def run_one(req: RunRequest, on_progress: ProgressCallback | None = None) -> dict:
    """Run one scenario (in this or a worker process) and make its plots; returns the summary.
    on_progress(simulated s, duration s) is called as the run goes."""
    from ismpc.orchestrator.runner import run_scenario

    result = run_scenario(req.scenario, req.runs_dir, plant=req.plant, gui=req.gui,
                          controllers=req.controllers, on_progress=on_progress)
    summary = dict(result.summary)
    summary["run_dir"] = str(result.run_dir)
    if req.plots:
        try:
            from ismpc.orchestrator.log.plots import make_plots

            summary["plots"] = [str(p) for p in make_plots(result.run_dir / "log.mcap",
                                                           on_note=lambda note: None)]
        except Exception as exc:   # a plot must never hide the run's result
            summary["plots_error"] = str(exc)
    if req.video and summary.get("status") != "interrupted":
        summary.update(_video(result.run_dir, req.scenario.name))
    return summary


def _video(run_dir: Path, name: str) -> dict:
    """{"video": path} of the run's video, or {"video_error": why} (also on stderr): a video
    must never hide the run's result."""
    try:
        from ismpc.orchestrator.video import make_video

        return {"video": str(make_video(run_dir / "log.mcap", run_dir / "video.mp4", on_note=lambda note: None))}
    except Exception as exc:
        print(f"ismpc run: {name}: no video: {type(exc).__name__}: {exc}", file=sys.stderr, flush=True)
        return {"video_error": f"{type(exc).__name__}: {exc}"}


def _run_in_worker(req: RunRequest, index: int, reports) -> dict:
    """run_one in a worker process, its progress sent to the batch's queue (None: none)."""
    return run_one(req, None if reports is None else queue_callback(reports, index, req.scenario.name))


def run_batch(requests: list[RunRequest], jobs: int = 1, stream=None,
              live: bool | None = None, executor: str = "local") -> list[dict]:
    """Run the requests, `jobs` at a time, printing progress (to stderr by default); summaries in
    request order. live: a line per running scenario (None: when the stream is a terminal).
    executor: local (this process pool), dask or dask://HOST:PORT (orchestrator/executors.py)."""
    stream = sys.stderr if stream is None else stream
    results: list[dict | None] = [None] * len(requests)
    lines = ProgressLines(stream, live)
    t0 = time.perf_counter()
    if executor != "local":
        from ismpc.orchestrator.executors import parse_executor, run_batch_dask

        try:
            return run_batch_dask(requests, jobs, parse_executor(executor), lines, t0)
        finally:
            lines.close()
    if jobs <= 1 or len(requests) == 1:
        for i, req in enumerate(requests):
            lines.print(f"[{i + 1}/{len(requests)}] running {req.scenario.name} ...")
            try:
                results[i] = run_one(req, lines.callback(i, req.scenario.name))
            finally:
                lines.finish(i)
            _report(results[i], i + 1, len(requests), t0, lines)
            if results[i].get("status") == "interrupted":   # a stop request ends the batch
                lines.print("interrupted: the remaining scenarios were not run")
                break
    else:
        with contextlib.ExitStack() as stack:
            reports = None
            if lines.enabled:   # workers report progress through a managed queue
                reports = stack.enter_context(multiprocessing.Manager()).Queue()
                stack.enter_context(QueueDrain(reports, lines))
            pool = stack.enter_context(ProcessPoolExecutor(max_workers=jobs))
            futures = {pool.submit(_run_in_worker, req, i, reports): i for i, req in enumerate(requests)}
            lines.print(f"running {len(requests)} scenarios, {jobs} at a time ...")
            done = 0
            for fut in as_completed(futures):
                i = futures[fut]
                done += 1
                try:
                    results[i] = fut.result()
                except Exception as exc:   # a crashed worker is a failed run, not a crashed batch
                    results[i] = {"name": requests[i].scenario.name, "passed": False, "criteria": {},
                                  "metrics": {}, "status": "error", "reason": f"worker failed: {exc}"}
                lines.finish(i)
                _report(results[i], done, len(requests), t0, lines)
    lines.close()
    return [r for r in results if r is not None]


def _report(summary: dict, done: int, total: int, t0: float, lines: ProgressLines) -> None:
    verdict = "PASS" if summary["passed"] else "FAIL"
    lines.print(f"[{done}/{total}] {verdict} {summary['name']} ({time.perf_counter() - t0:.0f} s elapsed)")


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
