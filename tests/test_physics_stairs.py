"""HRP-4 on the staircase of scenarios/hrp4_stairs.yaml in PyBullet, through the scenario runner.

From the 0.3 m/s velocity command the planner puts one footstep of each foot on every tread; the
robot climbs the three 0.08 m risers to the top tread (z = 0.24 m), walks on it, descends the
three risers and walks on the floor past them, without a fall.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ismpc.orchestrator import runner
from ismpc.orchestrator.plant.adapters import PybulletPhysicsPlant, make_plant
from ismpc.orchestrator.scenario.load import parse_scenario

STAIRS = Path(__file__).resolve().parents[1] / "scenarios" / "hrp4_stairs.yaml"
COM_HEIGHT_M = 0.68
LAST_RISER_X_M = 4.089
TREADS_M = [0.0, 0.08, 0.16, 0.24, 0.16, 0.08, 0.0]     # up, the top, down, the floor


def _stairs_text() -> str:
    text = STAIRS.read_text()
    head, _, _ = text.partition("criteria:")
    assert f"com_height_m: {COM_HEIGHT_M}" in head and "duration_s: 18.0" in head
    return head + "criteria:\n  no_fall: true\n  max_com_height_error_m: 0.05\n"


@pytest.mark.xfail(strict=True, reason="falls at 5.0 s on the stairs in the drive-limited plant, without the soles' former extra spinning friction")
def test_hrp4_walks_up_and_down_three_008_m_steps_from_a_velocity_command(tmp_path, monkeypatch):
    com, landings, tilts_rad = [], [], []

    class RecordingPlant(PybulletPhysicsPlant):
        def step(self, out, chain):
            before = (self.kin_out.left_on_ground, self.kin_out.right_on_ground)
            super().step(out, chain)
            com.append(np.array(self._last.com_position_m))
            now = (self.kin_out.left_on_ground, self.kin_out.right_on_ground)
            for i, frame in enumerate((self.sim.spec.left_sole_frame, self.sim.spec.right_sole_frame)):
                if not now[i]:
                    continue
                target = self.kin_out.left_sole if i == 0 else self.kin_out.right_sole
                state = self.sim.client.getLinkState(self.sim.body.body_id, self.sim.body.link_index[frame])
                measured = np.array(self.sim.client.getMatrixFromQuaternion(state[5])).reshape(3, 3)
                normal = measured[:, 2] @ target.rotation()[:, 2]        # cos of the sole's tilt
                tilts_rad.append(float(np.arccos(min(1.0, normal))))
                if not before[i]:
                    landings.append((target.z_m, float(state[4][2])))

    monkeypatch.setattr(runner, "make_plant", lambda kind, cfg, plan: RecordingPlant(cfg, plan)
                        if kind == "pybullet" else make_plant(kind, cfg, plan))
    summary = runner.run_scenario(parse_scenario(_stairs_text()), tmp_path, plant="pybullet").summary
    assert summary["passed"], summary
    com = np.array(com)
    # on the floor past the last riser, at the reference height above it
    assert com[-1, 0] > LAST_RISER_X_M + 0.5
    assert com[-1, 2] == pytest.approx(COM_HEIGHT_M, abs=0.02)
    assert com[:, 2].max() == pytest.approx(0.24 + COM_HEIGHT_M, abs=0.02)   # over the top tread
    # every tread stepped on, up and then down, each sole landing where planned (within 1 cm)
    visited = [z for k, (z, _) in enumerate(landings) if k == 0 or abs(z - landings[k - 1][0]) > 1e-6]
    assert np.allclose(visited, TREADS_M, atol=1e-6), visited
    assert max(abs(z - measured) for z, measured in landings) < 0.01
    # the soles on the ground keep their planned tilt (flat, or the heel lift): the robot does not
    # rock about a sole edge (a tip about the stance toe of 10 deg preceded a fall on the way down)
    assert max(tilts_rad) < np.radians(2.0)


OVERHANG = Path(__file__).resolve().parents[1] / "scenarios" / "hrp4_overhang.yaml"


def test_hrp4_crouches_under_the_overhang_and_stands_up_past_it(tmp_path, monkeypatch):
    """scenarios/hrp4_overhang.yaml in PyBullet: the upright head (1.445 m) would hit the 1.40 m
    overhang bottom; the robot walks under it at h = 0.65 m and stands up again past it."""
    com = []

    class RecordingPlant(PybulletPhysicsPlant):
        def step(self, out, chain):
            super().step(out, chain)
            com.append(np.array(self._last.com_position_m))

    monkeypatch.setattr(runner, "make_plant", lambda kind, cfg, plan: RecordingPlant(cfg, plan)
                        if kind == "pybullet" else make_plant(kind, cfg, plan))
    scenario = parse_scenario(OVERHANG.read_text())
    (overhang,) = scenario.terrain.overhangs
    bottom_m = overhang.z_m[0]
    summary = runner.run_scenario(scenario, tmp_path, plant="pybullet").summary
    assert summary["passed"], summary
    com = np.array(com)
    head_above_com_m = 1.445 - 0.760        # robots/hrp4/robot.yaml: head top and CoM in the stance
    assert com[0, 2] + head_above_com_m > bottom_m + 0.03      # standing upright it would hit
    under = (com[:, 0] > overhang.x_m[0]) & (com[:, 0] < overhang.x_m[1])
    assert under.any()
    assert com[under, 2].max() + head_above_com_m < bottom_m   # crouched, the head passes below
    assert com[under, 2].min() == pytest.approx(0.65, abs=0.02)
    assert com[-1, 0] > overhang.x_m[1] + 0.5                   # past it, standing up again
    assert com[-1, 2] == pytest.approx(0.76, abs=0.02)


WALK_RUN = Path(__file__).resolve().parents[1] / "scenarios" / "paper" / "stairs_walk_run.yaml"


@pytest.mark.xfail(strict=True, reason="stairs_walk_run falls at 5.8 s in the drive-limited plant")
def test_hrp4_walks_the_paper_stairs_and_crouches_under_the_overhang_to_the_run_command(tmp_path, monkeypatch):
    """The walking part of scenarios/paper/stairs_walk_run.yaml (paper section 7.3) in PyBullet: two
    0.1 m risers up, two down, and the crouch to h = 0.58 m under the 1.33 m overhang that begins on
    the last tread, to the switch of the command to running at 16 s, without a fall."""
    com, tilts_rad = [], []

    class RecordingPlant(PybulletPhysicsPlant):
        def step(self, out, chain):
            super().step(out, chain)
            com.append(np.array(self._last.com_position_m))
            for i, frame in enumerate((self.sim.spec.left_sole_frame, self.sim.spec.right_sole_frame)):
                if (self.kin_out.left_on_ground, self.kin_out.right_on_ground)[i]:
                    target = self.kin_out.left_sole if i == 0 else self.kin_out.right_sole
                    state = self.sim.client.getLinkState(self.sim.body.body_id, self.sim.body.link_index[frame])
                    measured = np.array(self.sim.client.getMatrixFromQuaternion(state[5])).reshape(3, 3)
                    tilts_rad.append(float(np.arccos(min(1.0, measured[:, 2] @ target.rotation()[:, 2]))))

    monkeypatch.setattr(runner, "make_plant", lambda kind, cfg, plan: RecordingPlant(cfg, plan)
                        if kind == "pybullet" else make_plant(kind, cfg, plan))
    text = WALK_RUN.read_text()
    assert "com_height_m: 0.70" in text and "{t_s: 16.0, vx_mps: 1.15}" in text
    head, _, _ = text.partition("criteria:")
    scenario = parse_scenario(head + "criteria:\n  no_fall: true\n  no_overhang_contact: true\n"
                              "  max_com_height_error_m: 0.05\n", overrides=["duration_s=16.0"])
    (overhang,) = scenario.terrain.overhangs
    summary = runner.run_scenario(scenario, tmp_path, plant="pybullet").summary
    assert summary["passed"], summary
    com = np.array(com)
    assert com[:, 2].max() == pytest.approx(0.2 + 0.70, abs=0.02)       # over the top tread
    head_above_com_m = 1.445 - 0.760        # robots/hrp4/robot.yaml: head top and CoM in the stance
    bottom_m = overhang.z_m[0]
    assert 0.70 + head_above_com_m > bottom_m + 0.05                   # upright, the head would hit it
    under = (com[:, 0] > overhang.x_m[0]) & (com[:, 0] < overhang.x_m[1])
    assert under.any()
    assert com[under, 2].max() + head_above_com_m < bottom_m          # crouched, the head passes below
    assert com[under, 2].min() == pytest.approx(0.58, abs=0.02)
    assert com[-1, 0] > overhang.x_m[1] + 0.9                         # past it, on the floor
    assert com[-1, 2] == pytest.approx(0.70, abs=0.02)                # standing up again
    # the soles on the ground keep their planned tilt: no rocking about a sole edge
    assert max(tilts_rad) < np.radians(2.0)
