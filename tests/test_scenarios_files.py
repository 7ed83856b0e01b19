"""The shipped scenario files (scenarios/, scenarios/paper/): valid, loadable, the paper's numbers.

Plans built from them by the footstep planner are checked in test_scenarios_files_plans.py.
"""
from __future__ import annotations

import math
from pathlib import Path

import pytest

from ismpc.orchestrator.scenario.load import load_scenario, validate_file
from ismpc.robots import load_robot

SCENARIOS_DIR = Path(__file__).resolve().parents[1] / "scenarios"
FILES = sorted(SCENARIOS_DIR.rglob("*.yaml"))
PAPER = {"walk_variable_height": "7.1", "run_flat": "7.2", "run_push": "7.2",
         "stairs_walk_run": "7.3", "op3_experiment": "8", "run_ramps": "9.1"}
RUNNING = {"run_flat", "run_push", "stairs_walk_run", "run_ramps", "hrp4_run_ramps_4deg", "hrp4_walk_to_run",
           "hrp4_run_rising_command", "hrp4_run_turn", "hrp4_run_stop", "hrp4_run_footsteps"}
OTHERS = ("hrp4_walk_flat", "hrp4_stairs", "hrp4_overhang", "hrp4_push_walk", "hrp4_turn",
          "op3_walk")


def _ids(paths):
    return [str(p.relative_to(SCENARIOS_DIR)) for p in paths]


def _command_at(command, t_s: float):
    return [seg for seg in command if seg.t_s <= t_s][-1]


def scenario(stem: str):
    matches = [p for p in FILES if p.stem == stem]
    assert len(matches) == 1, f"expected one scenarios/**/{stem}.yaml, found {matches}"
    return load_scenario(matches[0])


def test_the_expected_files_are_shipped():
    paper = {p.stem for p in FILES if p.parent.name == "paper"}
    assert paper == set(PAPER)
    assert set(OTHERS) <= {p.stem for p in FILES if p.parent == SCENARIOS_DIR}


@pytest.mark.parametrize("path", FILES, ids=_ids(FILES))
def test_file_validates_and_loads(path):
    assert validate_file(path) == []
    s = load_scenario(path)
    assert s.name == path.stem
    assert s.duration_s > 0 and s.com_height_m > 0
    assert (s.command is None) != (s.footsteps is None)


@pytest.mark.parametrize("path", FILES, ids=_ids(FILES))
def test_file_has_a_header_citing_its_source_and_criteria(path):
    header = path.read_text().split("\nname:")[0]
    assert header.startswith("# ")
    if path.stem in PAPER:
        assert f"section {PAPER[path.stem]}" in header.lower()
    for key in ("no_fall", "min_progress_m", "max_com_height_error_m"):
        assert key in header


@pytest.mark.parametrize("path", FILES, ids=_ids(FILES))
def test_criteria_cover_fall_progress_height_speed_and_overhangs(path):
    s = load_scenario(path)
    c = s.criteria
    assert c.no_fall is True
    assert c.min_progress_m is not None and c.min_progress_m > 0
    assert c.max_com_height_error_m is not None
    # vs z_z + h (eq. 11): HRP-4 5 cm walking, up to 18 cm running (the bounce around it
    # reaches 12 cm on the VH-IP model itself); the OP3 2.5 cm
    limit_m = {"hrp4": 0.18 if path.stem in RUNNING else 0.05, "op3": 0.025}[s.robot]
    assert c.max_com_height_error_m <= limit_m
    if s.terrain.overhangs:
        assert c.no_overhang_contact is True
    if s.command is None:
        assert c.max_speed_error_mps is None   # only defined for a command
    elif any(seg.yaw_rate_radps for seg in s.command):
        assert c.max_speed_error_mps is None   # world x speed is not vx along a curve
    else:
        assert c.max_speed_error_mps is not None
        # at most half the mean commanded |vx| over the last half: a robot standing still
        # (error = that mean) fails it
        n = 1000
        times = [s.duration_s * (0.5 + 0.5 * (i + 0.5) / n) for i in range(n)]
        commanded = [_command_at(s.command, t).vx_mps for t in times]
        mean_mps = sum(abs(v) for v in commanded) / n
        if s.command[-1].vx_mps == 0.0 and any(seg.vx_mps for seg in s.command):
            # a stop (min_progress_m fails a robot standing still): it fails a robot that does
            # not stop, going on at the fastest commanded speed
            top_mps = max(abs(seg.vx_mps) for seg in s.command)
            mean_mps = sum(abs(top_mps - abs(v)) for v in commanded) / n
        assert c.max_speed_error_mps <= 0.5 * mean_mps


# -- the paper's numbers ------------------------------------------------------------------
def test_walk_variable_height_is_section_7_1():
    s = scenario("walk_variable_height")
    steps = s.footsteps
    assert s.robot == "hrp4"
    assert all(f.mode == "walk" and f.single_support_s == 0.5 and f.transition_s == 0.2
               for f in steps)
    assert [f.x_m for f in steps] == pytest.approx([0.15 * (i + 1) for i in range(len(steps))])
    assert [f.y_m for f in steps] == pytest.approx([0.09 * (-1) ** i for i in range(len(steps))])
    # h: 0.70 for four footsteps, 0.77 for four, then 0.02 m lower per footstep to 0.58 m
    hs = [f.com_height_m for f in steps]
    assert hs[:8] == pytest.approx([0.70] * 4 + [0.77] * 4)
    descent = hs[8:hs.index(0.58) + 1]
    assert [a - b for a, b in zip([0.77] + descent[:-2], descent[:-1])] == pytest.approx(
        [0.02] * (len(descent) - 1))
    assert 0.0 < descent[-2] - 0.58 <= 0.02 + 1e-9
    assert hs[hs.index(0.58):] == pytest.approx([0.58] * (len(hs) - hs.index(0.58)))
    assert len(hs) - hs.index(0.58) >= 2   # held at the end


def test_walk_variable_height_lateral_stride_fits_the_kinematic_box():
    """|y_j - y_j-1 -+ l| <= d_a,y / 2 (eq. 15) with the file's l, for every step."""
    s = scenario("walk_variable_height")
    spec = load_robot("hrp4")
    lateral_m = s.mpc["lateral_displacement_m"]
    half_box_y_m = 0.5 * s.mpc.get("kin_box_y_m", spec.mpc["kin_box_y_m"])
    half_box_x_m = 0.5 * s.mpc.get("kin_box_x_m", spec.mpc["kin_box_x_m"])
    # the first support foot stands at -foot_distance / 2
    ys = [-0.5 * s.planner["foot_distance_m"]] + [f.y_m for f in s.footsteps]
    xs = [0.0] + [f.x_m for f in s.footsteps]
    for j in range(1, len(ys)):
        assert abs(abs(ys[j] - ys[j - 1]) - lateral_m) <= half_box_y_m + 1e-9
        assert abs(xs[j] - xs[j - 1]) <= half_box_x_m
    assert lateral_m == pytest.approx(0.18) == pytest.approx(s.planner["foot_distance_m"])


def test_run_flat_is_section_7_2():
    s = scenario("run_flat")
    steps = s.footsteps
    assert s.com_height_m == pytest.approx(0.70)
    assert all(f.com_height_m in (None, 0.70) for f in steps)
    modes = [f.mode for f in steps]
    first_run = modes.index("run")
    last_run = len(modes) - 1 - modes[::-1].index("run")
    assert first_run == 1                                   # one walking footstep first
    running = steps[first_run:last_run + 1]
    assert len(running) >= 10 and all(f.mode == "run" for f in running)
    assert all(f.single_support_s == 0.3 and f.transition_s == 0.15 for f in running)
    xs = [steps[first_run - 1].x_m] + [f.x_m for f in running]
    assert [b - a for a, b in zip(xs, xs[1:])] == pytest.approx([0.3] * len(running))
    # stopping: walking footsteps with shrinking strides after the last flight
    stop = [running[-1].x_m] + [f.x_m for f in steps[last_run + 1:]]
    strides = [b - a for a, b in zip(stop, stop[1:])]
    assert strides and all(m == "walk" for m in modes[last_run + 1:])
    assert all(a >= b > 0 for a, b in zip([0.3] + strides, strides))


def test_run_push_is_run_flat_with_the_papers_pushes():
    s, flat = scenario("run_push"), scenario("run_flat")
    assert s.footsteps == flat.footsteps and s.duration_s == flat.duration_s
    assert (s.mpc, s.planner, s.com_height_m) == (flat.mpc, flat.planner, flat.com_height_m)
    pushes = sorted(s.pushes, key=lambda p: p.t_s)
    assert [tuple(p.force_N) for p in pushes] == [(50.0, 75.0, 0.0), (0.0, 75.0, 0.0)]
    assert [p.duration_s for p in pushes] == [0.1, 0.1]
    assert pushes[1].t_s - pushes[0].t_s >= 2.0   # recovered from the first before the second
    assert flat.pushes == ()


def test_stairs_walk_run_is_section_7_3():
    s = scenario("stairs_walk_run")
    assert [(c.t_s, c.vx_mps) for c in s.command] == [(0.0, 0.3), (16.0, 1.15)]
    # the paper's step command: no acceleration limit on it (max_command_accel_mps2 0)
    assert s.planner == {"alpha": 0.4, "T_bar_s": 0.9, "L_bar_m": 0.3, "L_max_m": 0.35,
                         "max_command_accel_mps2": 0.0}
    assert 25.0 <= s.duration_s <= 35.0
    heights = sorted({p.z_m for p in s.terrain.patches})
    assert len(s.terrain.patches) >= 4 and len(heights) >= 3 and heights[0] == 0.0
    assert all(0.0 < b - a <= 0.1 + 1e-12 for a, b in zip(heights, heights[1:]))
    assert len(s.terrain.overhangs) == 1


def test_op3_experiment_is_section_8():
    s = scenario("op3_experiment")
    assert s.robot == "op3"
    assert [(c.t_s, c.vx_mps) for c in s.command] == [(0.0, 0.12)]
    assert s.planner == {"alpha": 0.4, "T_bar_s": 0.6, "L_bar_m": 0.07, "L_max_m": 0.15}
    assert s.mpc == {}                                   # the paper's OP3 MPC = robot defaults
    assert s.com_height_m == pytest.approx(0.22)
    floor, raised = sorted(s.terrain.patches, key=lambda p: p.x_m[0])
    assert len(s.terrain.patches) == 2 and floor.z_m == 0.0
    assert 0.0 < raised.z_m <= 0.03                      # "slightly elevated ground"
    assert floor.x_m[1] == raised.x_m[0]                 # the robot walks from one to the other
    assert len(s.terrain.overhangs) == 1


@pytest.mark.parametrize("stem, slope_deg", [("run_ramps", 8.0), ("hrp4_run_ramps_4deg", 4.0)])
def test_run_ramps_is_section_9_1(stem, slope_deg):
    # hrp4_run_ramps_4deg: the same plan and layout with the ramps at half the paper's slope
    s = scenario(stem)
    assert sorted(r.slope_deg for r in s.terrain.ramps) == [-slope_deg, slope_deg]
    assert [c.vx_mps for c in s.command] == [0.35, 1.1, 0.35]
    assert s.planner == {"alpha": 0.4, "T_bar_s": 0.7, "L_bar_m": 0.3, "L_max_m": 0.35,
                         "max_command_accel_mps2": 0.0}
    # the ramps join the patches around them without a step: ground continuous along x
    surfaces = sorted([(p.x_m, p.z_m, p.z_m) for p in s.terrain.patches]
                      + [(r.x_m, r.z_m, r.height_at_m(r.x_m[1])) for r in s.terrain.ramps])
    for (x_a, _, z_end), (x_b, z_start, _) in zip(surfaces, surfaces[1:]):
        assert x_a[1] == pytest.approx(x_b[0], abs=1e-9)
        assert z_end == pytest.approx(z_start, abs=1e-5)
    up = next(r for r in s.terrain.ramps if r.slope_deg > 0)
    assert up.z_m == 0.0
    rise_m = (up.x_m[1] - up.x_m[0]) * math.tan(math.radians(slope_deg))
    assert max(p.z_m for p in s.terrain.patches) == pytest.approx(rise_m, abs=1e-5)


def test_generic_files_match_their_titles():
    stairs = scenario("hrp4_stairs")
    heights = [p.z_m for p in sorted(stairs.terrain.patches, key=lambda p: p.x_m[0])]
    risers = [b - a for a, b in zip(heights, heights[1:])]
    assert sum(r == pytest.approx(0.08) for r in risers) >= 3          # three steps up
    assert sum(r == pytest.approx(-0.08) for r in risers) >= 3         # and three down
    assert stairs.command is not None
    push = scenario("hrp4_push_walk")
    (p,) = push.pushes
    assert p.force_N[0] == 0.0 and p.force_N[2] == 0.0 and abs(p.force_N[1]) >= 50.0
    assert p.duration_s == pytest.approx(0.1)
    assert scenario("hrp4_overhang").terrain.overhangs
    assert any(c.yaw_rate_radps for c in scenario("hrp4_turn").command)
    assert scenario("op3_walk").robot == "op3"
    flat = scenario("hrp4_walk_flat")
    assert flat.terrain.patches == () and flat.pushes == () and flat.command is not None
