"""IS-MPC on its own model (the paper's loop): walking, running, turning, stairs, ramps, pushes.

The point-mass VH-IP plant integrates the MPC's prediction model exactly with the first inputs,
so every assertion here is about the MPC: its constraints, its stability and its tracking.
"""
import functools

import numpy as np
import pytest

import mpc_plans as mp
from ismpc.fmus.mpc.params import HRP4_MPC

# The 7.1 plan alternates +/-0.09 m around the centre line (0.18 m between the feet); the
# kinematic box is centred on that displacement (see NOTES on the paper's l = 0.25 m).
PARAMS = HRP4_MPC.with_overrides({"lateral_displacement_m": 0.18})
G = PARAMS.gravity_mps2

CASES = {
    "walk_variable_height": (lambda: mp.walk_variable_height(), 20.0),
    "run_flat": (lambda: mp.run_flat(45), 20.0),
    "turning": (lambda: mp.turning_walk(0.3), 16.0),
    "stairs": (lambda: mp.stairs_walk()[0], 14.0),
    "ramps": (lambda: mp.run_ramps()[0], 14.0),
}


@functools.lru_cache(maxsize=None)
def closed_loop(name):
    """(plan, outputs, states, mpc) of a case run once on the model plant, shared by the tests."""
    make, duration = CASES[name]
    plan = make()
    outs, states, mpc = mp.closed_loop(plan, PARAMS, duration)
    assert len(outs) == int(round(duration / PARAMS.delta_s)), "the point mass fell"
    return plan, outs, states, mpc


@pytest.fixture(scope="module", params=sorted(CASES))
def run(request):
    return (request.param, *closed_loop(request.param))


def arrays(outs, states):
    support = np.array([o.phase != "flight" for o in outs])
    return (support, np.array([o.f_z_N for o in outs]), np.array([s.position_m for s in states]),
            np.array([o.zmp_m for o in outs]), np.array([o.com_acceleration_mps2 for o in outs]),
            np.array([o.com_height_ref_m for o in outs]))


def test_zmp_inside_moving_region_at_every_support_sample(run):
    _, plan, outs, _, mpc = run
    violations = [mp.moving_region_violation_m(o, plan, PARAMS) for o in outs]
    assert np.nanmax(violations) <= 1e-6
    assert mpc.state.fallbacks == 0


def test_vertical_force_bounds_and_ballistic_flight(run):
    name, plan, outs, states, _ = run
    support, f_z, com, _, acc, _ = arrays(outs, states)
    slopes = np.array([abs(np.sin(o_slope)) for o_slope in
                       [mp_slope(plan, o.t_s) for o in outs]])
    f_min = PARAMS.f_min_N + PARAMS.mass_kg * G * slopes / PARAMS.friction_coefficient
    assert np.all(f_z[support] >= f_min[support] - 1e-3)          # eq. (9), raised on ramps
    if name in ("run_flat", "ramps"):
        assert (~support).sum() > 100                             # there are flight phases
        assert np.all(np.abs(f_z[~support]) <= 1e-3)               # eq. (10)
        np.testing.assert_allclose(acc[~support], np.tile([0, 0, -G], ((~support).sum(), 1)), atol=1e-4)
        # the plant state in flight follows the parabola: second differences are -g delta^2
        idx = np.nonzero(~support[:-2] & ~support[1:-1] & ~support[2:])[0]
        second = com[idx + 2] - 2 * com[idx + 1] + com[idx]
        np.testing.assert_allclose(second, np.tile([0, 0, -G * PARAMS.delta_s**2], (len(idx), 1)),
                                   atol=1e-6)


def mp_slope(plan, t_s):
    from ismpc.fmus.mpc.timeline import sample_plan

    return float(sample_plan(plan, t_s, PARAMS.delta_s, 0).slope_rad[0])


def run_end_s(plan):
    """Start of the first walking footstep after the plan's last running one (inf: none), where a
    run's deceleration to a stop begins."""
    modes = [f.mode for f in plan.footsteps]
    last_run = max((i for i, m in enumerate(modes) if m == "run"), default=None)
    if last_run is None or last_run + 1 >= len(modes):
        return np.inf
    return plan.footsteps[last_run + 1].start_s


def test_com_bounded_with_respect_to_zmp(run):
    _, plan, outs, states, _ = run
    support, _, com, zmp, _, _ = arrays(outs, states)
    dist = np.linalg.norm(com[support, :2] - zmp[support, :2], axis=1)
    assert dist.max() < 0.25
    # no growth over the gait (a run's stop, a deceleration, is left out)
    t = np.array([o.t_s for o in outs])[support]
    first, second = np.array_split(dist[t < run_end_s(plan)], 2)
    assert second.max() <= 1.1 * first.max()


def test_on_ramps_the_com_runs_over_the_zmp_as_on_level_ground():
    """World coordinates (section 9): gravity is vertical and the ZMP lies on the patch, so a
    stance on an 8 deg ramp keeps the CoM as far from the ZMP as a level one; the patch frame's
    tangential gravity added to world coordinates would shift the ZMP by h sin(8 deg) = 9.7 cm."""
    plan, outs, states, mpc = closed_loop("ramps")
    outs, states = outs[:1100], states[:1100]     # the first 11 s: the ramps, before the stop
    assert len(outs) == 1100 and mpc.state.fallbacks == 0
    support, _, com, zmp, _, _ = arrays(outs, states)
    slope = np.array([mp_slope(plan, o.t_s) for o in outs])
    running = np.array([o.t_s > 2.5 for o in outs]) & support
    offset = com[:, 0] - zmp[:, 0]
    level, up, down = (np.abs(offset[running & sel]) for sel in (slope == 0, slope > 0, slope < 0))
    assert len(up) > 100 and len(down) > 100 and len(level) > 100
    for tilted in (up, down):
        assert tilted.max() == pytest.approx(level.max(), abs=0.01)
    assert abs(np.mean(offset[running & (slope > 0)]) - np.mean(offset[running & (slope == 0)])) < 0.01


def test_com_height_tracks_reference(run):
    name, _, outs, states, _ = run
    support, _, com, _, _, z_ref = arrays(outs, states)
    err = np.abs(com[1:, 2] - z_ref[:-1])
    if name in ("run_flat", "ramps"):
        # running: the CoM rises in flight and sinks in support (absorption / generation, 7.2)
        assert np.median(err) < 0.04 and err.max() < 0.13
    else:
        assert np.median(err) < 1e-3 and np.percentile(err, 95) < 0.012 and err.max() < 0.02


def test_walking_variable_height_reaches_each_reference():
    plan = mp.walk_variable_height()
    outs, states, _ = mp.closed_loop(plan, PARAMS, 20.0)
    com = np.array([s.position_m for s in states])
    t = np.array([o.t_s for o in outs])
    for f in plan.footsteps[2:]:
        end = f.start_s + 0.5 * f.single_support_s   # mid single support
        if end > t[-1]:
            break
        k = int(np.searchsorted(t, end)) - 1
        assert com[k, 2] == pytest.approx(f.z_m + f.com_height_m, abs=0.01)


def test_stairs_heights_follow_the_patches():
    plan, z_of = mp.stairs_walk()
    outs, states, _ = mp.closed_loop(plan, PARAMS, 14.0)
    com = np.array([s.position_m for s in states])
    zmp = np.array([o.zmp_m for o in outs])
    sup = ~np.isnan(zmp[:, 0])
    assert zmp[sup, 2].max() == pytest.approx(0.3, abs=1e-9)      # three 0.1 m steps up
    assert com[:, 2].max() == pytest.approx(1.0, abs=0.02)
    assert com[-1, 2] == pytest.approx(0.70, abs=0.01)            # and down again


def test_turning_uses_the_coupled_qp_and_follows_the_heading():
    plan = mp.turning_walk(0.3)
    outs, states, _ = mp.closed_loop(plan, PARAMS, 16.0)
    com = np.array([s.position_m for s in states])
    heading = np.unwrap(np.arctan2(np.diff(com[::50, 1]), np.diff(com[::50, 0])))
    assert heading[-1] - heading[2] > 1.5                          # it turned by > 85 deg


def test_footstep_adaptation_absorbs_a_push_that_fixed_footsteps_cannot():
    plan = mp.run_flat(45)
    pushes = ((4.0, (50, 75, 0), 0.1), (7.0, (0, 75, 0), 0.1))    # paper 7.2
    outs, states, mpc = mp.closed_loop(plan, PARAMS, 11.0, pushes=pushes)
    assert len(outs) == 1100 and mpc.state.fallbacks == 0
    moved = [np.abs(o.footsteps_m[1:, 1] - [plan.footsteps[i].y_m for i in o.footstep_indices[1:]]).max()
             for o in outs[400:600]]
    assert max(moved) > 0.03                                       # footsteps were adapted
    fixed = PARAMS.with_overrides({"footstep_adaptation": False})
    outs_f, _, _ = mp.closed_loop(plan, fixed, 11.0, pushes=pushes)
    assert len(outs_f) < 1100                                      # the point mass fell


def test_perturbed_state_each_tick_stays_bounded():
    plan = mp.walk_variable_height()
    outs, states, _ = mp.closed_loop(plan, PARAMS, 12.0, noise=(0.001, 0.003), seed=4)
    assert len(outs) == 1200
    support, _, com, zmp, _, _ = arrays(outs, states)
    assert np.linalg.norm(com[support, :2] - zmp[support, :2], axis=1).max() < 0.2
