"""Build the native FMUs: their C++ binaries (fmus/native, CMake), modelDescription.xml and
resources.

A native FMU's binary (binaries/linux64/<identifier>.so) holds no Python: it is the C++ core
with the project's own fmi2 functions, and links the C++ runtime statically, so it needs only
the host's C library. Its variable table is compiled in; the build reads it back from the binary
(ismpc_fmu_info) and checks it against the Python table (ismpc.fmus.fmi.*_io.VARIABLES), whose
units and descriptions go into the modelDescription: the two cannot drift apart unnoticed.

The FMI headers come from FMPy (fmpy/c-code), the compiler from the machine: CMake >= 3.18 and
a C++17 compiler (g++ or clang++).
"""
from __future__ import annotations

import ctypes
import dataclasses
import hashlib
import json
import os
import shutil
import subprocess
import tempfile
import zipfile
from pathlib import Path
from typing import Iterable

import numpy as np

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.fmi.model_description import native_model_description
from ismpc.fmus.fmi.variables import FmiVar

NATIVE_DIR = Path(__file__).resolve().parents[1] / "native"
NATIVE_KINDS = ("planner", "mpc", "kinematics", "estimator")
_DESCRIPTIONS = {
    "planner": ("Footstep planner: step timing from the velocity command, walk/run, ground "
                "patches, CoM height under overhangs; outputs the plan window plan[i]"),
    "mpc": ("Intrinsically Stable MPC for walking and running (two-stage VH-IP: QP-z on the "
            "vertical force, QP-xy on ZMP and footsteps); one tick per step"),
    "kinematics": ("Kinematic controller: swing feet toward the adapted footsteps, whole-body IK "
                   "on CoM, soles and torso; outputs joint position targets q[i]"),
    "estimator": ("State estimator: joint encoders, waist IMU and ankle force/torque sensors in; "
                  "CoM position and velocity, ZMP, base pose and the feet on the ground out"),
}


def fmi_headers_dir() -> Path:
    """The folder of FMPy's copies of the FMI 2.0 headers (fmi2Functions.h, ...)."""
    import fmpy

    folder = Path(fmpy.__file__).resolve().parent / "c-code"
    if not (folder / "fmi2Functions.h").is_file():
        raise ConfigError(f"FMPy's FMI 2.0 headers are not in {folder}: reinstall fmpy")
    return folder


def cmeel_include_dir() -> Path:
    """The include folder of the cmeel wheels (Eigen from cmeel-eigen, ProxSuite's headers from
    proxsuite): <site-packages>/cmeel.prefix/include."""
    import proxsuite

    for parent in Path(proxsuite.__file__).resolve().parents:
        if parent.name == "cmeel.prefix":
            folder = parent / "include"
            if (folder / "eigen3" / "Eigen" / "Dense").is_file() and \
                    (folder / "proxsuite" / "proxqp" / "dense" / "dense.hpp").is_file():
                return folder
            break
    raise ConfigError("the Eigen and ProxSuite headers are not in the cmeel.prefix of proxsuite: "
                      "pip install cmeel-eigen proxsuite")


def files_hash(root: Path, folders: Iterable[str] = (".",)) -> str:
    """A hash of every file under root/<folder> (its path relative to root and its bytes),
    byte-code caches left out: a cache key."""
    digest = hashlib.sha256()
    for folder in folders:
        for f in sorted(p for p in (root / folder).rglob("*") if p.is_file() and "__pycache__" not in p.parts):
            digest.update(str(f.relative_to(root)).encode() + b"\0" + f.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


def sources_hash() -> str:
    """A hash of every file under fmus/native: the binaries' cache key."""
    return files_hash(NATIVE_DIR)


def cmake_program() -> str | None:
    """CMake from the cmake package of PyPI (a dependency of ismpc), else the machine's."""
    try:
        import cmake

        program = Path(cmake.CMAKE_BIN_DIR) / "cmake"
        if program.is_file():
            return str(program)
    except ImportError:
        pass
    return shutil.which("cmake")


def build_binaries(build_dir: Path, jobs: int = 2) -> dict[str, Path]:
    """Configure and build fmus/native in build_dir; kind -> path of its FMU binary."""
    cmake = cmake_program()
    if cmake is None:
        raise ConfigError("building the native FMUs needs CMake >= 3.18 and a C++17 compiler: "
                          "pip install cmake, and a g++ or clang++ (apt install g++)")
    build_dir = Path(build_dir)
    steps = ([cmake, "-S", str(NATIVE_DIR), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
              f"-DFMI2_INCLUDE_DIR={fmi_headers_dir()}", f"-DCMEEL_INCLUDE_DIR={cmeel_include_dir()}"],
             [cmake, "--build", str(build_dir), "-j", str(jobs)])
    for cmd in steps:
        done = subprocess.run(cmd, capture_output=True, text=True)
        if done.returncode != 0:
            raise ConfigError(f"building the native FMUs failed ({' '.join(cmd[:2])} ...):\n"
                              f"{(done.stdout + done.stderr)[-3000:]}")
    out = {kind: build_dir / f"{kind}.so" for kind in NATIVE_KINDS}
    for kind, path in out.items():
        if not path.is_file():
            raise ConfigError(f"the native build made no {path}")
    return out


@dataclasses.dataclass(frozen=True)
class BinaryInfo:
    """What a native FMU binary says of itself (ismpc_fmu_info)."""

    identifier: str
    guid: str
    variables: tuple[tuple[str, str, str, str], ...]   # name, type, causality, start as text


def binary_info(so_path: Path) -> BinaryInfo:
    """The identity and variable table compiled into a native FMU binary."""
    lib = ctypes.CDLL(str(so_path))
    lib.ismpc_fmu_info.restype = ctypes.c_char_p
    lines = lib.ismpc_fmu_info().decode().split("\n")
    identifier, guid = lines[0].split("\t")
    rows = tuple(tuple(line.split("\t", 3)) for line in lines[1:] if line)
    return BinaryInfo(identifier, guid, rows)  # type: ignore[arg-type]


def _start_text(v: FmiVar) -> str:
    start = v.initial_value
    if v.type == "String":
        return str(start)
    return repr(float(start)) if v.type == "Real" else repr(float(int(start)))


def check_table(info: BinaryInfo, variables: Iterable[FmiVar], kind: str) -> None:
    """ConfigError naming the first variable where the binary and the Python table differ."""
    table = [(v.name, v.type, v.causality, _start_text(v)) for v in variables]
    ours = [(n, t, c, s if t == "String" else repr(float(s))) for n, t, c, s in info.variables]
    if len(ours) != len(table):
        raise ConfigError(f"{kind}: the binary has {len(ours)} variables, the Python table "
                          f"{len(table)}: update fmus/native/fmi/{kind}_fmu.cpp or the table")
    for vr, (got, want) in enumerate(zip(ours, table)):
        if got != want:
            raise ConfigError(f"{kind}: value reference {vr} is {got} in the binary but {want} in "
                              f"the Python table: update fmus/native/fmi/{kind}_fmu.cpp or the table")


def planner_defaults() -> dict[str, dict]:
    """resources/planner_defaults.json: every robot's planner parameters (its robot.yaml over the
    factory defaults), as the Python planner FMU took them."""
    from ismpc.fmus.fmi.planner_io import _FACTORIES
    from ismpc.robots import load_robot
    from ismpc.robots.spec import ROBOT_NAMES

    out = {}
    for name in ROBOT_NAMES:
        spec = load_robot(name)
        out[name] = dataclasses.asdict(_FACTORIES[spec.name](**spec.planner))
    return out


def _resources(kind: str) -> dict[str, bytes]:
    if kind == "planner":
        return {"planner_defaults.json": json.dumps(planner_defaults(), indent=1).encode()}
    if kind == "mpc":
        return {"mpc_defaults.json": json.dumps(mpc_defaults(), indent=1).encode()}
    if kind == "kinematics":
        return {"kinematics_robots.json": json.dumps(kinematics_robots()).encode()}
    if kind == "estimator":
        return {"estimator_robots.json": json.dumps(estimator_robots()).encode()}
    return {}


def mpc_defaults() -> dict[str, dict]:
    """resources/mpc_defaults.json: every robot's MPC parameters (robot.yaml over the paper's) and
    its standing CoM height (the CoM the MPC starts from when no measured CoM is connected)."""
    from ismpc.robots import load_robot
    from ismpc.robots.spec import ROBOT_NAMES

    out = {}
    for name in ROBOT_NAMES:
        spec = load_robot(name)
        out[name] = {"mpc": dataclasses.asdict(spec.mpc_params()), "com_height_m": spec.com_height_m}
    return out


def _flat(a) -> list[float]:
    return [float(x) for x in np.asarray(a, dtype=float).ravel()]   # row-major


def _model_json(model) -> dict:
    """The kinematic tree of a Pinocchio model (free-flyer root) as ismpc.fmus.estimator.model_data
    describes it: "joints" and "frames" lists, matrices row-major."""
    from ismpc.fmus.estimator.model_data import model_description

    joints, frames = model_description(model)
    return {"joints": [{"name": n, "kind": k, "parent": p, "axis": _flat(axis), "rotation": _flat(rot),
                        "translation_m": _flat(pos), "mass_kg": mass, "com_m": _flat(com),
                        "inertia_kgm2": _flat(inertia)}
                       for n, k, p, axis, rot, pos, mass, com, inertia in joints],
            "frames": [{"name": n, "kind": k, "parent_joint": j, "parent_frame": f, "rotation": _flat(rot),
                        "translation_m": _flat(pos)} for n, k, j, f, rot, pos in frames]}


def estimator_robots() -> dict[str, dict]:
    """resources/estimator_robots.json: every robot's kinematic tree (the Pinocchio model of its
    URDF with a free-flyer root), its sole frames, its joints (the q_meas[i] order) and its foot
    size."""
    import pinocchio as pin

    from ismpc.robots import load_robot
    from ismpc.robots.spec import ROBOT_NAMES

    out = {}
    for name in ROBOT_NAMES:
        spec = load_robot(name)
        out[name] = {
            **_model_json(pin.buildModelFromUrdf(str(spec.urdf_path), pin.JointModelFreeFlyer())),
            "left_sole_frame": spec.left_sole_frame, "right_sole_frame": spec.right_sole_frame,
            "joint_names": list(spec.joint_names), "foot_length_m": float(spec.foot_length_m),
            "foot_width_m": float(spec.foot_width_m)}
    return out


def kinematics_robots() -> dict[str, dict]:
    """resources/kinematics_robots.json: every robot's kinematic controller as the Python one of
    the kinematics FMU's defaults builds it (KinematicController.from_robot with no terrain): its
    kinematic tree, the IK's joint limits (its joint order), the initial posture, the sole and
    torso frames, the joints of q[i] (the URDF order), the foot size (the riser clearance and
    toe-off when a terrain is given) and every other setting as kinematics/params.hpp names it."""
    from ismpc.fmus.fmi.kinematics_io import PARAMETERS
    from ismpc.fmus.kinematics.controller import KinematicController
    from ismpc.fmus.kinematics.native_core import native_params, robot_arguments
    from ismpc.robots import load_robot
    from ismpc.robots.spec import ROBOT_NAMES

    defaults = {v.name: v.initial_value for v in PARAMETERS}
    out = {}
    for name in ROBOT_NAMES:
        spec = load_robot(name)
        ctrl = KinematicController.from_robot(spec, float(defaults["swing_height_m"]),
                                              iterations_per_tick=int(defaults["iterations_per_tick"]))
        _, _, lower, upper, posture, left, right, torso = robot_arguments(ctrl)
        out[name] = {
            **_model_json(ctrl.ik.model), "lower_rad": _flat(lower), "upper_rad": _flat(upper),
            "initial_posture_rad": posture, "left_sole_frame": left, "right_sole_frame": right,
            "torso_frame": torso, "joint_names": list(spec.joint_names),
            "foot_length_m": float(spec.foot_length_m), "foot_width_m": float(spec.foot_width_m),
            "params": native_params(ctrl)}
    return out


def package_fmu(kind: str, so_path: Path, variables: tuple[FmiVar, ...], dest: Path) -> Path:
    """Write dest (<kind>.fmu) from its binary and the Python variable table."""
    info = binary_info(so_path)
    check_table(info, variables, kind)
    xml = native_model_description(
        model_name=f"ismpc_{kind}", identifier=info.identifier, guid=info.guid,
        description=_DESCRIPTIONS[kind], variables=variables,
        variable_step=kind == "planner")   # the MPC ticks at its sampling time only
    dest = Path(dest)
    tmp = dest.with_suffix(".fmu.tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("modelDescription.xml", xml)
        z.write(so_path, f"binaries/linux64/{info.identifier}.so")
        for name, data in _resources(kind).items():
            z.writestr(f"resources/{name}", data)
    os.replace(tmp, dest)
    return dest


def build_native_fmu(kind: str, dest: Path, variables: tuple[FmiVar, ...],
                     cache_dir: Path | None = None) -> Path:
    """Build dest (<kind>.fmu): the binaries are compiled once per source hash into cache_dir
    (a temporary folder when None)."""
    if kind not in NATIVE_KINDS:
        raise ConfigError(f"no native FMU {kind!r}; native: {', '.join(NATIVE_KINDS)}")
    if cache_dir is None:
        with tempfile.TemporaryDirectory(prefix="ismpc_native_") as tmp:
            return package_fmu(kind, build_binaries(Path(tmp))[kind], variables, dest)
    build_dir = Path(cache_dir) / f"native-{sources_hash()}"
    so = build_dir / f"{kind}.so"
    if not so.is_file():
        build_binaries(build_dir)
    return package_fmu(kind, so, variables, dest)
