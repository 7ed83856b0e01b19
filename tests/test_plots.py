"""The paper's figures: the arrays drawn equal the logged signals; PNG files; `ismpc plot`."""
from __future__ import annotations

import numpy as np
import pytest
from matplotlib.image import imread

from ismpc.cli.main import main
from ismpc.orchestrator.log import synthetic as syn
from ismpc.orchestrator.log.mcap_log import read_log, series
from ismpc.orchestrator.log.plots import (
    DPI, FIGURE_SIZE_IN, figure_com_height, figure_grf, figure_sagittal_velocity, figure_xy,
    footstep_corners, make_plots, planned_footsteps, PlotSkipped,
)

DURATION_S = 3.0


@pytest.fixture(scope="module")
def log_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("plots") / "log.mcap"
    syn.write_synthetic_log(path, DURATION_S, 0.01, info=syn.run_info(0.2, 0.1))
    return path


@pytest.fixture(scope="module")
def data(log_path):
    return read_log(log_path)


def _line(fig, label):
    lines = [line for line in fig.axes[0].get_lines() if line.get_label() == label]
    assert len(lines) == 1, f"no single line labelled {label!r}"
    return np.asarray(lines[0].get_xdata(), float), np.asarray(lines[0].get_ydata(), float)


def _logged(data, topic, field, index=None):
    t, v = series(data, topic, field, index)
    return np.asarray(t, float), np.asarray(v, float)


def test_xy_figure_draws_the_logged_com_and_zmp(data):
    fig = figure_xy(data)
    for label, topic, field in (("CoM (plant)", "/plant/state", "com_position_m"),
                                ("CoM (MPC)", "/mpc/output", "com_position_m"),
                                ("ZMP (MPC)", "/mpc/output", "zmp_m"),
                                ("ZMP (measured)", "/plant/state", "zmp_measured_m")):
        x, y = _line(fig, label)
        np.testing.assert_array_equal(x, _logged(data, topic, field, 0)[1])
        np.testing.assert_array_equal(y, _logged(data, topic, field, 1)[1])
    # the measured ZMP is absent (a gap) exactly in flight
    _, zmp_x = _line(fig, "ZMP (measured)")
    flight = np.array([p["phase"] == "flight" for _, p in data["/mpc/output"]])
    assert flight.any() and np.array_equal(np.isnan(zmp_x), flight)


def test_xy_figure_draws_each_footstep_where_it_landed(data):
    fig = figure_xy(data)
    patches = [p for p in fig.axes[0].patches if p.get_gid() == "footstep"]
    steps_taken = int(DURATION_S / syn.STEP_S) + 1  # steps 0..6 have started by t = 3 s
    assert len(patches) == steps_taken
    for j, patch in enumerate(patches):
        expected = footstep_corners(syn.footstep(j, landed=True), 0.2, 0.1)
        np.testing.assert_allclose(patch.get_xy()[:4], expected, atol=1e-12)
        # the rectangle is the 0.2 x 0.1 m sole, turned by the footstep's yaw
        edges = np.diff(patch.get_xy()[:3], axis=0)
        assert np.linalg.norm(edges[0]) == pytest.approx(0.2)
        assert np.linalg.norm(edges[1]) == pytest.approx(0.1)
        assert np.arctan2(-edges[0][1], -edges[0][0]) == pytest.approx(0.05 * j)


def test_footprint_defaults_without_run_info(log_path):
    data = read_log(log_path)
    del data["/run/info"]
    patch = next(p for p in figure_xy(data).axes[0].patches if p.get_gid() == "footstep")
    edges = np.diff(patch.get_xy()[:3], axis=0)
    assert np.linalg.norm(edges, axis=1) == pytest.approx([0.22, 0.12])


def test_planned_footsteps_keep_the_latest_version():
    def plan(t_s, steps):
        return (t_s, {"footsteps": steps})
    a0, a1 = syn.footstep(0, True), syn.footstep(1, False)
    a1_landed, a2_moved = syn.footstep(1, True), {**syn.footstep(2, False), "start_s": 1.1}
    data = {"/planner/plan": [plan(0.0, [a0, a1, syn.footstep(2, False)]), plan(0.5, [a1_landed, a2_moved])]}
    # step 2's timing changed: its old version (start 1.0 s) is dropped; step 2 starts after 0.5 s
    assert planned_footsteps(data) == [a0, a1_landed]
    data["/planner/plan"].append(plan(1.2, [a2_moved]))
    assert planned_footsteps(data) == [a0, a1_landed, a2_moved]


def test_com_height_figure(data):
    fig = figure_com_height(data)
    t, ref = _line(fig, "reference z_z + h")
    np.testing.assert_array_equal(ref, _logged(data, "/mpc/output", "com_height_ref_m")[1])
    np.testing.assert_array_equal(t, _logged(data, "/mpc/output", "com_height_ref_m")[0])
    for label, topic in (("CoM z (MPC)", "/mpc/output"), ("CoM z (plant)", "/plant/state")):
        t, z = _line(fig, label)
        logged_t, logged_z = _logged(data, topic, "com_position_m", 2)
        np.testing.assert_array_equal(t, logged_t)
        np.testing.assert_array_equal(z, logged_z)
        np.testing.assert_allclose(z, [syn.com_state(s)[0][2] for s in t], atol=1e-15)


def test_grf_figure_draws_fz_and_the_measured_total_force(data):
    fig = figure_grf(data)
    t, f_z = _line(fig, "f_z (MPC)")
    np.testing.assert_array_equal(f_z, _logged(data, "/mpc/output", "f_z_N")[1])
    _, total = _line(fig, "normal force (plant)")
    left, right = _logged(data, "/plant/state", "left_force_N")[1], _logged(data, "/plant/state", "right_force_N")[1]
    np.testing.assert_array_equal(total, left + right)
    # shaded flight spans hold exactly the ticks where f_z = 0
    spans = [(p.get_x(), p.get_x() + p.get_width()) for p in fig.axes[0].patches]
    assert len(spans) == 2  # the two flights of steps 4 and 5
    in_flight = np.zeros_like(t, bool)
    for start, end in spans:
        in_flight |= (t >= start) & (t < end)
    np.testing.assert_array_equal(in_flight, f_z == 0.0)
    # the push is marked at its time
    push_lines = [line for line in fig.axes[0].get_lines() if line.get_label() == "push"]
    assert len(push_lines) == 1 and push_lines[0].get_xdata()[0] == pytest.approx(syn.PUSH_T_S)


def test_sagittal_velocity_figure(data):
    fig = figure_sagittal_velocity(data)
    t, vx = _line(fig, "commanded vx")
    np.testing.assert_array_equal(vx, [syn.commanded_vx_mps(s) for s in t])
    assert fig.axes[0].get_lines()[0].get_drawstyle() == "steps-post"
    for label, topic in (("CoM vx (MPC)", "/mpc/output"), ("CoM vx (plant)", "/plant/state")):
        np.testing.assert_array_equal(_line(fig, label)[1], _logged(data, topic, "com_velocity_mps", 0)[1])


def test_missing_topics_skip_figures_with_a_note(log_path, tmp_path):
    data = read_log(log_path)
    only_plan = {"/planner/plan": data["/planner/plan"]}
    for make in (figure_xy, figure_com_height, figure_grf, figure_sagittal_velocity):
        with pytest.raises(PlotSkipped, match="no messages on"):
            make(only_plan)
    # without the plant, the MPC's signals are drawn alone
    mpc_only = {k: v for k, v in data.items() if k != "/plant/state"}
    labels = {line.get_label() for line in figure_xy(mpc_only).axes[0].get_lines()}
    assert labels == {"CoM (MPC)", "ZMP (MPC)"}
    path = tmp_path / "plan_only.mcap"
    syn.write_synthetic_log(path, 0.5, 0.01, skip_topics=("/mpc/output", "/plant/state"))
    notes = []
    assert make_plots(path, tmp_path / "out", on_note=notes.append) == []
    assert len(notes) == 4 and all("/mpc/output" in n for n in notes)


def test_pngs_are_written_at_the_figure_size(log_path, tmp_path):
    paths = make_plots(log_path, tmp_path / "figures")
    assert [p.name for p in paths] == ["com_zmp_xy.png", "com_height.png", "vertical_grf.png",
                                       "sagittal_velocity.png"]
    for path in paths:
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        image = imread(path)
        assert image.shape[:2] == (FIGURE_SIZE_IN[1] * DPI, FIGURE_SIZE_IN[0] * DPI)
        assert image[..., :3].std() > 0.05  # something is drawn, not a blank page
    assert make_plots(log_path) == [log_path.parent / p.name for p in paths]  # default: the log's folder


def test_cli_plot(log_path, tmp_path, capsys):
    out = tmp_path / "cli"
    assert main(["plot", str(log_path), "--out", str(out)]) == 0
    printed = capsys.readouterr().out.split()
    assert printed == [str(out / name) for name in
                       ("com_zmp_xy.png", "com_height.png", "vertical_grf.png", "sagittal_velocity.png")]
    assert main(["plot", str(tmp_path / "absent.mcap")]) == 2
    assert "no such log file" in capsys.readouterr().err
    (tmp_path / "bad.mcap").write_bytes(b"not mcap at all")
    assert main(["plot", str(tmp_path / "bad.mcap")]) == 2
    assert "not an MCAP file" in capsys.readouterr().err
    cut = tmp_path / "cut" / "log.mcap"
    cut.parent.mkdir()
    raw = log_path.read_bytes()
    cut.write_bytes(raw[: len(raw) * 2 // 3])
    assert main(["plot", str(cut)]) == 2
    assert "--recover" in capsys.readouterr().err
    assert main(["plot", str(cut), "--recover"]) == 0
    assert len(list(cut.parent.glob("*.png"))) == 4
