"""estimator.fmu (FMPy) against the in-process StateEstimator on sensor readings recorded from a
PyBullet walk; its parameter errors; its model description. The FMU is native (the C++ core of
the in-process estimator, ismpc.fmus.fmi.native_build); the in-process reference here is the
Python implementation (StateEstimator.use_native_core off)."""
from __future__ import annotations

import math
from pathlib import Path

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from ismpc.fmus.estimator import StateEstimator
from ismpc.fmus.fmi.build import build_fmu
from ismpc.fmus.fmi.estimator_io import OUTPUTS, estimate_from_values, output_values, readings_values
from ismpc.fmus.fmi.joints import N_JOINTS
from ismpc.fmus.mpc import ComState
from ismpc.orchestrator.config import resolve
from ismpc.orchestrator.cosim.inprocess_chain import InProcessChain
from ismpc.orchestrator.cosim.params import estimator_parameters
from ismpc.orchestrator.cosim.slave import CosimError, FmuInstance
from ismpc.orchestrator.plant.adapters import make_plant, state_estimator
from ismpc.orchestrator.plant.mpc_state import mpc_com_state
from ismpc.orchestrator.scenario.load import load_scenario
from test_fmu_support import FmpySlave

SCENARIO = Path(__file__).resolve().parent.parent / "scenarios" / "hrp4_walk_flat.yaml"
SECONDS = 2.0      # the weight shift and the first swing


class RecordingEstimator:
    """The in-process StateEstimator, keeping every call's readings and estimate."""

    def __init__(self, core) -> None:
        self.core = core
        self.start = None
        self.updates = []

    def reset(self, readings, base_position_m):
        estimate = self.core.reset(readings, base_position_m)
        self.start = (readings, [float(x) for x in base_position_m], estimate)
        return estimate

    def update(self, readings):
        estimate = self.core.update(readings)
        self.updates.append((readings, estimate))
        return estimate


@pytest.fixture(scope="module")
def recorded():
    """The plant's sensor readings and the in-process estimates over SECONDS of the walk (the
    runner's loop: the MPC on its own model, pulled toward the estimate)."""
    cfg = resolve(load_scenario(SCENARIO))
    StateEstimator.use_native_core = False
    try:
        recorder = RecordingEstimator(state_estimator(cfg))
    finally:
        StateEstimator.use_native_core = True
    chain = InProcessChain(cfg)
    plant = make_plant("pybullet", cfg, chain.plan, recorder)
    try:
        pred, phase = None, None
        for k in range(int(round(SECONDS / cfg.mpc.delta_s))):
            ps = plant.state()
            com = (ComState(ps.com_position_m, ps.com_velocity_mps) if pred is None
                   else mpc_com_state(pred, plant.estimate, cfg.plant, phase == "flight"))
            out, _ = chain.tick(round(k * cfg.mpc.delta_s, 9), com)
            plant.step(out, chain)
            pred, phase = (out.com_position_m, out.com_velocity_mps), out.phase
        assert not plant.state().fallen
    finally:
        plant.close()
    return cfg, recorder


@pytest.fixture(scope="module")
def estimator_fmu(tmp_path_factory) -> Path:
    return build_fmu("estimator", tmp_path_factory.mktemp("estimator_fmu"))


def _difference(a, b) -> float:
    """|a - b| of two outputs (0 for two NaN, inf for NaN against a number or unequal Booleans)."""
    if isinstance(a, bool) or isinstance(b, bool):
        return 0.0 if bool(a) == bool(b) else math.inf
    if math.isnan(a) or math.isnan(b):
        return 0.0 if math.isnan(a) and math.isnan(b) else math.inf
    return abs(a - b)


def test_the_estimator_fmu_gives_the_in_process_estimates(recorded, estimator_fmu):
    """Every output of estimator.fmu, at the start and after each of the 200 control periods,
    equals the in-process Python StateEstimator's on the same readings (1e-12; they differ in
    the last bits), through the weight shift and the first swing: feet leaving and bearing load,
    NaN soles and CoPs."""
    cfg, recorder = recorded
    readings, base, start = recorder.start
    names = [v.name for v in OUTPUTS]
    fmu = FmpySlave(estimator_fmu, "estimator", estimator_parameters(cfg, base))
    worst = 0.0
    try:
        fmu.set(readings_values(readings))
        fmu.initialise()
        got = dict(zip(names, fmu.get(names)))
        want = output_values(start)
        worst = max(_difference(got[n], want[n]) for n in names)
        single = 0
        for k, (r, estimate) in enumerate(recorder.updates):
            fmu.set(readings_values(r))
            fmu.step(round(k * cfg.mpc.delta_s, 9), cfg.mpc.delta_s)
            got = dict(zip(names, fmu.get(names)))
            want = output_values(estimate)
            worst = max([worst] + [_difference(got[n], want[n]) for n in names])
            single += int(got["left_contact"] != got["right_contact"])
        assert estimate_from_values(got).stance == estimate.stance
    finally:
        fmu.close()
    print(f"estimator.fmu against StateEstimator over {len(recorder.updates)} periods: worst {worst:.3g}")
    assert len(recorder.updates) == int(round(SECONDS / cfg.mpc.delta_s))
    assert worst <= 1e-12
    assert single > 10      # the walk reached a single support: one foot off the ground


@pytest.mark.parametrize("name, value, message", [
    ("delta_s", 0.0, "the estimator's period must be positive"),
    ("horizontal", "spring", "horizontal must be one of ['force', 'pendulum']"),
    ("robot", "hrp5", "hrp5"),
])
def test_a_bad_estimator_parameter_is_an_fmi2_error(estimator_fmu, name, value, message):
    fmu = FmuInstance("estimator", estimator_fmu)
    try:
        fmu.set_values({name: value})
        fmu.setup(0.0)
        fmu.enter_initialization()
        with pytest.raises(CosimError, match="estimator.fmu: fmi2ExitInitializationMode") as err:
            fmu.exit_initialization()
        assert "[fmi2Error]" in str(err.value) and "invalid parameters" in str(err.value)
        assert message in str(err.value)
        with pytest.raises(CosimError, match="fmi2DoStep .* returned fmi2Error"):   # it stays in error
            fmu.do_step(0.0, 0.01)
    finally:
        fmu.close()


def test_the_estimator_fmu_declares_its_signals_with_units(estimator_fmu):
    assert validate_fmu(str(estimator_fmu)) == []
    md = read_model_description(str(estimator_fmu))
    v = {x.name: x for x in md.modelVariables}
    assert md.coSimulation.canHandleVariableCommunicationStepSize is False
    expected = {"readings_t_s": ("input", "s"), "q_meas[0]": ("input", "rad"),
                f"q_meas[{N_JOINTS - 1}]": ("input", "rad"), f"qd_meas[{N_JOINTS - 1}]": ("input", "rad/s"),
                "imu_quat_w": ("input", "1"), "imu_angular_velocity_z_radps": ("input", "rad/s"),
                "imu_specific_force_z_mps2": ("input", "m/s2"), "left_force_z_N": ("input", "N"),
                "right_cop_y_m": ("input", "m"), "delta_s": ("parameter", "s"),
                "force_noise_std_N": ("parameter", "N"), "start_base_z_m": ("parameter", "m"),
                "estimate_t_s": ("output", "s"), "com_position_x_m": ("output", "m"),
                "com_velocity_z_mps": ("output", "m/s"), "kinematic_com_y_m": ("output", "m"),
                "zmp_x_m": ("output", "m"), "base_position_z_m": ("output", "m"),
                "base_quat_w": ("output", "1"), "left_sole_yaw_rad": ("output", "rad"),
                "right_sole_z_m": ("output", "m")}
    for name, (causality, unit) in expected.items():
        assert (v[name].causality, v[name].unit) == (causality, unit), name
        assert v[name].description, name
    assert f"q_meas[{N_JOINTS}]" not in v
    for name in ("left_contact", "right_contact", "sole_contact", "left_placed_base"):
        assert (v[name].causality, v[name].type) == ("output", "Boolean")
    for name in ("robot", "terrain", "horizontal"):
        assert (v[name].causality, v[name].type) == ("parameter", "String")
