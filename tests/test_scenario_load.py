"""Scenario files load into the expected dataclasses; defaults and `--set` overrides."""
from pathlib import Path

import pytest

from ismpc.fmus.common.terrain import Overhang, Patch, Ramp, Terrain
from ismpc.orchestrator.scenario.load import (CommandSegment, Criteria, FootstepSpec, Push, Scenario,
                                         ScenarioError, default_com_height_m, load_scenario,
                                         parse_scenario)

DATA = Path(__file__).parent / "data"
EXAMPLE_TERRAIN = Terrain(
    patches=(Patch((-1.0, 2.0), (-1.5, 1.5), 0.0), Patch((2.0, 2.3), (-1.5, 1.5), 0.06)),
    ramps=(Ramp((4.0, 5.0), (-1.5, 1.5), 0.0, 8.0),),
    overhangs=(Overhang((6.0, 6.6), (-1.5, 1.5), (1.25, 1.6)),),
)
MINIMAL = "robot: hrp4\nduration_s: 5\ncommand:\n  - {t_s: 0, vx_mps: 0.3}\n"


def test_example_with_command_loads_as_documented():
    path = DATA / "scenario_example_command.yaml"
    s = load_scenario(path)
    assert s == Scenario(
        name="stairs-walk-run", robot="hrp4", duration_s=30.0, seed=0, terrain=EXAMPLE_TERRAIN,
        command=(CommandSegment(0.0, 0.3), CommandSegment(16.0, 1.15, com_height_m=0.70)),
        planner={"alpha": 0.4, "T_bar_s": 0.9, "L_bar_m": 0.3, "L_max_m": 0.35},
        footsteps=None, com_height_m=0.70,
        pushes=(Push(6.0, 0.1, (50.0, 75.0, 0.0)),),
        criteria=Criteria(no_fall=True, min_progress_m=6.0, no_overhang_contact=True,
                          max_com_height_error_m=0.05, max_speed_error_mps=0.15),
        mpc={}, plant={}, source_path=path,
    )
    # numbers are floats even when written as integers (force_N: [50, 75, 0])
    assert all(type(f) is float for f in s.pushes[0].force_N)
    assert type(s.seed) is int


def test_example_with_footsteps_loads_as_documented():
    s = load_scenario(DATA / "scenario_example_footsteps.yaml")
    assert s.name == "scenario_example_footsteps"   # no `name`: the file's stem
    assert s.command is None
    assert s.footsteps == (
        FootstepSpec(0.15, -0.09, 0.5, 0.2, "walk", yaw_rad=0.0, com_height_m=0.70),
        FootstepSpec(0.30, 0.09, 0.3, 0.15, "run", yaw_rad=0.0, com_height_m=None),
    )
    assert s.terrain == EXAMPLE_TERRAIN
    assert s.criteria.max_speed_error_mps is None


def test_defaults_flat_terrain_seed_zero_robot_com_height(tmp_path):
    path = tmp_path / "walk-flat.yaml"
    path.write_text(MINIMAL)
    s = load_scenario(path)
    assert (s.name, s.seed, s.terrain, s.pushes, s.mpc, s.plant) == (
        "walk-flat", 0, Terrain(), (), {}, {})
    assert s.criteria == Criteria(no_fall=True)
    # the robot's default: HRP-4 stance CoM height from robots/hrp4/robot.yaml
    assert s.com_height_m == pytest.approx(default_com_height_m("hrp4"))
    assert 0.6 < s.com_height_m < 0.85
    op3 = parse_scenario(MINIMAL.replace("hrp4", "op3"))
    assert 0.15 < op3.com_height_m < 0.3


def test_null_means_default():
    s = parse_scenario(MINIMAL + "terrain:\npushes:\nseed:\ncom_height_m: ~\nmpc:\n")
    assert (s.terrain, s.pushes, s.seed, s.mpc) == (Terrain(), (), 0, {})


def test_exponent_without_dot_is_a_number():
    s = parse_scenario(MINIMAL + "mpc: {alpha_z: 1e-5, beta_xy: 1E+4}\n")
    assert s.mpc == {"alpha_z": 1e-5, "beta_xy": 1e4}


def test_set_overrides_apply_after_the_file_in_order():
    path = DATA / "scenario_example_command.yaml"
    s = load_scenario(path, ["command[1].vx_mps=0.9", "mpc.solver=proxqp", "duration_s=3",
                             "duration_s=4", "criteria.min_progress_m=1.5",
                             "terrain.ramps[0].slope_deg=-8", "pushes[0].force_N=[0, 75, 0]"])
    assert s.command[1] == CommandSegment(16.0, 0.9, com_height_m=0.70)
    assert s.command[0] == CommandSegment(0.0, 0.3)   # untouched
    assert s.mpc == {"solver": "proxqp"}
    assert s.duration_s == 4.0                        # the last --set wins
    assert s.criteria.min_progress_m == 1.5
    assert s.terrain.ramps[0].slope_deg == -8.0
    assert s.pushes[0].force_N == (0.0, 75.0, 0.0)
    assert s.planner["alpha"] == 0.4                  # from the file


def test_set_can_append_list_entries_and_remove_keys():
    s = load_scenario(DATA / "scenario_example_both.yaml",
                      ["footsteps=null", "command[2].t_s=20", "command[2].vx_mps=0.5",
                       "pushes[1]={t_s: 8, duration_s: 0.1, force_N: [0, 75, 0]}"])
    assert s.footsteps is None
    assert s.command[2] == CommandSegment(20.0, 0.5)
    assert s.pushes[1] == Push(8.0, 0.1, (0.0, 75.0, 0.0))


def test_set_creates_missing_sections(tmp_path):
    path = tmp_path / "a.yaml"
    path.write_text(MINIMAL)
    s = load_scenario(path, ["plant.gui=true", "planner.T_bar_s=0.7", "terrain.patches[0]="
                             "{x_m: [0, 1], y_m: [-1, 1], z_m: 0.1}"])
    assert s.plant == {"gui": True}
    assert s.planner == {"T_bar_s": 0.7}
    assert s.terrain.patches == (Patch((0.0, 1.0), (-1.0, 1.0), 0.1),)


def test_scenario_error_is_a_config_error_with_all_problems(tmp_path):
    from ismpc.fmus.common.errors import ConfigError

    path = tmp_path / "bad.yaml"
    path.write_text("robot: hrp5\nduration_s: -1\n")
    with pytest.raises(ConfigError) as info:
        load_scenario(path)
    assert isinstance(info.value, ScenarioError)
    assert [p.key_path for p in info.value.problems] == ["robot", "", "duration_s"]
    assert str(info.value).splitlines()[0].startswith(f"{path}:1: robot: unknown robot 'hrp5'")
