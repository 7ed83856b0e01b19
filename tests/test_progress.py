"""The live progress line of `ismpc run`: on a terminal only, with the simulated time, the
real-time factor and the time left; CI logs keep the batch's plain lines."""
import io
import re

from ismpc.orchestrator.batch import RunRequest, run_batch
from ismpc.orchestrator.progress import ProgressLines
from ismpc.orchestrator.scenario.default import DEFAULT_SCENARIO_YAML
from ismpc.orchestrator.scenario.load import parse_scenario


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_a_line_tells_simulated_time_real_time_factor_and_time_left():
    term = Terminal()
    lines = ProgressLines(term)
    assert lines.enabled
    lines.update(0, "walk", 2.0, 8.0, wall_s=4.0)    # 0.5x real time: 6 s simulated left = 12 s
    text = term.getvalue()
    assert "walk: 2.0/8.0 s simulated" in text and "0.50x real time, 12 s left" in text
    lines.finish(0)
    assert lines.callback(1, "x") is not None


def test_nothing_is_drawn_when_the_stream_is_not_a_terminal():
    log = io.StringIO()
    lines = ProgressLines(log)
    assert not lines.enabled and lines.callback(0, "walk") is None
    lines.update(0, "walk", 2.0, 8.0, wall_s=4.0)
    lines.print("[1/1] running walk ...")
    assert log.getvalue() == "[1/1] running walk ...\n"


def _request(tmp_path):
    sc = parse_scenario(DEFAULT_SCENARIO_YAML, "<default>", ["duration_s=1.2", "name=walk"])
    return RunRequest(sc, str(tmp_path), "model", None, False, "inprocess")


def test_a_batch_on_a_log_prints_only_its_own_lines(tmp_path):
    log = io.StringIO()
    run_batch([_request(tmp_path)], 1, stream=log)
    out = log.getvalue().splitlines()
    assert out[0] == "[1/1] running walk ..."
    assert re.fullmatch(r"\[1/1\] (PASS|FAIL) walk \(\d+ s elapsed\)", out[1]) and len(out) == 2


def test_a_batch_on_a_terminal_shows_the_run_progressing(tmp_path):
    term = Terminal()
    run_batch([_request(tmp_path)], 1, stream=term)
    shown = re.findall(r"walk: (\d+\.\d)/1\.2 s simulated", term.getvalue())
    assert shown and [float(s) for s in shown] == sorted(float(s) for s in shown)   # it moves on
    assert "[1/1] running walk ..." in term.getvalue()
