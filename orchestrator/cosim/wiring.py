"""The co-simulation wiring as data: which output feeds which input, checked before the first step.

A connection joins `component.variable` to `component.variable`. A variable
name may hold `[*]`, meaning every index the component declares
(`planner.plan[*].x_m -> mpc.plan[*].x_m` stands for plan[0].x_m .. plan[N_PLAN - 1].x_m);
both ends must then have the same indices (the same size). The component
`host` is the orchestrator itself: its output ports are signals it computes
each step (the plant's CoM, the velocity command, where the feet landed), its
input ports take FMU outputs (the joint targets for the plant). Inputs that no
connection feeds take a default (held from the initialisation on).

check_wiring() verifies a table against the components' model descriptions:
every name exists, every connection goes from an output to an input of the
same FMI type (Real, Integer, Boolean, String) and size, no input is fed
twice, and every input is connected or given a default. It raises one
WiringError listing every problem, each naming the component and the
variable, with the close names when a name does not exist.
"""
from __future__ import annotations

import difflib
import re
from dataclasses import dataclass, field
from typing import Any, Iterable, Mapping

from ismpc.fmus.common.errors import ConfigError

HOST = "host"
_INDEX = re.compile(r"\[(\d+)\]")
_PY_TYPES = {"Real": (float, int), "Integer": (int,), "Boolean": (bool,), "String": (str,)}


class WiringError(ConfigError):
    """The wiring does not fit the FMUs; `problems` lists every mismatch."""

    def __init__(self, problems: list[str]) -> None:
        self.problems = list(problems)
        super().__init__(f"the co-simulation wiring has {len(self.problems)} problem(s):\n"
                         + "\n".join(f"  - {p}" for p in self.problems))


@dataclass(frozen=True)
class Port:
    """A host variable. causality "output": a signal the host computes and FMU inputs read;
    "input": a value the host takes from an FMU output."""

    name: str
    type: str
    causality: str
    description: str


@dataclass(frozen=True)
class Connection:
    """source -> target, each `component.variable` (the variable may hold `[*]`)."""

    source: str
    target: str

    def __str__(self) -> str:
        return f"{self.source} -> {self.target}"


@dataclass(frozen=True)
class WiringTable:
    """Connections, defaults of unconnected inputs ("component.variable" -> value), host ports."""

    connections: tuple[Connection, ...]
    defaults: Mapping[str, Any] = field(default_factory=dict)
    host_ports: tuple[Port, ...] = ()


@dataclass(frozen=True)
class Link:
    """One scalar connection of a checked wiring."""

    source_component: str
    source: str
    target_component: str
    target: str
    type: str


@dataclass(frozen=True)
class CheckedWiring:
    links: tuple[Link, ...]
    defaults: tuple[tuple[str, str, str, Any], ...]   # (component, variable, type, value)


def _variables(description) -> dict[str, tuple[str, str]]:
    """name -> (type, causality) of an fmpy ModelDescription or a sequence of variables
    (FmiVar, fmpy ModelVariable, Port: anything with name, type and causality)."""
    items = getattr(description, "modelVariables", description)
    return {v.name: (v.type, v.causality) for v in items}


def _split(ref: str) -> tuple[str, str]:
    component, dot, name = ref.partition(".")
    return component, name if dot else ""


def _pattern(name: str) -> str:
    return _INDEX.sub("[*]", name)


def _close(name: str, names: Iterable[str]) -> str:
    pool = sorted({_pattern(n) for n in names} if "[*]" in name else set(names))
    close = difflib.get_close_matches(name, pool, n=3, cutoff=0.6)
    return f"; close names: {', '.join(close)}" if close else ""


def _expand(component: str, name: str, variables: dict[str, tuple[str, str]]) -> dict[tuple, str]:
    """index tuple -> variable name matching `name` ([*]: any index); {(): name} for a scalar."""
    if "[*]" not in name:
        return {(): name} if name in variables else {}
    regex = re.compile(re.escape(name).replace(re.escape("[*]"), r"\[(\d+)\]") + "$")
    out = {}
    for n in variables:
        m = regex.match(n)
        if m:
            out[tuple(int(g) for g in m.groups())] = n
    return out


def _size(keys) -> str:
    return "a scalar" if keys == {()} else f"{len(keys)} elements"


class _Checker:
    def __init__(self, components: dict[str, dict[str, tuple[str, str]]]) -> None:
        self.components = components
        self.problems: list[str] = []
        self.fed: dict[tuple[str, str], str] = {}

    def resolve(self, ref: str, role: str, conn: Connection) -> tuple[str, dict[tuple, str]] | None:
        component, name = _split(ref)
        if component not in self.components:
            close = difflib.get_close_matches(component, list(self.components), n=3, cutoff=0.5)
            self.problems.append(
                f"{conn}: no component {component!r} (the {role}); components: "
                f"{', '.join(self.components)}" + (f"; did you mean {close[0]}?" if close else ""))
            return None
        variables = self.components[component]
        found = _expand(component, name, variables)
        if not found:
            self.problems.append(f"{conn}: {component} has no variable {name!r} (the {role})"
                                 + _close(name, variables))
            return None
        want = "output" if role == "source" else "input"
        wrong = [n for n in found.values() if variables[n][1] != want]
        if wrong:
            self.problems.append(f"{conn}: {component}.{wrong[0]} is {variables[wrong[0]][1]}, not an "
                                 f"{want}: a connection goes from an output to an input"
                                 + ("; set a parameter as a parameter, not by wiring"
                                    if variables[wrong[0]][1] == "parameter" else ""))
            return None
        return component, found

    def connect(self, conn: Connection) -> list[Link]:
        src = self.resolve(conn.source, "source", conn)
        dst = self.resolve(conn.target, "target", conn)
        if src is None or dst is None:
            return []
        (sc, sv), (dc, dv) = src, dst
        if set(sv) != set(dv):
            self.problems.append(f"{conn}: size mismatch: {conn.source} has {_size(set(sv))} but "
                                 f"{conn.target} has {_size(set(dv))}")
            return []
        links = []
        for key in sorted(sv):
            s_type, d_type = self.components[sc][sv[key]][0], self.components[dc][dv[key]][0]
            if s_type != d_type:
                self.problems.append(f"{conn}: type mismatch: {sc}.{sv[key]} is {s_type} but "
                                     f"{dc}.{dv[key]} is {d_type}")
                return []
            previous = self.fed.get((dc, dv[key]))
            if previous is not None:
                self.problems.append(f"{dc}.{dv[key]} is fed twice: by {previous} and by {conn}")
                continue
            self.fed[(dc, dv[key])] = str(conn)
            links.append(Link(sc, sv[key], dc, dv[key], s_type))
        return links

    def default(self, ref: str, value: Any) -> tuple[str, str, str, Any] | None:
        component, name = _split(ref)
        variables = self.components.get(component)
        if variables is None:
            self.problems.append(f"default {ref}: no component {component!r}; components: "
                                 f"{', '.join(self.components)}")
            return None
        if name not in variables:
            self.problems.append(f"default {ref}: {component} has no variable {name!r}"
                                 + _close(name, variables))
            return None
        typ, causality = variables[name]
        if causality != "input":
            self.problems.append(f"default {ref}: {component}.{name} is {causality}, not an input")
            return None
        ok = isinstance(value, _PY_TYPES[typ]) and not (typ != "Boolean" and isinstance(value, bool))
        if not ok:
            self.problems.append(f"default {ref}: {value!r} is not a {typ} value "
                                 f"({component}.{name} is {typ})")
            return None
        if (component, name) in self.fed:
            self.problems.append(f"default {ref}: {component}.{name} is also connected "
                                 f"({self.fed[(component, name)]}): give one or the other")
            return None
        return component, name, typ, value


def check_wiring(table: WiringTable, model_descriptions: Mapping[str, Any]) -> CheckedWiring:
    """Check the table against the components (name -> fmpy ModelDescription or variable list;
    the host's ports come from the table). Returns the scalar links and the defaults."""
    components = {name: _variables(md) for name, md in model_descriptions.items()}
    components.setdefault(HOST, _variables(table.host_ports))
    checker = _Checker(components)
    links = [link for conn in table.connections for link in checker.connect(conn)]
    defaults = [d for ref, value in table.defaults.items()
                if (d := checker.default(ref, value)) is not None]
    given = set(checker.fed) | {(c, n) for c, n, _, _ in defaults}
    for component, variables in components.items():
        for name, (typ, causality) in variables.items():
            if causality == "input" and (component, name) not in given:
                checker.problems.append(
                    f"{component}.{name} ({typ} input) is neither connected nor given a default: "
                    f"add a connection to it or a default for it")
    if checker.problems:
        raise WiringError(checker.problems)
    return CheckedWiring(tuple(links), tuple(defaults))


# -- the controller chain: planner -> mpc -> kinematics -> plant -> estimator ------------------

def _real(name: str, text: str) -> Port:
    return Port(name, "Real", "output", text)


COMMAND_PORTS = tuple(_real(n, f"velocity command at t: {t}") for n, t in (
    ("vx_mps", "forward, m/s"), ("vy_mps", "leftward, m/s"), ("yaw_rate_radps", "turning, rad/s"),
    ("com_height_m", "reference CoM height, m (<= 0: the planner's default)")))
FEET_PORTS = (Port("use_measured_feet", "Boolean", "output",
                   "true: the planner replans from the landed feet below"),
              *(_real(f"{side}_foot_{a}_m", f"{side} foot on the ground at t as the MPC landed it, {a}, m")
                for side in ("left", "right") for a in "xy"))
COM_PORTS = (*(_real(f"com_{a}_m", f"plant CoM at t, {a}, m") for a in "xyz"),
             *(_real(f"com_v{a}_mps", f"plant CoM velocity at t, {a}, m/s") for a in "xyz"))
SWING_PORTS = (Port("use_swing_foot", "Boolean", "output", "true: the swing foot position is known"),
               *(_real(f"swing_foot_{a}_m", f"swing foot position, {a}, m") for a in "xy"))
KINEMATICS_FROM_MPC = ("com_ref_x_m", "com_ref_y_m", "com_ref_z_m", "com_ref_vx_mps", "com_ref_vy_mps",
                       "com_ref_vz_mps", "next_footstep_index", "next_footstep_x_m", "next_footstep_y_m",
                       "next_footstep_z_m", "next_footstep_yaw_rad", "phase", "support_side",
                       "phase_time_left_s", "zmp_x_m", "zmp_y_m")
FEEDBACK_PORTS = (Port("use_support_feedback", "Boolean", "output",
                       "true: the plant's measured CoM and centre of pressure below are given"),
                  *(_real(f"measured_com_{a}_m", f"plant CoM at t, {a}, m") for a in "xy"),
                  *(_real(f"measured_cop_{a}_m", f"plant centre of pressure at t, {a}, m (NaN: no "
                          f"contact)") for a in "xy"),
                  *(_real(f"measured_{side}_sole_yaw_rad", f"plant {side} sole heading at t, rad (NaN: no "
                          f"contact)") for side in ("left", "right")),
                  *(_real(f"measured_{side}_sole_{a}_m", f"plant {side} sole centre at t, {a}, m (NaN: no "
                          f"contact)") for side in ("left", "right") for a in "xy"),
                  _real("measured_base_pitch_rad", "plant base pitch at t about the world y axis, "
                        "nose-down positive, rad"))


def _plan_connections(target: str) -> list[Connection]:
    from ismpc.fmus.fmi.plan_codec import PLAN_FIELDS

    return [Connection("planner.plan_count", f"{target}.plan_count"),
            *(Connection(f"planner.plan[*].{f}", f"{target}.plan[*].{f}") for f, *_ in PLAN_FIELDS)]


def _same_name(source: str, target: str, ports) -> list[Connection]:
    return [Connection(f"{source}.{p.name if isinstance(p, Port) else p}",
                       f"{target}.{p.name if isinstance(p, Port) else p}") for p in ports]


def chain_wiring(kinematics: bool = True, estimator: bool = False) -> WiringTable:
    """The wiring of the controller chain: host command and landed feet -> planner; plan window
    -> mpc (and kinematics); plant CoM and swing foot -> mpc; CoM reference, adapted next
    footstep and phase mpc -> kinematics; joint targets kinematics -> host (the plant); with
    estimator, the plant's sensor readings host -> estimator and its estimate estimator -> host
    (the host turns it into the MPC's CoM state and the kinematics' measured_* feedback)."""
    conns = [*_same_name(HOST, "planner", COMMAND_PORTS + FEET_PORTS), *_plan_connections("mpc"),
             *_same_name(HOST, "mpc", COM_PORTS + SWING_PORTS)]
    ports = COMMAND_PORTS + FEET_PORTS + COM_PORTS + SWING_PORTS
    defaults: dict[str, Any] = {"mpc.use_measured_state": True}
    if kinematics:
        from ismpc.fmus.fmi.kinematics_io import N_JOINTS

        conns += [*_plan_connections("kinematics"), *_same_name("mpc", "kinematics", KINEMATICS_FROM_MPC),
                  *_same_name(HOST, "kinematics", FEEDBACK_PORTS),
                  Connection("kinematics.q[*]", f"{HOST}.q[*]")]
        ports += FEEDBACK_PORTS + tuple(Port(f"q[{i}]", "Real", "input", "joint position target for the plant, rad")
                       for i in range(N_JOINTS))
        defaults["kinematics.use_next_footstep"] = True
    if estimator:
        ins, outs = estimator_ports()
        conns += [*_same_name(HOST, "estimator", ins), *_same_name("estimator", HOST, outs)]
        ports += ins + outs
    return WiringTable(tuple(conns), defaults, ports)


def estimator_ports() -> tuple[tuple[Port, ...], tuple[Port, ...]]:
    """The host's ports of the estimator: the plant's sensor readings (outputs, one per input of
    estimator.fmu, same name) and the estimate (inputs, one per output)."""
    from ismpc.fmus.fmi.estimator_io import INPUTS, OUTPUTS

    return (tuple(Port(v.name, v.type, "output", f"plant sensors: {v.description}") for v in INPUTS),
            tuple(Port(v.name, v.type, "input", f"estimate for the controllers: {v.description}")
                  for v in OUTPUTS))
