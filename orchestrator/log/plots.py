"""The paper's figures from a run log, as PNG files.

- com_zmp_xy.png: CoM and ZMP in the xy plane with the footsteps as rectangles
- com_height.png: CoM height (plant and MPC) against its reference z_z + h
- vertical_grf.png: vertical ground reaction force f_z of the MPC and the plant's
  measured total normal force, flight phases shaded
- sagittal_velocity.png: CoM x velocity against the commanded vx, pushes marked

Each `figure_*` takes the data of `read_log` and returns a matplotlib Figure
(so tests can read the drawn arrays), or raises PlotSkipped when the log lacks
its signals. Figures are drawn with the Agg canvas, without pyplot, so no GUI
backend and no global state are involved.
"""
from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Callable

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from ismpc.orchestrator.log.mcap_log import LogData, read_log, series

FIGURE_SIZE_IN = (8.0, 5.0)
DPI = 100                      # PNGs are 800 x 500 pixels
DEFAULT_FOOT_LENGTH_M = 0.22
DEFAULT_FOOT_WIDTH_M = 0.12
SIDE_COLOURS = {"left": "tab:blue", "right": "tab:red", "both": "tab:gray"}


class PlotSkipped(Exception):
    """A figure cannot be drawn: the log lacks the signals it needs (the message says which)."""


def _run_info(data: LogData) -> dict:
    items = data.get("/run/info", [])
    return items[0][1] if items else {}


def _new_figure(data: LogData, title: str) -> tuple[Figure, object]:
    fig = Figure(figsize=FIGURE_SIZE_IN, dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    name = _run_info(data).get("name")
    ax.set_title(f"{name}: {title}" if name else title)
    ax.grid(True, alpha=0.3)
    return fig, ax


def _require(data: LogData, topics: list[str], figure: str) -> None:
    """Raise PlotSkipped unless at least one of `topics` has messages."""
    if not any(data.get(topic) for topic in topics):
        raise PlotSkipped(f"{figure}: skipped, the log has no messages on {' or '.join(topics)}")


def footprint_m(data: LogData) -> tuple[float, float]:
    """(length, width) of the sole in m, from /run/info, else the default 0.22 x 0.12 m."""
    info = _run_info(data)
    return (float(info.get("foot_length_m", DEFAULT_FOOT_LENGTH_M)),
            float(info.get("foot_width_m", DEFAULT_FOOT_WIDTH_M)))


def planned_footsteps(data: LogData) -> list[dict]:
    """The footsteps the robot took, from the sequence of /planner/plan windows.

    Each plan replaces every footstep known from earlier plans that starts at or
    after its own first footstep, so a step's last version (where it landed,
    since plans restart from the measured feet) is kept; footsteps planned
    beyond the last message are dropped.
    """
    steps: dict[float, dict] = {}
    last_t_s = -math.inf
    for t_s, payload in data.get("/planner/plan", []):
        window = payload.get("footsteps") or []
        if not window:
            continue
        first_s = min(step["start_s"] for step in window)
        steps = {key: step for key, step in steps.items() if key < first_s - 1e-9}
        steps.update({step["start_s"]: step for step in window})
        last_t_s = t_s
    return [steps[key] for key in sorted(steps) if key <= last_t_s + 1e-9]


def footstep_corners(step: dict, length_m: float, width_m: float) -> np.ndarray:
    """The 4 xy corners (m) of a footstep's sole rectangle, rotated by its yaw."""
    c, s = math.cos(step["yaw_rad"]), math.sin(step["yaw_rad"])
    half = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * [length_m / 2, width_m / 2]
    rotation = np.array([[c, -s], [s, c]])
    return half @ rotation.T + [step["x_m"], step["y_m"]]


def _xy(data: LogData, topic: str, field: str) -> tuple[list, list]:
    return series(data, topic, field, 0)[1], series(data, topic, field, 1)[1]


def figure_xy(data: LogData) -> Figure:
    """CoM and ZMP in the xy plane with the footsteps (sides coloured, stance midpoints left out)."""
    _require(data, ["/plant/state", "/mpc/output"], "com_zmp_xy")
    fig, ax = _new_figure(data, "CoM and ZMP, xy plane")
    length_m, width_m = footprint_m(data)
    for step in planned_footsteps(data):
        if step.get("side") == "both":
            continue
        colour = SIDE_COLOURS.get(step.get("side"), "tab:gray")
        ax.add_patch(Polygon(footstep_corners(step, length_m, width_m), closed=True, fill=False,
                             edgecolor=colour, linewidth=1.0, gid="footstep"))
    for topic, field, label, style in (
        ("/mpc/output", "zmp_m", "ZMP (MPC)", dict(color="tab:green", linewidth=1.0)),
        ("/plant/state", "zmp_measured_m", "ZMP (measured)", dict(color="tab:olive", linewidth=0.6, alpha=0.7)),
        ("/mpc/output", "com_position_m", "CoM (MPC)", dict(color="black", linestyle="--", linewidth=1.2)),
        ("/plant/state", "com_position_m", "CoM (plant)", dict(color="tab:purple", linewidth=1.5)),
    ):
        if data.get(topic):
            ax.plot(*_xy(data, topic, field), label=label, **style)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.autoscale_view()
    ax.legend(loc="best", fontsize="small")
    return fig


def figure_com_height(data: LogData) -> Figure:
    """CoM height of the plant and of the MPC against the reference z_z + h, over time."""
    _require(data, ["/plant/state", "/mpc/output"], "com_height")
    fig, ax = _new_figure(data, "CoM height")
    if data.get("/mpc/output"):
        ax.plot(*series(data, "/mpc/output", "com_height_ref_m"), label="reference z_z + h",
                color="tab:orange", linestyle=":", linewidth=2.0)
        ax.plot(*series(data, "/mpc/output", "com_position_m", 2), label="CoM z (MPC)",
                color="black", linestyle="--")
    if data.get("/plant/state"):
        ax.plot(*series(data, "/plant/state", "com_position_m", 2), label="CoM z (plant)", color="tab:purple")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("height (m)")
    ax.legend(loc="best", fontsize="small")
    return fig


def _flight_intervals(data: LogData) -> list[tuple[float, float]]:
    """(start_s, end_s) of the runs of /mpc/output ticks whose phase is flight."""
    intervals, start = [], None
    items = data.get("/mpc/output", [])
    for i, (t_s, payload) in enumerate(items):
        flying = payload.get("phase") == "flight"
        if flying and start is None:
            start = t_s
        if start is not None and (not flying or i == len(items) - 1):
            intervals.append((start, t_s))
            start = None
    return intervals


def _mark_events(ax, data: LogData, kind: str, colour: str) -> None:
    for n, (t_s, payload) in enumerate(p for p in data.get("/events", []) if p[1].get("kind") == kind):
        ax.axvline(t_s, color=colour, linestyle="-.", linewidth=1.0, label=kind if n == 0 else None)


def figure_grf(data: LogData) -> Figure:
    """Vertical GRF: f_z of the MPC and the plant's total normal force (left + right), over time."""
    _require(data, ["/mpc/output", "/plant/state"], "vertical_grf")
    fig, ax = _new_figure(data, "vertical ground reaction force")
    for n, (start_s, end_s) in enumerate(_flight_intervals(data)):
        ax.axvspan(start_s, end_s, color="tab:cyan", alpha=0.2, label="flight" if n == 0 else None)
    if data.get("/plant/state"):
        times, left = series(data, "/plant/state", "left_force_N")
        _, right = series(data, "/plant/state", "right_force_N")
        ax.plot(times, np.add(left, right), label="normal force (plant)", color="tab:purple", linewidth=0.8)
    if data.get("/mpc/output"):
        ax.plot(*series(data, "/mpc/output", "f_z_N"), label="f_z (MPC)", color="black", linewidth=1.5)
    f_min_N = _run_info(data).get("f_min_N")
    if f_min_N is not None:
        ax.axhline(f_min_N, color="tab:red", linestyle=":", label="f_min")
    _mark_events(ax, data, "push", "tab:brown")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("force (N)")
    ax.legend(loc="best", fontsize="small")
    return fig


def figure_sagittal_velocity(data: LogData) -> Figure:
    """CoM x velocity (plant and MPC) against the commanded vx, over time; pushes marked."""
    _require(data, ["/mpc/output", "/plant/state"], "sagittal_velocity")
    fig, ax = _new_figure(data, "sagittal velocity")
    if data.get("/planner/plan"):
        ax.plot(*series(data, "/planner/plan", "commanded_vx_mps"), label="commanded vx",
                color="tab:orange", drawstyle="steps-post", linewidth=2.0)
    if data.get("/plant/state"):
        ax.plot(*series(data, "/plant/state", "com_velocity_mps", 0), label="CoM vx (plant)",
                color="tab:purple", linewidth=0.8)
    if data.get("/mpc/output"):
        ax.plot(*series(data, "/mpc/output", "com_velocity_mps", 0), label="CoM vx (MPC)",
                color="black", linestyle="--")
    _mark_events(ax, data, "push", "tab:brown")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("velocity (m/s)")
    ax.legend(loc="best", fontsize="small")
    return fig


# file stem -> figure function
FIGURES: dict[str, Callable[[LogData], Figure]] = {
    "com_zmp_xy": figure_xy,
    "com_height": figure_com_height,
    "vertical_grf": figure_grf,
    "sagittal_velocity": figure_sagittal_velocity,
}


def _stderr(note: str) -> None:
    print(note, file=sys.stderr)


def save_figures(data: LogData, out_dir: str | Path,
                 on_note: Callable[[str], None] = _stderr) -> list[Path]:
    """Write every figure that the data allows as out_dir/<stem>.png; notes say what was skipped."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for stem, make_figure in FIGURES.items():
        try:
            fig = make_figure(data)
        except PlotSkipped as skipped:
            on_note(str(skipped))
            continue
        path = out_dir / f"{stem}.png"
        fig.savefig(path, dpi=DPI)
        written.append(path)
    return written


def make_plots(log_path: str | Path, out_dir: str | Path | None = None, recover: bool = False,
               on_note: Callable[[str], None] = _stderr) -> list[Path]:
    """The paper's figures of a log as PNG files in out_dir (default: the log's folder).

    Raises LogError for a missing or invalid log; recover reads a log without footer.
    """
    log_path = Path(log_path)
    data = read_log(log_path, recover=recover)
    return save_figures(data, log_path.parent if out_dir is None else out_dir, on_note)
