"""Where the runs of a batch execute (`--executor`): the local process pool or a Dask cluster.

local (the default) is batch.run_batch's own process pool. `dask` starts a dask.distributed
LocalCluster of `jobs` single-threaded worker processes on this machine; `dask://HOST:PORT`
connects to an existing Dask scheduler (its workers need ismpc installed, and they write the run
outputs under --out on their own file systems). Either way each request is one task running
batch.run_one, with Dask's own retries; the summaries come back in request order and the batch
prints the same progress lines as with the pool. A run whose worker dies is run again on another
worker up to the scheduler's `distributed.scheduler.allowed-failures` times (Dask's default 3),
then gets an error summary ("worker failed: KilledWorker ..."): a lost worker never loses the
batch. Dask is an optional dependency (`pip install -e '.[dask]'`), imported only here.
"""
from __future__ import annotations

import contextlib
import time
import uuid

LOCAL = "local"
EXECUTOR_HELP = ("where the runs execute: local (a process pool on this machine, the default), dask "
                 "(a Dask LocalCluster of --jobs worker processes) or dask://HOST:PORT (an existing "
                 "Dask scheduler; needs `pip install -e '.[dask]'`)")
RETRIES = 1   # Dask re-runs a task that raised once more (a run's own failures are summaries, not raises)
CONNECT_TIMEOUT = "20s"   # to reach a scheduler given by address


class ExecutorError(Exception):
    """The executor could not be set up (Dask missing, scheduler unreachable): nothing was run."""


def parse_executor(text: str) -> str | None:
    """The Dask scheduler address of an --executor value ("" for a LocalCluster), None for local;
    ValueError when the value is none of local, dask, dask://HOST:PORT."""
    if text == LOCAL:
        return None
    if text == "dask":
        return ""
    if text.startswith("dask://") and len(text) > len("dask://"):
        rest = text[len("dask://"):]
        return rest if "://" in rest else f"tcp://{rest}"
    raise ValueError(f"unknown executor {text!r}: use local, dask or dask://HOST:PORT")


def executor_argument(text: str) -> str:
    """argparse type of --executor: the value checked (and Dask importable when asked for)."""
    import argparse

    try:
        address = parse_executor(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    if address is not None:
        try:
            import dask.distributed  # noqa: F401
        except ImportError as exc:
            raise argparse.ArgumentTypeError(f"--executor {text} needs Dask: pip install -e '.[dask]' "
                                             f"({exc})") from None
    return text


def error_summary(name: str, reason: str) -> dict:
    """The summary of a run that produced none (its worker failed)."""
    return {"name": name, "passed": False, "criteria": {}, "metrics": {}, "status": "error", "reason": reason}


def _run_on_dask_worker(req, index: int, topic: str | None) -> dict:
    """batch.run_one on a Dask worker; progress reports go to the client as events of topic."""
    from ismpc.orchestrator.batch import run_one

    on_progress = None
    if topic is not None:
        from distributed import get_worker

        worker, t0, name = get_worker(), time.perf_counter(), req.scenario.name

        def on_progress(sim_s: float, duration_s: float) -> None:
            try:
                worker.log_event(topic, (index, name, sim_s, duration_s, time.perf_counter() - t0))
            except Exception:   # progress must never break a run
                pass
    return run_one(req, on_progress)


@contextlib.contextmanager
def dask_client(address: str, jobs: int):
    """A dask.distributed Client: of a new LocalCluster (address "") or of the scheduler at address."""
    from distributed import Client, LocalCluster

    with contextlib.ExitStack() as stack:
        try:
            if address:
                client = stack.enter_context(Client(address, timeout=CONNECT_TIMEOUT))
            else:
                cluster = stack.enter_context(LocalCluster(n_workers=jobs, threads_per_worker=1, processes=True,
                                                           dashboard_address=None))
                client = stack.enter_context(Client(cluster))
        except (OSError, TimeoutError) as exc:
            raise ExecutorError(f"cannot reach the Dask scheduler at {address or 'a new LocalCluster'}: "
                                f"{type(exc).__name__}: {exc}") from exc
        yield client


def run_batch_dask(requests: list, jobs: int, address: str, lines, t0: float) -> list[dict]:
    """Run the requests as Dask tasks (on a new LocalCluster of jobs workers when address is "",
    else on the scheduler at address); summaries in request order, progress on lines."""
    from distributed import as_completed

    from ismpc.orchestrator.batch import _report

    results: list[dict | None] = [None] * len(requests)
    batch = uuid.uuid4().hex[:8]
    finished: set[int] = set()   # a late progress event must not bring a finished run's line back

    def on_event(event) -> None:
        if event[1][0] not in finished:
            lines.update(*event[1])
    with dask_client(address, jobs) as client:
        topic = None
        if lines.enabled:   # workers report progress as scheduler events of the batch's topic
            topic = f"ismpc-progress-{batch}"
            client.subscribe_topic(topic, on_event)
        futures = [client.submit(_run_on_dask_worker, req, i, topic, key=f"ismpc-{batch}-{i}-{req.scenario.name}",
                                 retries=RETRIES, pure=False)
                   for i, req in enumerate(requests)]
        index = {f.key: i for i, f in enumerate(futures)}
        where = (f"the Dask scheduler at {address} ({len(client.scheduler_info().get('workers', {}))} workers)"
                 if address else f"a local Dask cluster of {jobs} workers")
        lines.print(f"running {len(requests)} scenarios on {where} ...")
        try:
            for done, fut in enumerate(as_completed(futures), start=1):
                i = index[fut.key]
                try:
                    results[i] = fut.result()
                except Exception as exc:   # a lost worker is a failed run, not a lost batch
                    results[i] = error_summary(requests[i].scenario.name,
                                               f"worker failed: {type(exc).__name__}: {exc}")
                finished.add(i)
                lines.finish(i)
                _report(results[i], done, len(requests), t0, lines)
        except BaseException:
            client.cancel(futures)
            raise
        finally:
            if topic is not None:
                with contextlib.suppress(Exception):
                    client.unsubscribe_topic(topic)
    return [r for r in results if r is not None]
