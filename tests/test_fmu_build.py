"""The built FMUs: valid FMI 2.0 (fmpy validation), complete model descriptions, unique bundles, CLI."""
from __future__ import annotations

import re
import zipfile
from xml.etree.ElementTree import fromstring

import pytest
from fmpy.validation import validate_fmu

from ismpc.fmus.fmi.plan_codec import N_PLAN
from ismpc.fmus.fmi.kinematics_io import JOINT_NAMES
from ismpc.fmus.fmi.build import FMUS, NATIVE, fmu_variables_markdown, host_requirements_markdown, variable_table
from test_fmu_support import built_fmus

KINDS = ("planner", "mpc", "kinematics", "estimator")
PYTHON_KINDS = ("kinematics",)   # pythonfmu FMUs; planner.fmu, mpc.fmu and estimator.fmu are native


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
    # a pythonfmu FMU needs a Python in its host; the native planner needs nothing
    assert root.get("fmiVersion") == "2.0"
    assert cs.get("needsExecutionTool") == ("false" if kind in NATIVE else "true")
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


def test_each_fmu_carries_its_modules_under_its_own_name(fmu_dir):
    packages = {}
    for kind in PYTHON_KINDS:
        _, names = _description(fmu_dir / f"{kind}.fmu")
        with zipfile.ZipFile(fmu_dir / f"{kind}.fmu") as zf:
            slave = zf.read("resources/slavemodule.txt").decode().strip()
            pkg = slave.removesuffix("_slave")
            tops = {n.split("/")[1] for n in names if n.startswith("resources/ismpc")}
            assert tops == {pkg, slave + ".py"}
            assert re.fullmatch(rf"ismpc_{kind}_[0-9a-f]{{10}}", pkg)
            sources = [zf.read(n).decode() for n in names if n.endswith(".py") and "/ismpc_" in n]
            # no module inside the FMU imports the host's ismpc package
            assert not any(re.search(r"^\s*(from|import)\s+ismpc[.\s]", s, re.M) for s in sources)
            assert f"resources/{pkg}/robots/hrp4/hrp4.urdf" in names
            assert not any(n.endswith("fmu_adapter.py") for n in names)
        packages[kind] = pkg
    assert len(set(packages.values())) == len(PYTHON_KINDS)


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
    assert "LD_PRELOAD=" in text and "libpython3" in text and "PYTHONHOME=" in text


def test_cli_build_fmus_prints_the_written_files(tmp_path, capsys):
    from ismpc.cli.main import main

    assert main(["build-fmus", "--out", str(tmp_path), "--only", "planner"]) == 0
    printed = capsys.readouterr().out.split()
    assert printed == [str(tmp_path / "planner.fmu")]
    assert validate_fmu(printed[0]) == []
    assert set(FMUS) | set(NATIVE) == set(KINDS) and not set(FMUS) & set(NATIVE)


def test_built_fmus_are_kept_per_source_hash_and_copied(tmp_path, monkeypatch):
    """build_fmu keeps the FMU it built under $ISMPC_CACHE_DIR/fmus/<bundle name>-.../ and
    hands out copies of it; the bundle name is a hash of the bundled sources, so a change of
    them builds anew. cache=False builds in place without touching the kept one."""
    from ismpc.fmus.fmi.build import FMUS, build_fmu, fmu_cache_dir
    from ismpc.fmus.fmi.bundle import bundle_name

    monkeypatch.setenv("ISMPC_CACHE_DIR", str(tmp_path / "cache"))
    first = build_fmu("kinematics", tmp_path / "a")
    kept = list(fmu_cache_dir().glob("*/kinematics.fmu"))
    assert len(kept) == 1 and kept[0].parent.name.startswith(bundle_name(FMUS["kinematics"][0]))
    second = build_fmu("kinematics", tmp_path / "b")
    assert first.read_bytes() == second.read_bytes() == kept[0].read_bytes()
    fresh = build_fmu("kinematics", tmp_path / "c", cache=False)
    assert validate_fmu(str(fresh)) == [] and list(fmu_cache_dir().glob("*/kinematics.fmu")) == kept


def test_native_binaries_are_compiled_once_per_source_hash(tmp_path, monkeypatch):
    """The native planner's binary is compiled into $ISMPC_CACHE_DIR/fmus/native-<hash of
    fmus/native>/ and reused: a second build packs the same binary without compiling."""
    from ismpc.fmus.fmi import native_build
    from ismpc.fmus.fmi.build import build_fmu, fmu_cache_dir

    monkeypatch.setenv("ISMPC_CACHE_DIR", str(tmp_path / "cache"))
    first = build_fmu("planner", tmp_path / "a")
    so = fmu_cache_dir() / f"native-{native_build.sources_hash()}" / "planner.so"
    assert so.is_file()
    monkeypatch.setattr(native_build, "build_binaries",
                        lambda *a, **k: pytest.fail("compiled again with the same sources"))
    second = build_fmu("planner", tmp_path / "b")
    with zipfile.ZipFile(first) as a, zipfile.ZipFile(second) as b:
        assert a.read("binaries/linux64/planner.so") == b.read("binaries/linux64/planner.so") == so.read_bytes()


_BUILD_AFTER_LOAD = r"""
import sys, zipfile
from pathlib import Path
import fmpy
fmpy.simulate_fmu(sys.argv[1], step_size=0.01, stop_time=0.02)
import pythonfmu
assert "/resources/pythonfmu/" in pythonfmu.__file__, pythonfmu.__file__   # the FMU's own copy
from ismpc.fmus.fmi.build import build_fmu
fmu = build_fmu("kinematics", Path(sys.argv[2]), cache=False)
print("\n".join(zipfile.ZipFile(fmu).namelist()))
"""


def test_an_fmu_built_after_loading_one_has_its_binaries(fmu_dir, tmp_path):
    """A process that ran an FMU has pythonfmu imported from that FMU's resources (a copy
    without binaries, deleted with the unpacked FMU); an FMU it builds still carries its
    binary and pythonfmu's modules (they are taken from the installed pythonfmu)."""
    import subprocess
    import sys

    proc = subprocess.run([sys.executable, "-c", _BUILD_AFTER_LOAD, str(fmu_dir / "kinematics.fmu"),
                           str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    names = proc.stdout.split()
    assert "binaries/linux64/IsmpcKinematics.so" in names
    assert "resources/pythonfmu/fmi2slave.py" in names
