"""The pushes of the shipped push files are sized right: on the MPC's own VH-IP model (the
paper's loop, pushes as velocity impulses) the gait withstands them by adapting its footsteps,
and the same pushes make it diverge when the footsteps are pinned to the plan (paper 7.2:
"the same pushes would destabilize the robot if step adaptation was removed").
"""
from __future__ import annotations

import numpy as np
import pytest

import mpc_plans as mp
from ismpc.orchestrator.config import resolve
from test_scenarios_files_plans import planned


def _loop(stem: str, adaptation: bool, with_pushes: bool = True):
    s, _, plan = planned(stem)
    params = resolve(s).mpc.with_overrides({"footstep_adaptation": adaptation})
    pushes = [(p.t_s, np.asarray(p.force_N, float), p.duration_s) for p in s.pushes] \
        if with_pushes else []
    outs, states, _ = mp.closed_loop(plan, params, s.duration_s, pushes=pushes)
    n_ticks = int(round(s.duration_s / params.delta_s))
    com = np.array([st.position_m for st in states])
    zmp = np.array([o.zmp_m for o in outs])
    return s, outs, com, zmp, n_ticks


@pytest.mark.parametrize("stem", ["run_push", "hrp4_push_walk"])
def test_footstep_adaptation_absorbs_the_pushes(stem):
    s, outs, com, zmp, n_ticks = _loop(stem, adaptation=True)
    assert len(outs) == n_ticks                        # never diverged
    assert not any(o.fallback for o in outs)           # every QP feasible
    support = ~np.isnan(zmp[:, 0])
    assert np.max(np.linalg.norm(com[support, :2] - zmp[support, :2], axis=1)) < 0.2
    assert com[-1, 0] - com[0, 0] >= s.criteria.min_progress_m
    # the pushes moved the footsteps: QP-xy placed some of them more than 2 cm sideways of where
    # it puts them without the pushes (run_push: 5.6 cm, near the 6 cm of the kinematic box)
    _, outs_free, _, _, _ = _loop(stem, adaptation=True, with_pushes=False)
    assert _largest_lateral_shift_m(outs, outs_free) > 0.02


def _largest_lateral_shift_m(outs, outs_free) -> float:
    """Largest |y| difference of a footstep between two runs of the same plan, tick by tick."""
    shift = 0.0
    for o, o_free in zip(outs, outs_free):
        free = dict(zip(o_free.footstep_indices, np.asarray(o_free.footsteps_m)[:, 1]))
        for j, y in zip(o.footstep_indices, np.asarray(o.footsteps_m)[:, 1]):
            if j in free:
                shift = max(shift, abs(y - free[j]))
    return shift


@pytest.mark.parametrize("stem", ["run_push", "hrp4_push_walk"])
def test_the_same_pushes_topple_the_gait_with_pinned_footsteps(stem):
    s, outs, com, _, n_ticks = _loop(stem, adaptation=False)
    assert len(outs) < n_ticks                         # the CoM left its support (1 m)
    push_s = min(p.t_s for p in s.pushes)
    assert outs[-1].t_s > push_s                       # after a push, not before
    # without the pushes the pinned plan is walked to the end
    _, outs_free, _, _, _ = _loop(stem, adaptation=False, with_pushes=False)
    assert len(outs_free) == n_ticks
