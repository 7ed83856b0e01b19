"""The walking-run rows of `ismpc bench`: both controller routes walk the same way in PyBullet."""
import pytest

from ismpc.orchestrator.bench.report import BenchOptions
from ismpc.orchestrator.bench.rtf import WALK_S, walking_rtf_rows


def test_walking_rows_measure_both_routes_on_a_completed_walk():
    fmu, inproc = walking_rtf_rows(BenchOptions(robots=("hrp4",)))
    assert (fmu["kind"], inproc["kind"]) == ("walking_run_fmu", "walking_run_inprocess")
    for row in (fmu, inproc):
        assert row["passed"] and row["sim_time_s"] == pytest.approx(WALK_S)
        assert row["real_time_factor"] == pytest.approx(row["sim_time_s"] / row["wall_time_s"])
    assert walking_rtf_rows(BenchOptions(robots=("op3",))) == []
