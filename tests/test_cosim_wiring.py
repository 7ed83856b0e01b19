"""The co-simulation wiring table and its check, against the FMUs' declared variable tables."""
from __future__ import annotations

from dataclasses import replace

import pytest

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.fmi.kinematics_io import N_JOINTS
from ismpc.fmus.fmi.kinematics_io import VARIABLES as KINEMATICS
from ismpc.fmus.fmi.mpc_io import VARIABLES as MPC
from ismpc.fmus.fmi.plan_codec import N_PLAN, PLAN_FIELDS, plan_variables
from ismpc.fmus.fmi.planner_io import VARIABLES as PLANNER
from ismpc.orchestrator.cosim.wiring import (Connection, WiringError, WiringTable, chain_wiring,
                                       check_wiring)

FMUS = {"planner": PLANNER, "mpc": MPC, "kinematics": KINEMATICS}


def _problems(table: WiringTable, fmus=FMUS) -> str:
    with pytest.raises(WiringError) as info:
        check_wiring(table, fmus)
    assert isinstance(info.value, ConfigError)
    return str(info.value)


def _without(table: WiringTable, target: str) -> WiringTable:
    return replace(table, connections=tuple(c for c in table.connections if c.target != target))


def _replaced(table: WiringTable, target: str, source: str) -> WiringTable:
    return replace(table, connections=tuple(Connection(source, c.target) if c.target == target else c
                                            for c in table.connections))


def test_the_chain_wiring_feeds_every_input_once():
    wiring = check_wiring(chain_wiring(), FMUS)
    links = {(l.source_component, l.source, l.target_component, l.target): l.type for l in wiring.links}
    plan_scalars = 1 + N_PLAN * len(PLAN_FIELDS)
    # the window to the MPC and to the kinematics, every footstep field, with its FMI type
    assert sum(1 for a, _, b, _ in links if (a, b) == ("planner", "mpc")) == plan_scalars
    assert sum(1 for a, _, b, _ in links if (a, b) == ("planner", "kinematics")) == plan_scalars
    assert links[("planner", f"plan[{N_PLAN - 1}].mode", "mpc", f"plan[{N_PLAN - 1}].mode")] == "Integer"
    assert links[("planner", "plan[3].has_region", "kinematics", "plan[3].has_region")] == "Boolean"
    assert links[("mpc", "next_footstep_x_m", "kinematics", "next_footstep_x_m")] == "Real"
    assert links[("kinematics", f"q[{N_JOINTS - 1}]", "host", f"q[{N_JOINTS - 1}]")] == "Real"
    assert links[("host", "com_z_m", "mpc", "com_z_m")] == "Real"
    # every input of every FMU is either fed by exactly one link or has a default
    fed = [(b, t) for _, _, b, t in links] + [(c, n) for c, n, _, _ in wiring.defaults]
    assert len(fed) == len(set(fed))
    inputs = {(k, v.name) for k, table in FMUS.items() for v in table if v.causality == "input"}
    assert inputs <= set(fed)
    # without the kinematics FMU the chain still closes on planner and MPC
    assert check_wiring(chain_wiring(kinematics=False), {k: FMUS[k] for k in ("planner", "mpc")}).links


def test_the_estimator_is_wired_to_the_host_on_every_signal():
    """With the estimator, every sensor input comes from a host port of its name and every
    estimate output goes to one; a missing sensor port is named."""
    from ismpc.fmus.fmi.estimator_io import INPUTS, OUTPUTS, VARIABLES as ESTIMATOR

    fmus = {**FMUS, "estimator": ESTIMATOR}
    links = {(l.source_component, l.source, l.target_component, l.target): l.type
             for l in check_wiring(chain_wiring(estimator=True), fmus).links}
    assert {(a, b) for a, _, b, _ in links if "estimator" in (a, b)} == {("host", "estimator"),
                                                                          ("estimator", "host")}
    assert sum(1 for a, _, b, _ in links if b == "estimator") == len(INPUTS)
    assert sum(1 for a, _, b, _ in links if a == "estimator") == len(OUTPUTS)
    assert links[("host", f"q_meas[{N_JOINTS - 1}]", "estimator", f"q_meas[{N_JOINTS - 1}]")] == "Real"
    assert links[("estimator", "left_contact", "host", "left_contact")] == "Boolean"
    text = _problems(_without(chain_wiring(estimator=True), "estimator.left_force_z_N"), fmus)
    assert "estimator.left_force_z_N (Real input) is neither connected nor given a default" in text


def test_a_missing_input_is_named():
    text = _problems(_without(chain_wiring(), "mpc.com_z_m"))
    assert "mpc.com_z_m (Real input) is neither connected nor given a default" in text
    text = _problems(replace(chain_wiring(), defaults={}))
    assert "mpc.use_measured_state (Boolean input)" in text
    assert "kinematics.use_next_footstep (Boolean input)" in text


def test_a_type_mismatch_is_named():
    text = _problems(_replaced(chain_wiring(), "mpc.plan_count", "planner.window_truncated"))
    assert "type mismatch: planner.window_truncated is Boolean but mpc.plan_count is Integer" in text
    bad_default = replace(chain_wiring(), defaults={**chain_wiring().defaults, "mpc.use_measured_state": 1.0})
    assert "1.0 is not a Boolean value (mpc.use_measured_state is Boolean)" in _problems(bad_default)


def test_a_size_mismatch_is_named():
    short = tuple(v for v in MPC if not v.name.startswith("plan")) + plan_variables("input", n=6)
    text = _problems(chain_wiring(), {**FMUS, "mpc": short})
    assert f"size mismatch: planner.plan[*].x_m has {N_PLAN} elements but mpc.plan[*].x_m has 6" in text
    scalar = _replaced(chain_wiring(), "mpc.plan_count", "planner.plan[*].mode")
    assert f"planner.plan[*].mode has {N_PLAN} elements but mpc.plan_count has a scalar" in _problems(scalar)


def test_an_unknown_name_is_named_with_close_names():
    text = _problems(_replaced(chain_wiring(), "mpc.plan[*].x_m", "planner.plan[*].xm"))
    assert "planner has no variable 'plan[*].xm' (the source); close names: plan[*].x_m" in text
    typo = replace(chain_wiring(), connections=chain_wiring().connections
                   + (Connection("host.com_z_m", "mpc.com_z"),))
    assert "mpc has no variable 'com_z' (the target); close names: com_z_m" in _problems(typo)
    component = _replaced(chain_wiring(), "kinematics.phase", "mcp.phase")
    assert "no component 'mcp' (the source)" in (text := _problems(component)) and "did you mean mpc" in text
    default = replace(chain_wiring(), defaults={"mpc.use_measured_stat": True})
    assert "mpc has no variable 'use_measured_stat'; close names: use_measured_state" in _problems(default)


def test_wrong_directions_and_double_feeds_are_named():
    table = chain_wiring()
    reversed_ = replace(table, connections=table.connections + (Connection("kinematics.phase", "mpc.phase"),))
    text = _problems(reversed_)
    assert "kinematics.phase is input, not an output" in text and "mpc.phase is output, not an input" in text
    twice = replace(table, connections=table.connections
                    + (Connection("mpc.com_ref_x_m", "kinematics.com_ref_y_m"),))
    assert "kinematics.com_ref_y_m is fed twice" in _problems(twice)
    to_parameter = replace(table, connections=table.connections
                           + (Connection("host.vx_mps", "planner.alpha"),))
    assert "planner has no variable 'alpha'" in _problems(to_parameter)
    parameter = replace(table, connections=table.connections
                        + (Connection("host.vx_mps", "planner.window_horizon_s"),))
    assert "planner.window_horizon_s is parameter, not an input" in _problems(parameter)
    both = replace(table, defaults={**table.defaults, "mpc.com_x_m": 0.0})
    assert "mpc.com_x_m is also connected" in _problems(both)
