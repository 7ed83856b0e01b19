"""Point an FMU's bundled modules at the resources folder of the instance being initialised.

Python caches modules by name, and one interpreter serves every FMU of a
process: when the same FMU is extracted twice (FMPy and libcosim each unpack it
to a temporary folder of their own), the second instance gets the modules
imported from the first folder. Once that folder is deleted, files the modules
read at run time (robot.yaml, URDFs) and submodules imported later would be
gone. bind_resources() re-roots the bundle's package paths and the robots folder
at the calling instance's own resources before it loads anything.
"""
from __future__ import annotations

import sys
from pathlib import Path

from ismpc.fmus.common.errors import ConfigError
from ismpc.robots import spec as robot_spec

BUNDLE = __name__.split(".")[0]     # "ismpc" in the source tree, ismpc_<kind>_<hash> in an FMU


def bind_resources(resources: str | None) -> None:
    """Use resources/<bundle>/ for submodule imports and robot files (no-op outside an FMU)."""
    if not resources:
        return
    root = Path(resources) / BUNDLE
    if not root.is_dir():
        return                       # the adapter runs from the source tree (tests, in-process)
    for name, module in list(sys.modules.items()):
        if (name == BUNDLE or name.startswith(BUNDLE + ".")) and hasattr(module, "__path__"):
            folder = str(root.joinpath(*name.split(".")[1:]))
            module.__path__ = [folder] + [p for p in module.__path__ if p != folder]
    if not hasattr(robot_spec, "ROBOTS_DIR"):
        raise ConfigError("robots.spec has no ROBOTS_DIR: update ismpc.fmus.fmi.resources")
    robot_spec.ROBOTS_DIR = root / "robots"
