"""The Foxglove layout of a run log: the 3D view beside the paper's four figures as plots.

docs/foxglove/ismpc_layout.json is `python -m ismpc.orchestrator.log.foxglove_layout` (a test
checks they agree). It is a layout file as Foxglove exports and imports them (configById,
layout), with panel configs built from foxglove-sdk's layout model (foxglove.layouts), so
their keys are Foxglove's own:

- 3D: the robot from /robot_description posed by /tf, the terrain, footsteps and gait markers
  of /scene/*, following base_link
- CoM and ZMP, xy plane: /mpc/output zmp_m and com_position_m, /plant/state com_position_m and
  zmp_measured_m, y against x
- CoM height: plant and MPC CoM z, the reference com_height_ref_m
- vertical force: the MPC's f_z_N, the plant's left and right normal forces
- sagittal velocity: plant and MPC CoM vx, the commanded vx
"""
from __future__ import annotations

import json
import sys

import foxglove.layouts as fl

THREE_D = "3D!ismpc"
PLOTS = {   # panel id -> (title, series: (label, y path, x path or None, colour))
    "Plot!com_zmp_xy": ("CoM and ZMP, xy plane (m)", [
        ("ZMP (MPC)", "/mpc/output.zmp_m[1]", "/mpc/output.zmp_m[0]", "#2ca02c"),
        ("ZMP (measured)", "/plant/state.zmp_measured_m[1]", "/plant/state.zmp_measured_m[0]", "#bcbd22"),
        ("CoM (MPC)", "/mpc/output.com_position_m[1]", "/mpc/output.com_position_m[0]", "#000000"),
        ("CoM (plant)", "/plant/state.com_position_m[1]", "/plant/state.com_position_m[0]", "#9467bd"),
    ]),
    "Plot!com_height": ("CoM height (m)", [
        ("reference z_z + h", "/mpc/output.com_height_ref_m", None, "#ff7f0e"),
        ("CoM z (MPC)", "/mpc/output.com_position_m[2]", None, "#000000"),
        ("CoM z (plant)", "/plant/state.com_position_m[2]", None, "#9467bd"),
    ]),
    "Plot!vertical_grf": ("vertical ground reaction force (N)", [
        ("f_z (MPC)", "/mpc/output.f_z_N", None, "#000000"),
        ("left sole (plant)", "/plant/state.left_force_N", None, "#1f77b4"),
        ("right sole (plant)", "/plant/state.right_force_N", None, "#d62728"),
    ]),
    "Plot!sagittal_velocity": ("sagittal velocity (m/s)", [
        ("commanded vx", "/planner/plan.commanded_vx_mps", None, "#ff7f0e"),
        ("CoM vx (MPC)", "/mpc/output.com_velocity_mps[0]", None, "#000000"),
        ("CoM vx (plant)", "/plant/state.com_velocity_mps[0]", None, "#9467bd"),
    ]),
}


def _config(model) -> dict:
    """A foxglove.layouts model as the JSON object Foxglove stores (unset keys left out)."""
    return json.loads(model.to_json())


def three_d_config() -> dict:
    return _config(fl.ThreeDeeConfig(
        camera_state=fl.ThreeDeeCameraState(distance=4.5, perspective=True, phi=70.0, theta_offset=-40.0,
                                            target_offset=(0.0, 0.0, 0.0), fovy=45.0, near=0.01, far=1000.0),
        follow_tf="base_link",
        follow_mode="follow-position",
        scene=fl.BaseRendererSceneSettings(),
        topics={
            "/robot_description": fl.BaseRendererUrdfTopicSettings(visible=True, display_mode="visual"),
            "/scene/terrain": fl.BaseRendererSceneUpdateTopicSettings(visible=True),
            "/scene/footsteps": fl.BaseRendererSceneUpdateTopicSettings(visible=True),
            "/scene/gait": fl.BaseRendererSceneUpdateTopicSettings(visible=True),
        },
        layers={"grid": fl.BaseRendererGridLayerSettings(visible=True, instance_id="grid", label="Grid",
                                                         frame_id="world", size=20.0, divisions=40.0,
                                                         line_width=0.5, color="#24242480",
                                                         position=(0.0, 0.0, 0.001), rotation=(0.0, 0.0, 0.0))},
        transforms={},
    ))


def plot_config(title: str, series) -> dict:
    xy = any(x is not None for _, _, x, _ in series)
    return _config(fl.PlotConfig(
        paths=[fl.PlotSeries(value=y, label=label, color=colour, enabled=True, timestamp_method="receiveTime",
                             x_value_path=x, show_line=True, line_size=1.5) for label, y, x, colour in series],
        show_legend=True, legend_display="floating", show_plot_values_in_legend=False,
        show_x_axis_labels=True, show_y_axis_labels=True, is_synced=not xy,
        x_axis_val="custom" if xy else "timestamp",
        x_axis_path=fl.PlotXAxisPath(value=series[0][2], enabled=True) if xy else None,
        time_range="all" if xy else None,
        axis_scales_mode="lockedScales" if xy else None,
        x_axis_label="x (m)" if xy else "time (s)",
        y_axis_label="y (m)" if xy else None,
    )) | {"foxglovePanelTitle": title}


def layout() -> dict:
    """The layout: the 3D view on the left, the four plots in a 2 x 2 grid on the right."""
    ids = list(PLOTS)
    return {
        "configById": {THREE_D: three_d_config(),
                       **{pid: plot_config(title, series) for pid, (title, series) in PLOTS.items()}},
        "globalVariables": {},
        "userNodes": {},
        "playbackConfig": {"speed": 1},
        "layout": {
            "first": THREE_D,
            "second": {
                "first": {"first": ids[0], "second": ids[1], "direction": "row", "splitPercentage": 50},
                "second": {"first": ids[2], "second": ids[3], "direction": "row", "splitPercentage": 50},
                "direction": "column", "splitPercentage": 50,
            },
            "direction": "row",
            "splitPercentage": 45,
        },
    }


def layout_json() -> str:
    return json.dumps(layout(), indent=2) + "\n"


if __name__ == "__main__":
    sys.stdout.write(layout_json())
