"""Build the planner, MPC, kinematics and estimator FMUs (FMI 2.0 co-simulation).

build_fmus(out_dir) writes out_dir/planner.fmu, mpc.fmu, kinematics.fmu and estimator.fmu.
planner.fmu, mpc.fmu and estimator.fmu are native (C++ binaries with no Python in them,
ismpc.fmus.fmi.native_build). kinematics.fmu is a pythonfmu FMU: it carries the ismpc modules it
needs under a unique top-level name (ismpc.fmus.fmi.bundle), so that several FMUs share one
interpreter safely and the host needs no ismpc installation; its modelDescription.xml is
completed by ismpc.fmus.fmi.model_description (units, variabilities, ModelStructure) and
passes fmpy.validation.validate_fmu with no problem.
"""
from __future__ import annotations

import importlib
import os
import re
import shutil
import sys
import sysconfig
import tempfile
import zipfile
from pathlib import Path

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.fmi.bundle import Bundle, bundle_name, stage_bundle
from ismpc.fmus.fmi.model_description import fix_fmu

_COMMON = ("fmus/common", "fmus/fmi/variables.py", "fmus/fmi/plan_codec.py",
           "fmus/fmi/resources.py")
# kind -> (what the FMU carries, "module:attribute" of its variable table)
FMUS: dict[str, tuple[Bundle, str]] = {
    "kinematics": (Bundle("kinematics", "fmus/kinematics/fmu_adapter.py",
                          _COMMON + ("fmus/kinematics", "fmus/fmi/kinematics_io.py", "fmus/fmi/joints.py",
                                     "fmus/fmi/terrain_codec.py", "robots")),
                   "ismpc.fmus.fmi.kinematics_io:VARIABLES"),
}
# third-party modules each FMU imports at run time (the host's PYTHONPATH must provide them)
RUNTIME_PACKAGES = {
    "kinematics": ("numpy", "pinocchio", "proxsuite", "yaml"),
}


# native FMUs (C++ binaries, no Python: ismpc.fmus.fmi.native_build) -> their variable table
NATIVE = {"planner": "ismpc.fmus.fmi.planner_io:VARIABLES", "mpc": "ismpc.fmus.fmi.mpc_io:VARIABLES",
          "estimator": "ismpc.fmus.fmi.estimator_io:VARIABLES"}
KINDS = ("planner", "mpc", "kinematics", "estimator")


def variable_table(kind: str):
    module, attr = (NATIVE[kind] if kind in NATIVE else FMUS[kind][1]).split(":")
    return getattr(importlib.import_module(module), attr)


def fmu_cache_dir() -> Path:
    """Where built FMUs are kept for reuse: $ISMPC_CACHE_DIR/fmus, else the user's cache
    folder ($XDG_CACHE_HOME or ~/.cache)/ismpc/fmus."""
    root = os.environ.get("ISMPC_CACHE_DIR")
    if root:
        return Path(root) / "fmus"
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "ismpc" / "fmus"


def _cache_key(kind: str) -> str:
    """The FMU's bundle name (a hash of its sources) and the Python it was built with."""
    return f"{bundle_name(FMUS[kind][0])}-py{sys.version_info[0]}{sys.version_info[1]}"


def build_fmu(kind: str, out_dir: Path, cache: bool = True) -> Path:
    """Build out_dir/<kind>.fmu and return its path. cache: reuse the FMU built from the same
    sources before (fmu_cache_dir(); a native FMU compiles its C++, a minute), and keep a new one
    there."""
    if kind not in KINDS:
        raise ConfigError(f"unknown FMU {kind!r}; valid: {', '.join(KINDS)}")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    if kind in NATIVE:
        return _build_native(kind, out_dir, cache)
    if not cache:
        return _build(kind, out_dir)
    kept = fmu_cache_dir() / _cache_key(kind) / f"{kind}.fmu"
    if not (kept.is_file() and _complete(kept)):
        try:
            kept.parent.mkdir(parents=True, exist_ok=True)
        except OSError:      # no writable cache folder: build in place
            return _build(kind, out_dir)
        with tempfile.TemporaryDirectory(prefix=f".{kind}_", dir=kept.parent.parent) as tmp:
            os.replace(_build(kind, Path(tmp)), kept)   # atomic: parallel builds keep one
    dest = out_dir / f"{kind}.fmu"
    shutil.copyfile(kept, dest)
    return dest


def _build_native(kind: str, out_dir: Path, cache: bool) -> Path:
    """The native FMU: its binaries compiled once per source hash in the FMU cache folder
    (in a temporary folder when cache is False or the cache folder is not writable)."""
    from ismpc.fmus.fmi.native_build import build_native_fmu

    cache_dir = fmu_cache_dir() if cache else None
    if cache_dir is not None:
        try:
            cache_dir.mkdir(parents=True, exist_ok=True)
        except OSError:
            cache_dir = None
    return build_native_fmu(kind, out_dir / f"{kind}.fmu", variable_table(kind), cache_dir)


def _complete(fmu: Path) -> bool:
    """Whether fmu holds a model description, a Linux binary and pythonfmu's own modules."""
    try:
        with zipfile.ZipFile(fmu) as z:
            names = set(z.namelist())
    except (OSError, zipfile.BadZipFile):
        return False
    return ("modelDescription.xml" in names and "resources/pythonfmu/fmi2slave.py" in names
            and any(n.startswith("binaries/linux64/") and n.endswith(".so") for n in names))


def _fmu_builder():
    """pythonfmu's FmuBuilder, taking its binaries and modules from the installed package. A
    process that has loaded a pythonfmu FMU imports pythonfmu from that FMU's resources, whose
    copy has no binaries (and is deleted with the unpacked FMU): built from there an FMU would
    lack them."""
    from importlib import metadata

    import pythonfmu.builder as builder

    if not (Path(builder.HERE) / "resources" / "binaries").is_dir():
        builder.HERE = Path(metadata.distribution("pythonfmu").locate_file("pythonfmu"))
    return builder.FmuBuilder


def _build(kind: str, out_dir: Path) -> Path:
    FmuBuilder = _fmu_builder()
    bundle, _ = FMUS[kind]
    name = bundle_name(bundle)
    with tempfile.TemporaryDirectory(prefix=f"ismpc_fmu_{kind}_") as tmp:
        staging = Path(tmp)
        pkg, slave = stage_bundle(bundle, staging)
        try:
            fmu = Path(FmuBuilder.build_FMU(
                slave, dest=out_dir / f"{kind}.fmu", project_files=[pkg],
                            canHandleVariableCommunicationStepSize=False))
        finally:
            # the builder imported the staged copy: forget it, the FMU brings its own
            while str(staging) in sys.path:
                sys.path.remove(str(staging))
            for mod in [m for m in sys.modules if m == name or m.startswith(name + ".")
                        or m == slave.stem]:
                del sys.modules[mod]
    fix_fmu(fmu, variable_table(kind))
    if not _complete(fmu):
        raise ConfigError(f"the built {fmu} lacks its binary or pythonfmu's modules: is pythonfmu "
                          f"installed with its resources?")
    return fmu


def build_fmus(out_dir: Path, kinds: tuple[str, ...] = KINDS, cache: bool = True) -> list[Path]:
    """Build the FMUs into out_dir (planner.fmu, mpc.fmu, kinematics.fmu, estimator.fmu); returns
    their paths."""
    return [build_fmu(kind, out_dir, cache) for kind in kinds]


def _group_name(name: str) -> str:
    return re.sub(r"\[\d+\]", "[i]", name)


def fmu_variables_markdown(fmu_path: Path) -> str:
    """A markdown table of the FMU's variables: name, causality, type, unit, description.

    Indexed variables whose descriptions are equal collapse into one row, e.g.
    plan[0..7].x_m; where descriptions differ (joint names) each keeps its row.
    """
    from fmpy import read_model_description

    md = read_model_description(str(fmu_path))
    groups: dict[tuple[str, str], list] = {}
    for v in md.modelVariables:
        groups.setdefault((_group_name(v.name), v.causality), []).append(v)
    lines = [f"**{Path(fmu_path).name}** ({md.modelName}): {md.description or ''}", "",
             "| name | causality | type | unit | description |", "|---|---|---|---|---|"]
    for (gname, _), members in groups.items():
        same = len({m.description for m in members}) == 1
        rows = [members] if same else [[m] for m in members]
        for row in rows:
            v = row[0]
            if len(row) > 1:
                idx = [int(i) for m in row for i in re.findall(r"\[(\d+)\]", m.name)[:1]]
                name = gname.replace("[i]", f"[{min(idx)}..{max(idx)}]", 1)
            else:
                name = v.name
            desc = (v.description or "").replace("|", "\\|")
            lines.append(f"| `{name}` | {v.causality} | {v.type} | {v.unit or ''} | {desc} |")
    return "\n".join(lines) + "\n"


def host_requirements_markdown() -> str:
    """What a host that is not a Python process needs to load these FMUs (markdown).

    Names no path of the machine that builds: the paths are the commands that print them.
    """
    version = sysconfig.get_python_version()
    py = f"python{version}"
    packages = sorted({p for ps in RUNTIME_PACKAGES.values() for p in ps})
    return (
        "**planner.fmu, mpc.fmu and estimator.fmu are native**: each binary "
        "(`binaries/linux64/planner.so`, `mpc.so`, `estimator.so`) is the component's C++ core "
        "(`fmus/native/`) with the FMI 2.0 functions, and "
        "needs nothing of the host but its C library (the C++ runtime is linked in; each exports "
        "only the `fmi2*` functions). Any FMI 2.0 co-simulation host loads them as they are: unzip, "
        "`dlopen` the binary, pass the `resources` folder's `file://` URI to `fmi2Instantiate` (the "
        "robots' defaults and kinematic trees are read from there). planner.fmu's `terrain` and "
        "`footsteps` parameters and estimator.fmu's `terrain` take JSON text with the keys of the "
        "scenario file's sections; the communication step of mpc.fmu and estimator.fmu must be "
        "their `delta_s` (the default experiment's 0.01 s for HRP-4). A "
        "bad parameter makes `fmi2ExitInitializationMode` return `fmi2Error`, and a failed step "
        "`fmi2DoStep`, each after a `logStatusError` message saying what failed and where; the "
        "instance then takes only `fmi2Reset`, `fmi2Terminate` and `fmi2FreeInstance`.\n\n"
        "**kinematics.fmu is a pythonfmu FMU** (its C++ core is not written yet): its binary "
        "(`binaries/linux64/<model>.so`) embeds a "
        f"CPython interpreter but does not link it. A Python host (FMPy, libcosimpy) already has "
        "one. Any other host (a C/C++ master, a Modelica tool, the OSP `cosim` CLI, ...) must "
        f"provide a CPython {version} built as a shared library, through these environment "
        "variables (in shell syntax, each value printed by that Python; in a virtual environment, "
        f"use the environment's `python` instead of `{py}`):\n\n"
        f"- `LD_PRELOAD=$({py} -c \"import sysconfig; print(sysconfig.get_config_var('LIBDIR'))\")"
        f"/libpython{version}.so`: the libpython the FMU resolves its `Py*` symbols "
        "against (without it `dlopen` fails: `undefined symbol: _Py_NoneStruct`);\n"
        f"- `PYTHONHOME=$({py} -c \"import sys; print(sys.base_prefix)\")`: the prefix of that "
        "Python, for its standard library;\n"
        f"- `PYTHONPATH=$({py} -c \"import sysconfig; print(sysconfig.get_paths()['purelib'])\")`: "
        f"the site-packages holding {', '.join(packages)} "
        "(per FMU: " + "; ".join(f"{k}: {', '.join(v)}" for k, v in RUNTIME_PACKAGES.items())
        + f"); with a virtual environment's `python`, `<venv>/lib/python{version}/site-packages`.\n\n"
        "A Python whose libpython sits in `<prefix>/lib` finds its prefix and default "
        "site-packages without the last two (as tested), but a venv's packages are only found "
        "through PYTHONPATH. The ismpc package itself is not needed: the FMU carries its own "
        "copy of the modules it uses under a unique name (`resources/ismpc_<kind>_<hash>/`), and "
        "pythonfmu's own module (`resources/pythonfmu/`).\n\n"
        "One interpreter serves every FMU of the process, so all FMUs of a process use the same "
        "Python and the same site-packages. Only `linux64` has been tested (pythonfmu also ships "
        "a `win64` binary). pythonfmu finalises that interpreter when its library unloads, at "
        "process exit, and native extensions then crash in their exit handlers (seen: proxsuite "
        "SIGSEGV, numpy's gfortran runtime SIGABRT) after every FMI call has returned: a C host "
        "should end with `_exit()` once the instances are freed.\n\n"
        "No Python exception crosses FMI (pythonfmu 0.7 turns one into `fmi2Fatal` and then "
        "crashes in `fmi2FreeInstance`): a failed step returns `fmi2Discard` (pythonfmu's status "
        "for `do_step` returning false) after a `logStatusError` message saying what failed; an "
        "invalid parameter (an unknown robot, bad terrain text) is logged with `fmi2Error` status "
        "during `fmi2ExitInitializationMode` (which pythonfmu lets return `fmi2OK`), and every "
        "`fmi2DoStep` then returns `fmi2Discard` with the same message.\n\n"
        "On its start values (no input connected) planner.fmu plans stepping in place at the "
        "start feet (a velocity of 0); "
        "on its start values (no input connected: `plan_count` 0, the measured CoM at height 0) "
        "mpc.fmu holds the robot standing in place: the CoM at the robot's standing height over "
        "(com_x_m, com_y_m), at rest, the ZMP under it, f_z = m g; kinematics.fmu holds its "
        "standing posture (the joint targets of its initialisation).\n"
    )
