"""Build the planner, MPC, kinematics and estimator FMUs (FMI 2.0 co-simulation).

build_fmus(out_dir) writes out_dir/planner.fmu, mpc.fmu, kinematics.fmu and estimator.fmu. All
four are native: C++ binaries with no Python in them (ismpc.fmus.fmi.native_build), whose
modelDescription.xml is written from the Python variable tables (ismpc.fmus.fmi.*_io) and passes
fmpy.validation.validate_fmu with no problem.
"""
from __future__ import annotations

import importlib
import os
import re
import shutil
import tempfile
from pathlib import Path

from ismpc.fmus.common.errors import ConfigError

# kind -> "module:attribute" of its variable table
NATIVE = {"planner": "ismpc.fmus.fmi.planner_io:VARIABLES", "mpc": "ismpc.fmus.fmi.mpc_io:VARIABLES",
          "kinematics": "ismpc.fmus.fmi.kinematics_io:VARIABLES",
          "estimator": "ismpc.fmus.fmi.estimator_io:VARIABLES"}
KINDS = ("planner", "mpc", "kinematics", "estimator")


def variable_table(kind: str):
    module, attr = NATIVE[kind].split(":")
    return getattr(importlib.import_module(module), attr)


def fmu_cache_dir() -> Path:
    """Where built FMUs are kept for reuse: $ISMPC_CACHE_DIR/fmus, else the user's cache
    folder ($XDG_CACHE_HOME or ~/.cache)/ismpc/fmus."""
    root = os.environ.get("ISMPC_CACHE_DIR")
    if root:
        return Path(root) / "fmus"
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "ismpc" / "fmus"


def build_fmu(kind: str, out_dir: Path, cache: bool = True) -> Path:
    """Build out_dir/<kind>.fmu and return its path. cache: reuse the binaries compiled from the
    same sources before (fmu_cache_dir(); compiling them takes a few minutes), and keep new ones
    there."""
    if kind not in KINDS:
        raise ConfigError(f"unknown FMU {kind!r}; valid: {', '.join(KINDS)}")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    return _build_native(kind, out_dir, cache)


def _build_native(kind: str, out_dir: Path, cache: bool) -> Path:
    """The native FMU: its binaries compiled once per source hash in the FMU cache folder, and
    the packed FMU kept there per hash of everything it is made of (the C++ sources, the Python
    that writes its modelDescription and resources, the robot descriptions), so that a run copies
    it; in a temporary folder when cache is False or the cache folder is not writable."""
    from ismpc.fmus.fmi.native_build import build_native_fmu

    dest = out_dir / f"{kind}.fmu"
    cache_dir = fmu_cache_dir() if cache else None
    if cache_dir is not None:
        try:
            cache_dir.mkdir(parents=True, exist_ok=True)
        except OSError:
            cache_dir = None
    if cache_dir is None:
        return build_native_fmu(kind, dest, variable_table(kind), None)
    kept = cache_dir / f"{kind}-{fmu_inputs_hash()}.fmu"
    if not kept.is_file():
        with tempfile.TemporaryDirectory(prefix=f".{kind}_", dir=cache_dir) as tmp:
            os.replace(build_native_fmu(kind, Path(tmp) / f"{kind}.fmu", variable_table(kind), cache_dir),
                       kept)   # atomic: parallel builds keep one
    shutil.copyfile(kept, dest)
    return dest


def fmu_inputs_hash() -> str:
    """A hash of what a packed FMU is made of: the files under fmus/ (the C++ sources, the
    variable tables, the resources' writers and the cores they read the settings from) and
    robots/ (the robot descriptions)."""
    from ismpc.fmus.fmi.native_build import files_hash

    return files_hash(Path(__file__).resolve().parents[2], ("fmus", "robots"))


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
    """What a host needs to load these FMUs (markdown). Names no path of any machine."""
    return (
        "**The four FMUs are native**: each binary (`binaries/linux64/planner.so`, `mpc.so`, "
        "`kinematics.so`, `estimator.so`) is the component's C++ core (`fmus/native/`) with the "
        "FMI 2.0 functions, and needs nothing of the host but its C library (the C++ runtime is "
        "linked in; each exports only the `fmi2*` functions and holds no Python). Any FMI 2.0 "
        "co-simulation host loads them as they are: unzip, `dlopen` the binary, pass the "
        "`resources` folder's `file://` URI to `fmi2Instantiate` (the robots' defaults, kinematic "
        "trees, joint limits and postures are read from there). The `terrain` parameters and "
        "planner.fmu's `footsteps` take JSON text with the keys of the scenario file's sections; "
        "the communication step of mpc.fmu, kinematics.fmu and estimator.fmu must be their "
        "`delta_s` (the default experiment's 0.01 s for HRP-4). A bad parameter makes "
        "`fmi2ExitInitializationMode` return `fmi2Error`, and a failed step `fmi2DoStep`, each "
        "after a `logStatusError` message saying what failed and where; the instance then takes "
        "only `fmi2Reset`, `fmi2Terminate` and `fmi2FreeInstance`. Only `linux64` binaries are "
        "built.\n\n"
        "On its start values (no input connected) planner.fmu plans stepping in place at the "
        "start feet (a velocity of 0); "
        "on its start values (no input connected: `plan_count` 0, the measured CoM at height 0) "
        "mpc.fmu holds the robot standing in place: the CoM at the robot's standing height over "
        "(com_x_m, com_y_m), at rest, the ZMP under it, f_z = m g; kinematics.fmu holds its "
        "standing posture (the joint targets of its initialisation).\n"
    )
