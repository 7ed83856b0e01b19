"""Walking in PyBullet through the scenario runner: HRP-4 and OP3, the physical robot in the loop.

Each run goes through run_scenario(..., plant="pybullet") (planner, IS-MPC, kinematic controller,
PyBullet at 1 kHz); a recording plant keeps, per tick, the measured CoM, the MPC's CoM and at each
touchdown the landed sole's tilt, so that the tests check the physics, not only the criteria.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pytest

from ismpc.fmus.mpc.params import GRAVITY_MPS2
from ismpc.orchestrator import runner
from ismpc.orchestrator.cosim.inprocess_chain import InProcessChain
from ismpc.orchestrator.config import resolve
from ismpc.orchestrator.plant.adapters import PybulletPhysicsPlant, make_plant
from ismpc.orchestrator.scenario.load import parse_scenario


@dataclass
class Record:
    t_s: list = field(default_factory=list)
    com_m: list = field(default_factory=list)          # measured whole-body CoM
    mpc_com_m: list = field(default_factory=list)      # the MPC's CoM for the same instant
    landing_tilt_rad: list = field(default_factory=list)   # sole tilt 0.1 s after each touchdown
    landing_height_m: list = field(default_factory=list)   # sole height minus planned footstep height


def _sole_tilt_and_height(plant: PybulletPhysicsPlant, side: str) -> tuple[float, float]:
    sim = plant.sim
    frame = sim.spec.left_sole_frame if side == "left" else sim.spec.right_sole_frame
    state = sim.client.getLinkState(sim.body.body_id, sim.body.link_index[frame])
    normal = np.array(sim.client.getMatrixFromQuaternion(state[5])).reshape(3, 3)[:, 2]
    return float(np.arccos(np.clip(normal[2], -1.0, 1.0))), float(state[4][2])


def _run(text: str, tmp_path, monkeypatch) -> tuple[dict, Record]:
    """run_scenario on the PyBullet plant, recording the plant's state at each tick."""
    record = Record()

    class RecordingPlant(PybulletPhysicsPlant):
        def step(self, out, chain):
            was_on_ground = (self.kin_out.left_on_ground, self.kin_out.right_on_ground)
            super().step(out, chain)
            record.t_s.append(self.t_s)
            record.com_m.append(np.array(self._last.com_position_m))
            record.mpc_com_m.append(np.array(out.com_position_m))
            now = (self.kin_out.left_on_ground, self.kin_out.right_on_ground)
            for i, side in enumerate(("left", "right")):
                if now[i] and not was_on_ground[i]:
                    self._landing = (side, self.t_s + 0.1, self.kin_out.left_sole if i == 0
                                     else self.kin_out.right_sole)
            landing = getattr(self, "_landing", None)
            if landing is not None and self.t_s >= landing[1] - 1e-9:
                tilt, z = _sole_tilt_and_height(self, landing[0])
                record.landing_tilt_rad.append(tilt)
                record.landing_height_m.append(z - landing[2].z_m)
                self._landing = None

    def recording_plant(kind, cfg, plan):
        return RecordingPlant(cfg, plan) if kind == "pybullet" else make_plant(kind, cfg, plan)

    monkeypatch.setattr(runner, "make_plant", recording_plant)
    result = runner.run_scenario(parse_scenario(text), tmp_path, plant="pybullet")
    return result.summary, record


def _speed_mps(record: Record, t0_s: float, t1_s: float) -> float:
    t = np.array(record.t_s)
    x = np.array(record.com_m)[:, 0]
    return float((np.interp(t1_s, t, x) - np.interp(t0_s, t, x)) / (t1_s - t0_s))


def test_standing_in_the_start_posture_is_quiet():
    """The plant starts exactly where the kinematic controller put the robot: CoM over the feet
    midpoint at the reference height, both feet loaded, and holding the targets keeps it there."""
    sc = parse_scenario("name: stand\nrobot: hrp4\nduration_s: 3.0\ncom_height_m: 0.72\n"
                        "command:\n  - {t_s: 0.0, vx_mps: 0.0}\n")
    cfg = resolve(sc)
    plant = PybulletPhysicsPlant(cfg, InProcessChain(cfg).plan)
    try:
        start = plant.sim.measure()
        np.testing.assert_allclose(start.com_position_m, [0.0, 0.0, 0.72], atol=1e-4)
        weight_N = cfg.robot.mass_kg * GRAVITY_MPS2
        for _ in range(300):
            plant.sim.step(0.01, plant.joint_targets)
            m = plant.sim.measure()
            assert not m.fallen, m.fall_reason
        assert np.linalg.norm(m.com_position_m - start.com_position_m) < 0.003
        assert np.linalg.norm(m.com_velocity_mps) < 0.01
        assert m.total_force_N == pytest.approx(weight_N, rel=0.03)
        assert min(m.left_force_N, m.right_force_N) > 0.35 * weight_N
        np.testing.assert_allclose(m.zmp_m[:2], m.com_position_m[:2], atol=0.01)
    finally:
        plant.close()


HRP4_WALK = """name: hrp4_walk
robot: hrp4
duration_s: 10.0
com_height_m: 0.70
command:
  - {t_s: 0.0, vx_mps: 0.3}
criteria: {no_fall: true, min_progress_m: 2.2, max_com_height_error_m: 0.02}
"""


def test_hrp4_walks_on_flat_ground_at_the_commanded_speed(tmp_path, monkeypatch):
    summary, rec = _run(HRP4_WALK, tmp_path, monkeypatch)
    assert summary["passed"], summary
    assert rec.t_s[-1] == pytest.approx(10.0)
    # cruise speed of the CoM over the last 5 s (whole steps of 0.94 s) within 10 % of 0.3 m/s
    assert _speed_mps(rec, 5.0, 9.7) == pytest.approx(0.3, rel=0.1)
    com, mpc = np.array(rec.com_m), np.array(rec.mpc_com_m)
    assert np.max(np.abs(com[:, 2] - 0.70)) < 0.01        # CoM height held at the reference
    assert np.max(np.linalg.norm(com - mpc, axis=1)) < 0.02   # the robot follows the MPC's CoM
    assert np.max(np.abs(com[:, 1])) < 0.12                # lateral sway between the feet
    # both feet land flat and on the ground: 9 touchdowns or more
    assert len(rec.landing_tilt_rad) >= 9
    assert np.max(rec.landing_tilt_rad) < np.radians(2.0)
    assert np.max(np.abs(rec.landing_height_m)) < 0.005
    assert summary["metrics"]["qp_failures"] == 0


# paper section 7.1: 0.15 m steps, 0.5 s single + 0.2 s double support, CoM height 0.70 m for four
# footsteps, 0.77 m for four, then 0.02 m lower at each footstep down to 0.58 m
HEIGHTS_M = [0.70] * 4 + [0.77] * 4 + [0.75, 0.73, 0.71, 0.69, 0.67, 0.65, 0.63, 0.61, 0.59] + [0.58] * 3
VARIABLE_HEIGHT = """name: hrp4_variable_height
robot: hrp4
duration_s: 16.0
com_height_m: 0.70
planner: {foot_distance_m: 0.18}
mpc: {lateral_displacement_m: 0.18}
footsteps:
""" + "".join(
    f"  - {{x_m: {0.15 * (k + 1):.2f}, y_m: {0.09 if k % 2 == 0 else -0.09}, single_support_s: 0.5, "
    f"transition_s: 0.2, mode: walk, com_height_m: {h}}}\n" for k, h in enumerate(HEIGHTS_M)) + """criteria:
  no_fall: true
  min_progress_m: 2.7
  max_com_height_error_m: 0.03
"""


def test_hrp4_follows_the_paper_variable_com_height_walk(tmp_path, monkeypatch):
    """Paper section 7.1: the CoM rises to 0.77 m, then crouches to 0.58 m while walking."""
    summary, rec = _run(VARIABLE_HEIGHT, tmp_path, monkeypatch)
    assert summary["passed"], summary
    com, mpc = np.array(rec.com_m), np.array(rec.mpc_com_m)
    t = np.array(rec.t_s)
    assert np.max(np.abs(com[:, 2] - mpc[:, 2])) < 0.02
    assert com[(t > 4.0) & (t < 8.0), 2].max() > 0.76      # it rose to the 0.77 m steps ...
    assert com[-1, 2] == pytest.approx(0.58, abs=0.01)     # ... and walks crouched at 0.58 m
    assert com[-1, 0] == pytest.approx(3.0, abs=0.1)       # standing over the last footsteps
    assert np.max(rec.landing_tilt_rad) < np.radians(2.0)


def test_hrp4_absorbs_a_lateral_push_while_walking(tmp_path, monkeypatch):
    """A 60 N push for 0.1 s to the left: the MPC, fed the estimated velocity, adapts the footsteps
    and the whole-body tracking keeps the robot on its gait; it keeps walking at the commanded speed."""
    text = HRP4_WALK.replace("name: hrp4_walk", "name: hrp4_push").replace(
        "criteria:", "pushes:\n  - {t_s: 4.0, duration_s: 0.1, force_N: [0.0, 60.0, 0.0]}\ncriteria:")
    summary, rec = _run(text, tmp_path, monkeypatch)
    assert summary["passed"], summary
    com = np.array(rec.com_m)
    t = np.array(rec.t_s)
    assert _speed_mps(rec, 5.0, 9.7) == pytest.approx(0.3, rel=0.15)
    assert np.max(np.abs(com[t > 4.0, 1])) < 0.2      # pushed aside, not over


OP3_WALK = """name: op3_walk
robot: op3
duration_s: 8.0
command:
  - {t_s: 0.0, vx_mps: 0.12}
criteria: {no_fall: true, min_progress_m: 0.6, max_com_height_error_m: 0.01}
"""


def test_op3_walks_with_the_paper_section_8_gait(tmp_path, monkeypatch):
    """OP3, delta 0.025 s, 0.07 m steps, CoM 0.22 m: it walks at the commanded 0.12 m/s."""
    summary, rec = _run(OP3_WALK, tmp_path, monkeypatch)
    assert summary["passed"], summary
    assert _speed_mps(rec, 3.0, 7.8) == pytest.approx(0.12, rel=0.15)
    com = np.array(rec.com_m)
    assert np.max(np.abs(com[:, 2] - 0.22)) < 0.005
    assert np.max(rec.landing_tilt_rad) < np.radians(3.0)


PUSHED_WALK = """name: hrp4_pushed
robot: hrp4
duration_s: 10.0
command:
  - {t_s: 0.0, vx_mps: 0.3}
pushes:
  - {t_s: 5.0, duration_s: 0.1, force_N: [0.0, 100.0, 0.0]}
criteria: {no_fall: true, min_progress_m: 2.2}
"""


def _mpc_vy_mps(run_dir) -> dict[float, float]:
    """The MPC's lateral CoM velocity by tick time (its log)."""
    from ismpc.orchestrator.log.mcap_log import read_log

    d = read_log(run_dir / "hrp4_pushed" / "log.mcap", topics=["/mpc/output"])
    return {round(t, 3): m["com_velocity_mps"][1] for t, m in d["/mpc/output"]}


def test_a_pushed_walk_recovers_closed_loop_and_falls_open_loop(tmp_path, monkeypatch):
    """(0, 100, 0) N for 0.1 s (0.26 m/s sideways) in a single support. The MPC's horizontal
    velocity is pulled to the estimate by the part of the error beyond the estimate's noise band
    (plant.walking_com_velocity_gain, walking_velocity_band_mps): before the push the walk is the
    open-loop one to the bit, after it the MPC's lateral velocity follows the push and the robot
    walks on at the command; open loop (gain 0) the MPC keeps its own model's state and the robot
    falls."""
    summary, rec = _run(PUSHED_WALK, tmp_path / "closed", monkeypatch)
    assert summary["passed"], summary
    assert _speed_mps(rec, 7.0, 9.9) == pytest.approx(0.3, rel=0.15)
    open_loop = PUSHED_WALK.replace("criteria:", "plant: {walking_com_velocity_gain: 0.0}\ncriteria:")
    summary, _ = _run(open_loop, tmp_path / "open", monkeypatch)
    assert not summary["passed"] and summary["metrics"]["fell_at_s"] is not None
    closed, opened = _mpc_vy_mps(tmp_path / "closed"), _mpc_vy_mps(tmp_path / "open")
    before = [t for t in closed if 1.0 <= t < 5.0]
    after = [t for t in closed if 5.0 <= t <= 6.0]
    assert max(abs(closed[t] - opened[t]) for t in before) <= 1e-9
    assert max(abs(closed[t] - opened[t]) for t in after) > 0.05
