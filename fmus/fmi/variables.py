"""FMI variable declarations shared by the FMU adapters, the build and the README table.

An adapter declares its interface once, as a tuple of FmiVar, and keeps every
value in one dict keyed by variable name. register_variables() hands that table
to pythonfmu (explicit getters and setters, so that structured names such as
plan[3].x_m need no Python attribute of that name). The build reads the same
table to add units and descriptions to the generated modelDescription.xml.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable, MutableMapping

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


def register_variables(slave, variables: Iterable[FmiVar], store: MutableMapping[str, Any]) -> None:
    """Register every variable with a pythonfmu Fmi2Slave; values live in store[name].

    Setting an output (FMI forbids it) logs a warning and changes nothing: no
    exception may reach pythonfmu. Value references follow the order of the
    table, so the table order is the modelDescription order.
    """
    from pythonfmu import Boolean, Fmi2Causality, Fmi2Variability, Integer, Real, String
    from pythonfmu.enums import Fmi2Status

    classes = {"Real": Real, "Integer": Integer, "Boolean": Boolean, "String": String}
    casts = {"Real": float, "Integer": int, "Boolean": bool, "String": str}
    for v in variables:
        cast = casts[v.type]

        def getter(name=v.name):
            return store[name]

        def setter(value, name=v.name, cast=cast):
            store[name] = cast(value)

        def refuse(value, name=v.name):
            slave.log(f"{name} is an output: setting it to {value!r} is ignored", Fmi2Status.warning)

        var = classes[v.type](
            v.name, causality=Fmi2Causality[v.causality],
            variability=Fmi2Variability[v.fmi_variability], description=v.description,
            getter=getter, setter=refuse if v.causality == "output" else setter)
        slave.register_variable(var, nested=False)
