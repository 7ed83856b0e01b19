"""FMI variable declarations shared by the FMU build, the orchestrator and the README table.

Each FMU's interface is declared once, as a tuple of FmiVar (ismpc.fmus.fmi.*_io): the native
binary compiles in the same table (the build checks that the two agree), the build writes the
modelDescription.xml's units and descriptions from it, and the orchestrator wires by its names.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable

from ismpc.fmus.common.errors import ConfigError

FMI_TYPES = ("Real", "Integer", "Boolean", "String")
CAUSALITIES = ("parameter", "input", "output")
_ZERO = {"Real": 0.0, "Integer": 0, "Boolean": False, "String": ""}


@dataclass(frozen=True)
class FmiVar:
    """One FMI 2.0 scalar variable.

    unit: the FMI unit name of a Real ("m", "m/s", "1" for dimensionless); empty for other types.
    start: required for parameters and inputs; outputs start at zero (or False / "").
    variability: empty means the default: "fixed" for parameters, "continuous" for Real
    inputs and outputs, "discrete" for Integer, Boolean and String ones.
    """

    name: str
    type: str
    causality: str
    description: str
    unit: str = ""
    start: Any = None
    variability: str = ""

    def __post_init__(self) -> None:
        if self.type not in FMI_TYPES:
            raise ConfigError(f"FMI variable {self.name}: type {self.type!r} is not one of {FMI_TYPES}")
        if self.causality not in CAUSALITIES:
            raise ConfigError(f"FMI variable {self.name}: causality {self.causality!r} is not one of "
                              f"{CAUSALITIES}")
        if (self.type == "Real") != bool(self.unit):
            raise ConfigError(f"FMI variable {self.name}: a Real needs a unit and only a Real has one")
        if self.causality != "output" and self.start is None:
            raise ConfigError(f"FMI variable {self.name}: a {self.causality} needs a start value")
        if not self.description:
            raise ConfigError(f"FMI variable {self.name}: the description is empty")

    @property
    def fmi_variability(self) -> str:
        if self.variability:
            return self.variability
        if self.causality == "parameter":
            return "fixed"
        return "continuous" if self.type == "Real" else "discrete"

    @property
    def initial_value(self) -> Any:
        return _ZERO[self.type] if self.start is None else self.start


def check_unique(variables: Iterable[FmiVar]) -> tuple[FmiVar, ...]:
    """The variables as a tuple; ConfigError naming the first duplicated name."""
    out, seen = tuple(variables), set()
    for v in out:
        if v.name in seen:
            raise ConfigError(f"FMI variable {v.name} is declared twice")
        seen.add(v.name)
    return out


def initial_values(variables: Iterable[FmiVar]) -> dict[str, Any]:
    """name -> start value (outputs: zero, False or the empty string)."""
    return {v.name: v.initial_value for v in variables}


def units_by_name(variables: Iterable[FmiVar]) -> dict[str, str]:
    """name -> unit of every Real variable."""
    return {v.name: v.unit for v in variables if v.type == "Real"}
