"""The built FMUs: valid FMI 2.0 (fmpy validation), complete model descriptions, native binaries, CLI."""
from __future__ import annotations

import zipfile
from xml.etree.ElementTree import fromstring

import pytest
from fmpy.validation import validate_fmu

from ismpc.fmus.fmi.plan_codec import N_PLAN
from ismpc.fmus.fmi.kinematics_io import JOINT_NAMES
from ismpc.fmus.fmi.build import NATIVE, fmu_variables_markdown, host_requirements_markdown, variable_table
from test_fmu_support import built_fmus

KINDS = ("planner", "mpc", "kinematics", "estimator")


@pytest.fixture(scope="session")
def fmu_dir(tmp_path_factory):
    return built_fmus(tmp_path_factory)


@pytest.mark.parametrize("kind", KINDS)
def test_fmu_passes_fmpy_validation(fmu_dir, kind):
    assert validate_fmu(str(fmu_dir / f"{kind}.fmu")) == []


def _description(fmu):
    with zipfile.ZipFile(fmu) as zf:
        return fromstring(zf.read("modelDescription.xml")), zf.namelist()


@pytest.mark.parametrize("kind", KINDS)
def test_model_description_is_complete(fmu_dir, kind):
    root, _ = _description(fmu_dir / f"{kind}.fmu")
    cs = root.find("CoSimulation")
    # native: the host needs no tool (no Python) to run it
    assert root.get("fmiVersion") == "2.0"
    assert cs.get("needsExecutionTool") == "false"
    # the MPC, the kinematics and the estimator tick at their sampling time: a fixed communication step
    assert cs.get("canHandleVariableCommunicationStepSize") == ("true" if kind == "planner" else "false")
    defined = {u.get("name") for u in root.find("UnitDefinitions")}
    scalars = list(root.iter("ScalarVariable"))
    table = {v.name: v for v in variable_table(kind)}
    assert [s.get("name") for s in scalars] == list(table)      # value references in table order
    for index, sv in enumerate(scalars, start=1):
        typ = next(c for c in sv if c.tag in ("Real", "Integer", "Boolean", "String"))
        assert sv.get("description"), sv.get("name")
        if typ.tag == "Real":
            assert typ.get("unit") in defined, sv.get("name")
        elif sv.get("causality") != "parameter":
            assert sv.get("variability") == "discrete", sv.get("name")
    outputs = [str(i) for i, sv in enumerate(scalars, start=1) if sv.get("causality") == "output"]
    structure = root.find("ModelStructure")
    assert [u.get("index") for u in structure.find("Outputs")] == outputs
    assert [u.get("index") for u in structure.find("InitialUnknowns")] == outputs


@pytest.mark.parametrize("kind", KINDS)
def test_each_fmu_is_a_native_binary_with_its_resources(fmu_dir, kind):
    _, names = _description(fmu_dir / f"{kind}.fmu")
    assert [n for n in names if n.startswith("binaries/")] == [f"binaries/linux64/{kind}.so"]
    assert not any(n.endswith(".py") for n in names)
    resources = {"planner": "planner_defaults.json", "mpc": "mpc_defaults.json",
                 "kinematics": "kinematics_robots.json", "estimator": "estimator_robots.json"}
    assert f"resources/{resources[kind]}" in names


def test_variables_markdown_collapses_indexed_rows_and_keeps_joint_names(fmu_dir):
    mpc = fmu_variables_markdown(fmu_dir / "mpc.fmu")
    assert f"| `plan[0..{N_PLAN - 1}].x_m` | input | Real | m |" in mpc
    assert f"| `footstep[0..{N_PLAN - 1}].yaw_rad` | output | Real | rad |" in mpc
    assert "| `phase` | output | Integer |  | gait phase at t: 0 single support" in mpc
    kin = fmu_variables_markdown(fmu_dir / "kinematics.fmu")
    names = JOINT_NAMES["hrp4"][3], JOINT_NAMES["op3"][3]
    assert f"| `q[3]` | output | Real | rad | joint position target: hrp4 {names[0]}, op3 {names[1]} |" in kin
    assert "| `q[23]` | output | Real | rad | joint position target: hrp4 " in kin and "op3 (unused)" in kin
    assert "q[0..23]" not in kin          # different descriptions: one row per joint
    text = host_requirements_markdown()
    assert "native" in text and "LD_PRELOAD" not in text and "PYTHONHOME" not in text


def test_cli_build_fmus_prints_the_written_files(tmp_path, capsys):
    from ismpc.cli.main import main

    assert main(["build-fmus", "--out", str(tmp_path), "--only", "planner"]) == 0
    printed = capsys.readouterr().out.split()
    assert printed == [str(tmp_path / "planner.fmu")]
    assert validate_fmu(printed[0]) == []
    assert set(NATIVE) == set(KINDS)


def test_native_binaries_are_compiled_once_and_fmus_packed_once(tmp_path, monkeypatch):
    """The native planner's binary is compiled into $ISMPC_CACHE_DIR/fmus/native-<hash of
    fmus/native>/, and the packed FMU kept as $ISMPC_CACHE_DIR/fmus/planner-<hash of its inputs>.fmu:
    a second build copies it, compiling and packing nothing; with other inputs (another hash) it
    packs the same binary again without compiling."""
    from ismpc.fmus.fmi import build, native_build

    monkeypatch.setenv("ISMPC_CACHE_DIR", str(tmp_path / "cache"))
    first = build.build_fmu("planner", tmp_path / "a")
    so = build.fmu_cache_dir() / f"native-{native_build.sources_hash()}" / "planner.so"
    kept = build.fmu_cache_dir() / f"planner-{build.fmu_inputs_hash()}.fmu"
    assert so.is_file() and kept.is_file() and first.read_bytes() == kept.read_bytes()
    monkeypatch.setattr(native_build, "build_binaries",
                        lambda *a, **k: pytest.fail("compiled again with the same sources"))
    packed = native_build.build_native_fmu
    monkeypatch.setattr(native_build, "build_native_fmu",
                        lambda *a, **k: pytest.fail("packed again from the same inputs"))
    second = build.build_fmu("planner", tmp_path / "b")
    assert second.read_bytes() == kept.read_bytes()
    monkeypatch.setattr(native_build, "build_native_fmu", packed)
    monkeypatch.setattr(build, "fmu_inputs_hash", lambda: "other")
    third = build.build_fmu("planner", tmp_path / "c")
    assert (build.fmu_cache_dir() / "planner-other.fmu").is_file()
    with zipfile.ZipFile(first) as a, zipfile.ZipFile(third) as b:
        assert a.read("binaries/linux64/planner.so") == b.read("binaries/linux64/planner.so") == so.read_bytes()
