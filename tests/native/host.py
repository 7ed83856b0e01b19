"""Helpers that run FMUs in the plain-C FMI 2.0 co-simulation host tests/native/fmi2_host.c, for
the tests that use it (tests/test_native_host.py, test_fmu_hosts.py, test_native_planner_fmu.py;
tests/conftest.py gives the compiled host as the fixture `host`).

They make a chained run a few lines (FMU names are plain words; a variable is named
"FMU.VARIABLE", split at the first dot):

    fmus = [unpack_fmu(planner_fmu, tmp_path / "planner"), unpack_fmu(mpc_fmu, tmp_path / "mpc")]
    spec = host_spec(fmus, 0.0, 2.0, 0.01, set={"planner.vx_mps": 0.3},
                     connect=[("planner.plan_count", "mpc.plan_count")],
                     output=["mpc.com_ref_x_m"])
    out = check_run(host, spec, tmp_path, fmus)          # {"time": array, "mpc.com_ref_x_m": array}
"""
from __future__ import annotations

import csv
import io
import os
import shutil
import subprocess
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Mapping

import numpy as np
import pytest

HOST_SOURCE = Path(__file__).parent / "fmi2_host.c"
CFLAGS = ("-std=c99", "-O2", "-Wall", "-Wextra", "-Werror")
EXIT_DISCARD, EXIT_ERROR, EXIT_LOAD = 2, 3, 4
_TYPE_LETTER = {"Real": "r", "Integer": "i", "Enumeration": "i", "Boolean": "b", "String": "s"}

needs_cc = pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler (cc) found")


def fmi2_header_dir() -> Path:
    """The folder of the FMI 2.0 headers (fmi2Functions.h and the two it includes) that FMPy
    ships, in its package folder (fmpy/c-code in FMPy 0.3)."""
    import fmpy

    root = Path(fmpy.__file__).parent
    found = sorted(root.rglob("fmi2Functions.h"), key=lambda p: (len(p.parts), str(p)))
    for header in found:
        if (header.parent / "fmi2FunctionTypes.h").is_file() and (header.parent / "fmi2TypesPlatform.h").is_file():
            return header.parent
    pytest.fail(f"FMPy ({root}) ships no fmi2Functions.h with fmi2FunctionTypes.h and fmi2TypesPlatform.h")


def compile_host(out_dir: Path, flags: Iterable[str] = CFLAGS) -> Path:
    """Compile tests/native/fmi2_host.c with cc into out_dir/fmi2_host; fails the test on any
    compiler diagnostic (flags hold -Werror) and returns the executable."""
    exe = Path(out_dir) / "fmi2_host"
    cmd = ["cc", *flags, "-I", str(fmi2_header_dir()), "-o", str(exe), str(HOST_SOURCE), "-ldl", "-lm"]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, f"{' '.join(cmd)}\n{done.stdout}{done.stderr}"
    assert exe.is_file()
    return exe


@dataclass
class Unpacked:
    """An unzipped FMU, as the host's `fmu` line names it."""
    name: str
    dir: Path
    model_identifier: str
    guid: str
    variables: dict      # name -> fmpy ScalarVariable
    fmu: Path

    def ref(self, variable: str) -> tuple[str, int]:
        """(type letter, value reference) of a variable, by name."""
        try:
            v = self.variables[variable]
        except KeyError:
            raise KeyError(f"{self.fmu.name} has no variable {variable!r}") from None
        return _TYPE_LETTER[v.type], v.valueReference



def unpack_fmu(fmu: Path, dest: Path, name: str | None = None) -> Unpacked:
    """Unzip fmu into dest; model identifier, GUID and variables from its modelDescription.xml
    (fmpy.read_model_description). name: the instance name (default: the file's stem)."""
    from fmpy import read_model_description

    fmu, dest = Path(fmu), Path(dest)
    with zipfile.ZipFile(fmu) as z:
        z.extractall(dest)
    md = read_model_description(str(fmu))
    assert md.coSimulation is not None, f"{fmu} is not a co-simulation FMU"
    name = name or fmu.stem
    assert name.isidentifier(), f"FMU names are plain words, not {name!r}"
    return Unpacked(name, dest, md.coSimulation.modelIdentifier, md.guid,
                    {v.name: v for v in md.modelVariables}, fmu)


def _format_value(letter: str, value: Any) -> str:
    if letter == "r":
        return repr(float(value))
    if letter == "i":
        return str(int(value))
    if letter == "b":
        return "1" if (value if isinstance(value, bool) else str(value).lower() in ("1", "true")) else "0"
    return str(value).replace("\\", "\\\\").replace("\n", "\\n").replace("\t", "\\t")


def host_spec(fmus: list[Unpacked], start: float, stop: float, step: float, *,
              set: Mapping[str, Any] | None = None,
              connect: Iterable[tuple[str, str]] = (),
              output: Iterable[str] = ()) -> str:
    """The host's spec text. set: {"FMU.VARIABLE": value}; connect: ("SRC.VAR", "DST.VAR")
    pairs; output: "FMU.VARIABLE" names, which are also the CSV labels. FMUs step in the order
    of fmus."""
    by_name = {f.name: f for f in fmus}
    assert len(by_name) == len(fmus), "FMU names must differ"

    def resolve(qualified: str) -> tuple[Unpacked, str, int]:
        fmu_name, _, variable = qualified.partition(".")
        assert fmu_name in by_name, f"{qualified!r}: no FMU named {fmu_name!r}"
        return (by_name[fmu_name], *by_name[fmu_name].ref(variable))

    for f in fmus:
        for field in (str(f.dir), f.model_identifier, f.guid):
            assert field and not any(c.isspace() for c in field), f"blank in {field!r}"
    lines = [f"fmu {f.name} {f.dir} {f.model_identifier} {f.guid}" for f in fmus]
    for qualified, value in (set or {}).items():
        f, letter, vr = resolve(qualified)
        lines.append(f"set {f.name} {letter} {vr} {_format_value(letter, value)}")
    for src, dst in connect:
        fs, letter, vs = resolve(src)
        fd, letter_d, vd = resolve(dst)
        assert letter == letter_d, f"{src} ({letter}) and {dst} ({letter_d}) differ in type"
        lines.append(f"connect {fs.name} {letter} {vs} {fd.name} {vd}")
    for qualified in output:
        f, letter, vr = resolve(qualified)
        assert "," not in qualified and not any(c.isspace() for c in qualified)
        lines.append(f"output {f.name} {letter} {vr} {qualified}")
    lines.append(f"run {float(start)!r} {float(stop)!r} {float(step)!r}")
    return "\n".join(lines) + "\n"


def host_env(fmus: Iterable[Unpacked]) -> dict[str, str]:
    """The environment for the host: this process's without LD_PRELOAD, PYTHONHOME and
    PYTHONPATH (the native FMUs need no Python)."""
    return {k: v for k, v in os.environ.items() if k not in ("LD_PRELOAD", "PYTHONHOME", "PYTHONPATH")}


def run_host(host: Path, spec: str, work_dir: Path, env: Mapping[str, str] | None = None,
             timeout: float = 300) -> subprocess.CompletedProcess:
    """Write spec to work_dir/spec.txt and run the host on it (text output)."""
    spec_file = Path(work_dir) / "spec.txt"
    spec_file.write_text(spec)
    return subprocess.run([str(host), str(spec_file)], capture_output=True, text=True,
                          env=dict(env) if env is not None else None, timeout=timeout)


def parse_host_csv(text: str) -> dict[str, np.ndarray]:
    """The host's CSV as columns by label ("time" first): numeric columns as float arrays,
    others (Strings) as object arrays."""
    rows = list(csv.reader(io.StringIO(text)))
    assert rows and rows[0][0] == "time", f"no CSV header in the host's output: {text[:500]!r}"
    header, body = rows[0], rows[1:]
    assert all(len(r) == len(header) for r in body), "ragged CSV rows"
    columns = {}
    for j, label in enumerate(header):
        cells = [r[j] for r in body]
        try:
            columns[label] = np.array([float(c) for c in cells], dtype=float)
        except ValueError:
            columns[label] = np.array(cells, dtype=object)
    return columns


def check_run(host: Path, spec: str, work_dir: Path, fmus: Iterable[Unpacked]) -> dict[str, np.ndarray]:
    """Run the host with the environment the FMUs need; assert exit 0; return its columns."""
    done = run_host(host, spec, work_dir, host_env(fmus))
    assert done.returncode == 0, f"exit {done.returncode}\n{done.stderr[-4000:]}"
    return parse_host_csv(done.stdout)
