"""--executor: the Dask executor (a LocalCluster, or a scheduler by address) gives the same
summaries in the same order as the local process pool, and a worker killed mid-run gives that
run an error summary, not a lost batch."""
from __future__ import annotations

import json
import os
import signal
import threading
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

pytest.importorskip("distributed")

from ismpc.cli.main import main
from ismpc.orchestrator import executors
from ismpc.orchestrator.batch import RunRequest, run_batch
from ismpc.orchestrator.executors import parse_executor
from ismpc.orchestrator.scenario.load import load_scenario

ROOT = Path(__file__).resolve().parents[1]
FILES = [str(ROOT / "scenarios" / "paper" / "walk_variable_height.yaml"),
         str(ROOT / "scenarios" / "paper" / "run_flat.yaml")]


def test_parse_executor():
    assert parse_executor("local") is None
    assert parse_executor("dask") == ""
    assert parse_executor("dask://10.0.0.5:8786") == "tcp://10.0.0.5:8786"
    assert parse_executor("dask://tls://sched:8786") == "tls://sched:8786"
    for bad in ("ray", "dask://", "dask:10.0.0.5:8786", ""):
        with pytest.raises(ValueError):
            parse_executor(bad)


@pytest.mark.parametrize("command", ["run", "robustness"])
def test_an_unknown_executor_is_invalid_input(command, tmp_path):
    with pytest.raises(SystemExit) as exc:
        main([command, FILES[0], "--plant", "model", "--out", str(tmp_path), "--executor", "ray"])
    assert exc.value.code == 2
    assert not any(tmp_path.iterdir())


def test_an_unreachable_scheduler_is_invalid_input(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(executors, "CONNECT_TIMEOUT", "2s")
    code = main(["run", FILES[0], "--plant", "model", "--out", str(tmp_path / "out"),
                 "--executor", "dask://127.0.0.1:9"])
    assert code == 2
    assert "cannot reach the Dask scheduler at tcp://127.0.0.1:9" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def _batch(tmp_path, capsys, executor: str, out: str) -> tuple[int, list[dict], ET.Element, str]:
    """test_cli_run_smoke's batch test, with an executor."""
    junit = tmp_path / f"{out}.xml"
    code = main(["run", *FILES, "--plant", "model", "--jobs", "2", "--out", str(tmp_path / out), "--no-plots",
                 "--set", "duration_s=3", "--set", "criteria.min_progress_m=0.1", "--json",
                 "--junit", str(junit), "--executor", executor])
    captured = capsys.readouterr()
    return code, json.loads(captured.out), ET.parse(junit).getroot(), captured.err


def test_dask_local_cluster_passes_the_pool_batch_test_with_the_same_results(tmp_path, capsys):
    pool = _batch(tmp_path, capsys, "local", "pool")
    dask = _batch(tmp_path, capsys, "dask", "dask")
    for code, summaries, suite, _ in (pool, dask):
        assert [s["name"] for s in summaries] == ["walk_variable_height", "run_flat"]
        assert suite.get("tests") == "2"
        failed = [s["name"] for s in summaries if not s["passed"]]
        assert int(suite.get("failures")) == len(failed)
        assert {c.get("name") for c in suite.iter("testcase") if c.find("failure") is not None} == set(failed)
        assert code == (1 if failed else 0)
    assert pool[0] == dask[0]
    for a, b in zip(pool[1], dask[1]):
        assert a["passed"] == b["passed"] and a["status"] == b["status"]
        assert a["metrics"]["progress_m"] == pytest.approx(b["metrics"]["progress_m"], abs=1e-12)
        assert a["criteria"] == b["criteria"]
        assert Path(b["run_dir"]).parent == tmp_path / "dask"
    # the same progress lines: one [k/2] PASS|FAIL line per run
    for err in (pool[3], dask[3]):
        assert sum(line.startswith(("[1/2] ", "[2/2] ")) for line in err.splitlines()) == 2
    assert "local Dask cluster of 2 workers" in dask[3]


def test_a_killed_worker_gives_an_error_summary_not_a_lost_batch(tmp_path):
    """A scheduler that allows no worker failure (Dask's default re-runs the task up to 3 times):
    the worker running the long run is killed mid-run; the batch still returns both summaries."""
    import dask
    from distributed import Client, LocalCluster

    short = load_scenario(FILES[0], ["duration_s=1"])
    long = load_scenario(ROOT / "scenarios" / "hrp4_walk_flat.yaml", ["duration_s=300"])   # minutes on the model
    requests = [RunRequest(s, str(tmp_path), "model", None, False, "inprocess") for s in (short, long)]
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}), \
            LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        address = cluster.scheduler_address
        assert address.startswith("tcp://")
        out: dict = {}
        thread = threading.Thread(target=lambda: out.update(
            summaries=run_batch(requests, 2, executor="dask://" + address[len("tcp://"):])))
        thread.start()
        pids = client.run(os.getpid)
        victim = None
        deadline = time.monotonic() + 120
        while victim is None and time.monotonic() < deadline:
            for worker, keys in client.processing().items():
                if any(str(k).endswith("-hrp4_walk_flat") for k in keys) and \
                        (Path(tmp_path) / "hrp4_walk_flat" / "log.mcap").exists():
                    victim = worker
            time.sleep(0.2)
        assert victim is not None, "the long run never started"
        time.sleep(1.0)   # well inside the run
        os.kill(pids[victim], signal.SIGKILL)
        thread.join(timeout=120)
        assert not thread.is_alive()
    first, second = out["summaries"]
    assert first["name"] == "walk_variable_height" and first["status"] == "completed"
    assert second["name"] == "hrp4_walk_flat" and second["status"] == "error" and not second["passed"]
    assert second["reason"].startswith("worker failed: KilledWorker"), second["reason"]


def test_live_progress_lines_come_from_the_dask_workers(tmp_path):
    import io

    scenario = load_scenario(ROOT / "scenarios" / "hrp4_walk_flat.yaml", ["duration_s=20"])
    stream = io.StringIO()
    (summary,) = run_batch([RunRequest(scenario, str(tmp_path), "model", None, False, "inprocess")], 1,
                           stream=stream, live=True, executor="dask")
    assert summary["status"] == "completed"
    text = stream.getvalue()
    assert "hrp4_walk_flat: " in text and "s simulated" in text and "x real time" in text
    assert "[1/1] PASS hrp4_walk_flat" in text
