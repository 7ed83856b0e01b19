"""Copy the ismpc modules an FMU needs into its resources, under a unique top-level name.

pythonfmu runs every FMU of a process in one Python interpreter, and Python
caches modules by name: two FMUs importing a module of the same name would
share the first one loaded. So each FMU carries its own copy of the ismpc
modules it needs, renamed to ismpc_<kind>_<hash> where <hash> is taken from the
copied sources: FMUs of different kinds, or of different builds, never share
a module, and the host needs no ismpc installation. Only absolute imports of
ismpc are rewritten (from ismpc.x import y, import ismpc.x as z); relative
imports work unchanged because the package layout is kept.
"""
from __future__ import annotations

import hashlib
import re
import shutil
from dataclasses import dataclass
from pathlib import Path

from ismpc.fmus.common.errors import ConfigError

ISMPC_ROOT = Path(__file__).resolve().parents[2]
_IMPORT = re.compile(r"^(\s*)(from|import)(\s+)ismpc(?=[.\s])", re.MULTILINE)
_BARE_IMPORT = re.compile(r"^\s*import\s+ismpc(\.\w+)*\s*$", re.MULTILINE)
_SKIP_DIRS = {"__pycache__", "tests"}


@dataclass(frozen=True)
class Bundle:
    """What one FMU carries: ismpc paths (files or packages) and the adapter that becomes its slave."""

    kind: str                  # "mpc", "planner", "kinematics"
    adapter: str               # path of the adapter module, relative to the ismpc root
    paths: tuple[str, ...]     # files and package folders, relative to the ismpc root


def rewrite_imports(source: str, package: str, where: str) -> str:
    """source with every absolute import of ismpc redirected to package."""
    if _BARE_IMPORT.search(source):
        raise ConfigError(f"{where}: a bare 'import ismpc...' cannot be redirected into an FMU; "
                          f"use 'from ismpc.x import y' or 'import ismpc.x as y'")
    return _IMPORT.sub(lambda m: f"{m.group(1)}{m.group(2)}{m.group(3)}{package}", source)


def _files(bundle: Bundle) -> list[Path]:
    """Every file to copy (relative to the ismpc root), with the __init__.py of each parent package."""
    out: set[Path] = {Path("__init__.py")}
    adapter = Path(bundle.adapter)
    for rel in bundle.paths:
        src = ISMPC_ROOT / rel
        if not src.exists():
            raise ConfigError(f"FMU {bundle.kind}: {src} does not exist")
        found = [src] if src.is_file() else [
            p for p in src.rglob("*") if p.is_file() and not _SKIP_DIRS & set(p.relative_to(src).parts)
            and p.suffix not in (".pyc",)]
        for p in found:
            r = p.relative_to(ISMPC_ROOT)
            if r.name == "fmu_adapter.py":
                continue
            out.add(r)
            for parent in r.parents:
                if parent != Path(".") and (ISMPC_ROOT / parent / "__init__.py").exists():
                    out.add(parent / "__init__.py")
    out.discard(adapter)
    return sorted(out)


def bundle_name(bundle: Bundle) -> str:
    """ismpc_<kind>_<10 hex digits of the sources' hash>."""
    h = hashlib.sha256()
    for rel in _files(bundle) + [Path(bundle.adapter)]:
        h.update(str(rel).encode() + b"\0" + (ISMPC_ROOT / rel).read_bytes() + b"\0")
    return f"ismpc_{bundle.kind}_{h.hexdigest()[:10]}"


def stage_bundle(bundle: Bundle, staging: Path) -> tuple[Path, Path]:
    """Write staging/<name>/ (the renamed modules) and staging/<name>_slave.py (the adapter).

    Returns (package folder, slave script).
    """
    name = bundle_name(bundle)
    pkg = staging / name
    for rel in _files(bundle):
        dst = pkg / rel
        dst.parent.mkdir(parents=True, exist_ok=True)
        src = ISMPC_ROOT / rel
        if rel.suffix == ".py":
            dst.write_text(rewrite_imports(src.read_text(), name, str(rel)))
        else:
            shutil.copy2(src, dst)
    slave = staging / f"{name}_slave.py"
    slave.write_text(rewrite_imports((ISMPC_ROOT / bundle.adapter).read_text(), name, bundle.adapter))
    return pkg, slave
