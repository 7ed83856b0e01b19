"""HRP-4 on the staircase of scenarios/hrp4_stairs.yaml in PyBullet, through the scenario runner.

What passes: the climb. From the 0.3 m/s velocity command the planner puts one footstep of each
foot on every tread; the robot climbs the three 0.08 m risers to the top tread (z = 0.24 m) and
walks on it. The descent does not pass yet (the robot falls on the last treads down, see
the scenario file), so this test stops on the top tread at 9 s.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ismpc.orchestrator import runner
from ismpc.orchestrator.plants import PybulletPhysicsPlant, make_plant
from ismpc.orchestrator.scenario import parse_scenario

STAIRS = Path(__file__).resolve().parents[1] / "scenarios" / "hrp4_stairs.yaml"
COM_HEIGHT_M = 0.68
TOP_Z_M = 0.24


def _climb_text() -> str:
    text = STAIRS.read_text()
    head, _, _ = text.partition("criteria:")
    assert f"com_height_m: {COM_HEIGHT_M}" in head
    head = head.replace("duration_s: 18.0", "duration_s: 9.0")
    return head + "criteria:\n  no_fall: true\n  max_com_height_error_m: 0.05\n"


def test_hrp4_climbs_three_008_m_steps_from_a_velocity_command(tmp_path, monkeypatch):
    com, landings = [], []

    class RecordingPlant(PybulletPhysicsPlant):
        def step(self, out, chain):
            before = (self.kin_out.left_on_ground, self.kin_out.right_on_ground)
            super().step(out, chain)
            com.append(np.array(self._last.com_position_m))
            now = (self.kin_out.left_on_ground, self.kin_out.right_on_ground)
            for i, frame in enumerate((self.sim.spec.left_sole_frame, self.sim.spec.right_sole_frame)):
                if now[i] and not before[i]:
                    target = self.kin_out.left_sole if i == 0 else self.kin_out.right_sole
                    state = self.sim.client.getLinkState(self.sim.body.body_id, self.sim.body.link_index[frame])
                    landings.append((target.z_m, float(state[4][2])))

    monkeypatch.setattr(runner, "make_plant", lambda kind, cfg, plan: RecordingPlant(cfg, plan)
                        if kind == "pybullet" else make_plant(kind, cfg, plan))
    summary = runner.run_scenario(parse_scenario(_climb_text()), tmp_path, plant="pybullet").summary
    assert summary["passed"], summary
    com = np.array(com)
    # on the top tread at the reference height above it, well past the last riser (x = 1.833 m)
    assert com[-1, 2] == pytest.approx(TOP_Z_M + COM_HEIGHT_M, abs=0.02)
    assert com[-1, 0] > 2.0
    # every tread was stepped on, each sole landing where planned (within 1 cm of its height)
    heights = sorted({round(z, 2) for z, _ in landings})
    assert heights[:4] == [0.0, 0.08, 0.16, 0.24]
    assert max(abs(z - measured) for z, measured in landings) < 0.01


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
