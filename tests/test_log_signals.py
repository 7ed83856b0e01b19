"""A process writing a log and stopped by SIGINT, SIGTERM or an exception leaves a complete MCAP file."""
from __future__ import annotations

import json
import signal
import subprocess
import sys
import time

import pytest
from mcap.reader import make_reader

from ismpc.orchestrator.log.mcap_log import read_log

DELTA_S = 0.01

# Writes the synthetic run's ticks in a loop; says "ready" after 100 ticks;
# raises after `raise_after` ticks when that is > 0; reports what it wrote.
CHILD = r"""
import sys, time
from ismpc.orchestrator.log.mcap_log import McapLog
from ismpc.orchestrator.log.synthetic import tick_messages
path, raise_after = sys.argv[1], int(sys.argv[2])
log = McapLog(path)
try:
    with log:
        k = 0
        while True:
            for topic, t_s, payload in tick_messages(k, 0.01):
                log.write(topic, t_s, payload)
            k += 1
            if k == 100:
                print("ready", flush=True)
            if k == raise_after:
                raise RuntimeError("controller failed")
            time.sleep(0.0005)
except BaseException as exc:
    print(f"stopped {type(exc).__name__} {log.message_count} {k}", flush=True)
    raise
"""


def _default_signals() -> None:
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, signal.SIG_DFL)


def _run_child(path, stop: signal.Signals | None, raise_after: int = 0):
    # the child starts as from an interactive shell: SIGINT and SIGTERM at their defaults (a
    # batch shell's background job would hand it SIGINT ignored)
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(path), str(raise_after)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             preexec_fn=_default_signals)
    try:
        assert child.stdout.readline().strip() == "ready"
        if stop is not None:
            time.sleep(0.2)
            child.send_signal(stop)
        out, err = child.communicate(timeout=30)
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    words = out.split()
    assert words[0] == "stopped", (out, err)
    return words[1], int(words[2]), int(words[3]), child.returncode, err


def _check_complete(path, message_count: int, ticks: int) -> None:
    with open(path, "rb") as stream:  # seekable: the reader uses the footer and the summary
        reader = make_reader(stream)
        summary = reader.get_summary()
        assert summary is not None, "no summary: the file was not finished"
        assert summary.statistics.message_count == message_count
        assert {c.topic for c in summary.channels.values()} >= {"/mpc/output", "/plant/state"}
        messages = list(reader.iter_messages())
    assert len(messages) == message_count
    # every tick is there, in order, with no gap; only the tick being written may be partial
    times = [json.loads(m.data)["t_s"] for _, c, m in messages if c.topic == "/mpc/output"]
    assert len(times) in (ticks, ticks + 1)
    assert times == pytest.approx([k * DELTA_S for k in range(len(times))], abs=1e-12)
    assert len(read_log(path)["/mpc/output"]) == len(times)


@pytest.mark.parametrize("stop, name", [(signal.SIGINT, "KeyboardInterrupt"), (signal.SIGTERM, "Terminated")])
def test_signal_leaves_a_complete_log(tmp_path, stop, name):
    path = tmp_path / "log.mcap"
    kind, count, ticks, returncode, err = _run_child(path, stop)
    assert kind == name, err
    assert returncode != 0
    assert ticks > 100
    _check_complete(path, count, ticks)


def test_exception_leaves_a_complete_log(tmp_path):
    path = tmp_path / "log.mcap"
    kind, count, ticks, returncode, err = _run_child(path, None, raise_after=150)
    assert kind == "RuntimeError" and "controller failed" in err
    assert returncode == 1
    assert ticks == 150
    _check_complete(path, count, ticks)
    assert len(read_log(path)["/mpc/output"]) == 150
