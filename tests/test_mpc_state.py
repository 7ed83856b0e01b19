"""The CoM state the MPC starts a tick from: its own prediction, pulled toward the measurement."""
from types import SimpleNamespace

import numpy as np

from ismpc.orchestrator.config import PlantConfig
from ismpc.orchestrator.plant.mpc_state import mpc_com_state

PRED = (np.array([1.0, 0.1, 0.78]), np.array([0.9, 0.0, -0.3]))


def measured(contact: bool = False):
    return SimpleNamespace(com_position_m=np.array([0.9, 0.12, 0.80]),
                           com_velocity_mps=np.array([0.7, 0.02, -0.1]), sole_contact=contact)


def test_by_default_the_mpc_runs_on_its_own_model_but_for_a_flights_lateral_velocity():
    s = mpc_com_state(PRED, measured(), PlantConfig(), in_flight=False)
    np.testing.assert_array_equal(s.position_m, PRED[0])
    np.testing.assert_array_equal(s.velocity_mps, PRED[1])
    # in a clean flight the measured lateral velocity becomes the MPC's (flight_com_vy_gain 1)
    s = mpc_com_state(PRED, measured(), PlantConfig(), in_flight=True)
    np.testing.assert_array_equal(s.position_m, PRED[0])
    np.testing.assert_allclose(s.velocity_mps, [0.9, 0.02, -0.3])


def test_on_a_running_stance_only_the_vertical_velocity_moves_toward_the_measurement():
    s = mpc_com_state(PRED, measured(), PlantConfig(), in_flight=False, running_stance=True)
    np.testing.assert_array_equal(s.position_m, PRED[0])           # the servos' sag is left out
    np.testing.assert_allclose(s.velocity_mps, [0.9, 0.0, -0.3 + 0.6 * 0.2])
    off = mpc_com_state(PRED, measured(), PlantConfig(running_stance_vz_gain=0.0), False, True)
    np.testing.assert_array_equal(off.velocity_mps, PRED[1])


def test_in_a_ballistic_flight_only_the_vertical_state_moves_toward_the_measurement():
    s = mpc_com_state(PRED, measured(), PlantConfig(flight_com_z_gain=0.3, flight_com_vy_gain=0.0), in_flight=True)
    np.testing.assert_allclose(s.position_m, [1.0, 0.1, 0.78 + 0.3 * 0.02])
    np.testing.assert_allclose(s.velocity_mps, [0.9, 0.0, -0.3 + 0.3 * 0.2])


def test_in_a_ballistic_flight_the_horizontal_velocity_moves_toward_the_measurement():
    # the velocity a push in the flight gave the robot reaches the MPC; the positions stay its own
    s = mpc_com_state(PRED, measured(), PlantConfig(flight_com_vx_gain=0.5, flight_com_vy_gain=0.5), in_flight=True)
    np.testing.assert_array_equal(s.position_m, PRED[0])
    np.testing.assert_allclose(s.velocity_mps, [0.9 - 0.5 * 0.2, 0.0 + 0.5 * 0.02, -0.3])
    both = mpc_com_state(PRED, measured(), PlantConfig(flight_com_vx_gain=1.0, flight_com_vy_gain=1.0,
                                                     flight_com_z_gain=1.0),
                         in_flight=True)
    np.testing.assert_allclose(both.velocity_mps, measured().com_velocity_mps)
    np.testing.assert_allclose(both.position_m, [1.0, 0.1, 0.80])
    # on a running stance it does nothing: the stance leg's forces change the velocity there
    stance = mpc_com_state(PRED, measured(), PlantConfig(flight_com_vy_gain=1.0, running_stance_vz_gain=0.0),
                           in_flight=False, running_stance=True)
    np.testing.assert_array_equal(stance.velocity_mps, PRED[1])


def test_a_support_or_a_sole_touching_in_the_flight_leaves_the_prediction():
    plant = PlantConfig(flight_com_z_gain=1.0, running_stance_vz_gain=0.0, flight_com_vx_gain=1.0,
                        flight_com_vy_gain=1.0)
    for state in (mpc_com_state(PRED, measured(), plant, in_flight=False),
                  mpc_com_state(PRED, measured(contact=True), plant, in_flight=True)):
        np.testing.assert_array_equal(state.position_m, PRED[0])
        np.testing.assert_array_equal(state.velocity_mps, PRED[1])


def test_the_filter_gain_acts_on_every_axis_and_the_larger_gain_on_z_in_flight():
    s = mpc_com_state(PRED, measured(), PlantConfig(com_filter_gain=0.5, flight_com_z_gain=0.2,
                                                    flight_com_vy_gain=0.0), in_flight=True)
    np.testing.assert_allclose(s.position_m, [0.95, 0.11, 0.79])
    s = mpc_com_state(PRED, measured(), PlantConfig(com_filter_gain=0.1, flight_com_z_gain=1.0,
                                                    flight_com_vy_gain=0.0), in_flight=True)
    np.testing.assert_allclose(s.position_m, [0.99, 0.102, 0.80])
    np.testing.assert_allclose(s.velocity_mps, [0.88, 0.002, -0.1])


def test_a_running_stance_is_a_single_support_on_a_footstep_left_by_a_flight():
    from ismpc.fmus.common.plan import Footstep, Plan
    from ismpc.orchestrator.plant.mpc_state import is_running_stance

    plan = Plan((Footstep(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, "walk", 0.7, "both"),
                 Footstep(0.15, 0.09, 0.0, 0.0, 1.0, 0.5, 0.2, "walk", 0.7, "left"),
                 Footstep(0.45, -0.09, 0.0, 0.0, 1.7, 0.3, 0.15, "run", 0.7, "right")))
    def out(phase, next_index):
        return SimpleNamespace(phase=phase, next_footstep_index=next_index)
    assert is_running_stance(out("single", 3), plan)         # on the footstep at 0.45 m, a flight next
    assert not is_running_stance(out("flight", 3), plan)
    assert not is_running_stance(out("single", 2), plan)     # on the walking footstep at 0.15 m
    assert not is_running_stance(out("single", 0), plan)


def test_walking_the_horizontal_velocity_moves_by_the_error_beyond_the_noise_band():
    """walking_com_velocity_gain 0.3 on the part of the error beyond 0.05 m/s: x is 0.2 m/s off
    (0.15 beyond the band), y 0.02 m/s (inside it: noise, left out); z and the positions stay."""
    s = mpc_com_state(PRED, measured(), PlantConfig(), in_flight=False, walking=True)
    np.testing.assert_array_equal(s.position_m, PRED[0])
    np.testing.assert_allclose(s.velocity_mps, [0.9 - 0.3 * 0.15, 0.0, -0.3])
    s = mpc_com_state(PRED, measured(), PlantConfig(walking_velocity_band_mps=0.0), in_flight=False,
                      walking=True)
    np.testing.assert_allclose(s.velocity_mps, [0.9 - 0.3 * 0.2, 0.3 * 0.02, -0.3])
    off = mpc_com_state(PRED, measured(), PlantConfig(walking_com_velocity_gain=0.0), in_flight=False,
                        walking=True)
    np.testing.assert_array_equal(off.velocity_mps, PRED[1])


def test_walking_ticks_are_a_preview_away_from_any_running_step_also_through_a_sliding_window():
    from ismpc.orchestrator.plant.mpc_state import WalkingTicks

    def step(start, mode):
        return SimpleNamespace(mode=mode, start_s=start, end_s=start + 0.45)

    plan = SimpleNamespace(footsteps=[step(0.0, "walk"), step(3.0, "run"), step(3.45, "run"), step(3.9, "walk")])
    ticks = WalkingTicks(1.8)
    assert ticks.walking(plan, 1.0)                 # the run starts 2.0 s ahead
    assert not ticks.walking(plan, 1.3)             # 1.7 s ahead
    assert not ticks.walking(plan, 2.0)             # (the ticks come every period: both runs seen)
    # a window that starts at the current support no longer holds the run: it is remembered
    window = SimpleNamespace(footsteps=[step(3.9, "walk")])
    assert not ticks.walking(window, 5.6)           # 1.7 s after the run's end (3.9 s)
    assert ticks.walking(window, 5.8)
