"""Every key of a scenario file, in one table: it drives the validator, the JSON Schema, the docs.

A key's value is described by a *kind* (Number, Integer, Boolean, String,
Interval, Vector3, Table, ListOf). Cross-key rules (times increasing, patches
not overlapping, exactly one of command/footsteps, ...) live in
scenario_check.py and are mentioned in the descriptions here.
"""
from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Union

from ismpc.fmus.mpc.params import MpcParams

try:   # the robot package is the authority on which robots exist
    from ismpc.robots import ROBOT_NAMES
except ImportError:   # pragma: no cover - robots package not importable
    ROBOT_NAMES = ("hrp4", "op3")
MODES = ("walk", "run")
NAME_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9._-]*$"
SLOPE_LIMIT_DEG = 30.0


@dataclass(frozen=True)
class Number:
    """A finite real number (YAML int or float, never a boolean); bounds optional."""

    minimum: float | None = None             # value >= minimum
    exclusive_minimum: float | None = None   # value > exclusive_minimum
    exclusive_maximum: float | None = None   # value < exclusive_maximum
    maximum: float | None = None             # value <= maximum


@dataclass(frozen=True)
class Integer:
    """A YAML integer (not a float, not a boolean)."""

    minimum: int | None = None


@dataclass(frozen=True)
class Boolean:
    """true or false."""


@dataclass(frozen=True)
class String:
    """A string, optionally one of `choices` or matching `pattern`; `what` names it in messages."""

    choices: tuple[str, ...] | None = None
    pattern: str | None = None
    what: str = "value"


@dataclass(frozen=True)
class Interval:
    """[low, high], two numbers with low < high."""


@dataclass(frozen=True)
class Vector3:
    """[x, y, z], three numbers."""


@dataclass(frozen=True)
class Table:
    """A mapping with a fixed set of keys."""

    keys: tuple["Key", ...]

    def names(self) -> list[str]:
        return [k.name for k in self.keys]

    def get(self, name: str) -> "Key | None":
        return next((k for k in self.keys if k.name == name), None)


@dataclass(frozen=True)
class ListOf:
    """A list of tables, at least min_items long."""

    item: Table
    min_items: int = 1


Kind = Union[Number, Integer, Boolean, String, Interval, Vector3, Table, ListOf]


@dataclass(frozen=True)
class Key:
    """One key: its name, value kind, description (with units) and default for the docs."""

    name: str
    kind: Kind
    doc: str
    required: bool = False
    default: str = ""


POSITIVE = Number(exclusive_minimum=0.0)
NON_NEGATIVE = Number(minimum=0.0)
RATIO = Number(exclusive_minimum=0.0, exclusive_maximum=1.0)

_XY = (
    Key("x_m", Interval(), "x extent [low, high] in m, world frame, low < high", required=True),
    Key("y_m", Interval(), "y extent [low, high] in m, world frame, low < high", required=True),
)
PATCH = Table(_XY + (
    Key("z_m", Number(), "height of the top face in m; patches that overlap in x-y must have "
        "the same height", required=True),
))
RAMP = Table(_XY + (
    Key("z_m", Number(), "height in m at x_m[0]", required=True),
    Key("slope_deg", Number(exclusive_minimum=-SLOPE_LIMIT_DEG, exclusive_maximum=SLOPE_LIMIT_DEG),
        "inclination in deg, rising along +x, strictly between -30 and 30", required=True),
))
OVERHANG = Table(_XY + (
    Key("z_m", Interval(), "[bottom, top] of the box in m, bottom < top", required=True),
))
TERRAIN = Table((
    Key("patches", ListOf(PATCH, 0), "horizontal patches (top faces of boxes)", default="[]"),
    Key("ramps", ListOf(RAMP, 0), "tilted rectangles rising along +x", default="[]"),
    Key("overhangs", ListOf(OVERHANG, 0), "boxes above the path; the robot passes below",
        default="[]"),
))
COMMAND_SEGMENT = Table((
    Key("t_s", NON_NEGATIVE, "start time in s; strictly increasing along the list (before the "
        "first segment the command is zero)", required=True),
    Key("vx_mps", Number(), "sagittal velocity in m/s", required=True),
    Key("vy_mps", Number(), "lateral velocity in m/s", default="0"),
    Key("yaw_rate_radps", Number(), "turning rate in rad/s, counter-clockwise positive",
        default="0"),
    Key("com_height_m", POSITIVE, "reference CoM height over the ZMP in m from t_s on",
        default="scenario com_height_m"),
))
FOOTSTEP = Table((
    Key("x_m", Number(), "footstep centre x in m, world frame", required=True),
    Key("y_m", Number(), "footstep centre y in m, world frame", required=True),
    Key("yaw_rad", Number(), "footstep orientation in rad", default="0"),
    Key("single_support_s", POSITIVE, "single support on this footstep in s, > 0", required=True),
    Key("transition_s", POSITIVE, "double support (walk) or flight (run) after the single "
        "support in s, > 0", required=True),
    Key("mode", String(MODES, what="mode"), "walk (double support follows) or run (flight follows)",
        required=True),
    Key("com_height_m", POSITIVE, "reference CoM height over the ZMP in m during this step",
        default="scenario com_height_m"),
))
PUSH = Table((
    Key("t_s", NON_NEGATIVE, "start time in s (pushes may come in any order)", required=True),
    Key("duration_s", POSITIVE, "how long the force is applied in s, > 0", required=True),
    Key("force_N", Vector3(), "force on the base [fx, fy, fz] in N, world frame", required=True),
))
CRITERIA = Table((
    Key("no_fall", Boolean(), "only the feet touch the ground and the base stays above a "
        "robot-specific height, to the end; false disables it", default="true"),
    Key("min_progress_m", Number(), "CoM x at the end minus CoM x at the start must be >= this, "
        "in m", default="not checked"),
    Key("no_overhang_contact", Boolean(), "the robot must not touch any overhang",
        default="false"),
    Key("max_com_height_error_m", POSITIVE, "max |plant CoM z - MPC reference CoM z| over the "
        "run in m, > 0",
        default="not checked"),
    Key("max_speed_error_mps", POSITIVE, "mean |CoM x speed - commanded vx| over the last half "
        "of the run in m/s, > 0; only with `command`", default="not checked"),
    Key("min_airborne_fraction", Number(minimum=0.0, maximum=1.0), "of the planned flights, the "
        "share in which no sole touched the ground must be >= this, in [0, 1] (physics plant; "
        "passes on the model plant, which has no contacts)", default="not checked"),
))
PLANNER = Table((
    Key("alpha", POSITIVE, "alpha of the step timing law T = T_bar (alpha + v_bar) / (alpha + v), "
        "in m/s", default="robot's"),
    Key("T_bar_s", POSITIVE, "nominal step duration T_bar in s", default="robot's"),
    Key("L_bar_m", POSITIVE, "nominal step length L_bar in m (v_bar = L_bar / T_bar)",
        default="robot's"),
    Key("L_max_m", POSITIVE, "longest walking step in m; longer steps run", default="robot's"),
    Key("double_support_fraction", RATIO, "share of the step spent in double support (walk) or "
        "flight (run), between 0 and 1 exclusive (the paper uses 0.2-0.4)", default="robot's"),
    Key("foot_distance_m", POSITIVE, "lateral distance between the feet in m", default="robot's"),
    Key("swing_height_m", POSITIVE, "apex height of the swing foot in m", default="robot's"),
    Key("max_command_accel_mps2", NON_NEGATIVE, "fastest change of the commanded horizontal "
        "velocity that the plan follows, in m/s^2 (a command's step becomes a ramp); 0: none, the "
        "step is planned at once (the paper's planner)", default="robot's"),
))
PLANT = Table((
    Key("physics_rate_hz", POSITIVE, "physics steps per second in Hz", default="1000"),
    Key("friction", POSITIVE, "Coulomb friction coefficient of the ground, > 0",
        default="plant's"),
    Key("gui", Boolean(), "open the PyBullet window", default="false"),
    Key("solver_iterations", Integer(minimum=1), "physics solver iterations per step, >= 1",
        default="plant's"),
    Key("com_filter_gain", Number(exclusive_minimum=0.0, maximum=1.0), "gain in (0, 1] of the "
        "filter on the measured CoM state fed to the MPC (1: no filtering)",
        default="plant's"),
    Key("flight_com_z_gain", Number(minimum=0.0, maximum=1.0), "gain in [0, 1] pulling the MPC's "
        "vertical CoM state (z, vz) to the measured one on the ticks of a flight in which no sole "
        "touched the ground (the CoM is then ballistic); 0: off", default="0"),
    Key("running_stance_vz_gain", Number(minimum=0.0, maximum=1.0), "gain in [0, 1] pulling the "
        "MPC's vertical CoM velocity to the measured one on the single supports of running steps "
        "(a flight follows); 0: off", default="0.6"),
    Key("flight_com_vx_gain", Number(minimum=0.0, maximum=1.0), "gain in [0, 1] pulling the "
        "MPC's CoM velocity along the world x axis to the measured one on the ticks of a flight in "
        "which no sole touched the ground (the velocity is then constant); 0: off", default="0"),
    Key("flight_com_vy_gain", Number(minimum=0.0, maximum=1.0), "as flight_com_vx_gain, along "
        "the world y axis", default="1"),
    Key("walking_com_velocity_gain", Number(minimum=0.0, maximum=1.0), "gain in [0, 1] pulling the "
        "MPC's horizontal CoM velocity to the estimated one on every tick while no running step is "
        "within a preview horizon of the tick (a push then reaches the MPC, which adapts the "
        "footsteps); 0: open loop", default="0.3"),
    Key("walking_velocity_band_mps", Number(minimum=0.0), "the walking feedback acts on the part of "
        "the velocity error beyond this band in m/s (the estimate's noise: 0.04 m/s rms with "
        "plant.sensor_noise), >= 0", default="0.05"),
    Key("flight_attitude_gain", Number(minimum=0.0, maximum=1.0), "gain in [0, 1] of the measured "
        "base pitch fed to the kinematic controller in flights: the sole targets turn about the CoM "
        "against the base's pitch error, so that the soles land as planned in the world; 0: off",
        default="1"),
    Key("mass_scale", POSITIVE, "every link's mass and inertia in the physics multiplied by this "
        "(not the drives' rotor inertia), > 0; the controllers keep the URDF's (mpc.mass_kg): a "
        "model error", default="1"),
    Key("trunk_com_offset_m", Number(), "the trunk's centre of mass (the rigid body holding the "
        "robot's torso_link) moved by this along its x axis (forward with the joints at zero) in "
        "the physics, in m; the controllers keep the URDF's: a model error", default="0"),
    Key("push_time_shift_s", Number(), "added to every push's t_s in s (a push then before 0 s "
        "starts at 0 s; one after duration_s never comes)", default="0"),
    Key("sensor_noise", Boolean(), "white noise on the sensors the state estimator reads (encoders, "
        "IMU, ankle force/torque; standard deviations in docs/sensors.md), seeded by the scenario's "
        "seed", default="false"),
    Key("sensor_delay_ticks", Integer(minimum=0), "the sensor readings reach the state estimator "
        "this many control periods late, >= 0", default="0"),
))

# Descriptions and bounds of the MpcParams fields that may be overridden under `mpc`.
_MPC_INFO: dict[str, tuple[str, Number | Integer | None]] = {
    "mass_kg": ("total robot mass m in kg", POSITIVE),
    "delta_s": ("MPC sampling time delta in s", POSITIVE),
    "control_horizon_s": ("control horizon T_c in s", POSITIVE),
    "preview_horizon_s": ("preview horizon T_p in s, >= control_horizon_s", POSITIVE),
    "f_min_N": ("minimum vertical ground reaction force in support f_z^min in N, eq. (9)",
                NON_NEGATIVE),
    "zmp_box_x_m": ("x size d_z,x of the moving ZMP region in m, eq. (13)", POSITIVE),
    "zmp_box_y_m": ("y size d_z,y of the moving ZMP region in m, eq. (13)", POSITIVE),
    "kin_box_x_m": ("x size d_a,x of the kinematic region in m, eq. (15)", POSITIVE),
    "kin_box_y_m": ("y size d_a,y of the kinematic region in m, eq. (15)", POSITIVE),
    "lateral_displacement_m": ("lateral displacement l between footsteps in m, eq. (15)",
                               POSITIVE),
    "alpha_z": ("QP-z weight on the CoM vertical velocity", NON_NEGATIVE),
    "beta_z": ("QP-z weight on the f_z increments", NON_NEGATIVE),
    "alpha_xy": ("QP-xy weight on the ZMP increments", NON_NEGATIVE),
    "beta_xy": ("QP-xy weight on the footstep deviation from the plan", NON_NEGATIVE),
    "kin_sigma": ("sigma of the height-dependent kinematic box", NON_NEGATIVE),
    "kin_max_step_height_m": ("largest step height Delta z_f^max in m", POSITIVE),
    "swing_speed_max_mps": ("largest swing foot speed v_sw^max in m/s, eq. (16)", POSITIVE),
    "friction_coefficient": ("friction coefficient mu used on tilted patches (section 9)",
                             POSITIVE),
    "max_footsteps": ("adaptable footsteps F in the control horizon, >= 1", Integer(minimum=1)),
    "solver": ("QP solver: proxqp (the C++ core, the only one of mpc.fmu) or any installed qpsolvers name (the Python implementation: --controllers inprocess)", None),
    "footstep_adaptation": ("false pins the footsteps to the plan", None),
    "swing_zmp_gain_m_per_mps2": ("the centre of pressure's shift in m per m/s^2 of the swing "
                                  "foot's acceleration (the swing leg's momentum, which the VH-IP "
                                  "leaves out): the walking ZMP's region is moved back by it; 0: "
                                  "the VH-IP alone", NON_NEGATIVE),
    "gravity_mps2": ("gravity acceleration in m/s^2", POSITIVE),
}
_UNIT_SUFFIXES = {"_s": "s", "_m": "m", "_kg": "kg", "_N": "N", "_mps": "m/s", "_mps2": "m/s^2",
                  "_hz": "Hz", "_deg": "deg", "_rad": "rad", "_radps": "rad/s"}


def _mpc_key(name: str, type_name: str) -> Key:
    doc, bound = _MPC_INFO.get(name, ("", None))
    base = {"bool": Boolean(), "str": String(), "int": Integer()}.get(type_name, Number())
    kind = bound if bound is not None and not isinstance(base, (Boolean, String)) else base
    if not doc:
        unit = next((u for s, u in sorted(_UNIT_SUFFIXES.items(), key=lambda i: -len(i[0]))
                     if name.endswith(s)), "")
        doc = f"MpcParams.{name}" + (f" in {unit}" if unit else "")
    return Key(name, kind, doc, default="robot's")


def mpc_table() -> Table:
    """The `mpc` section: one key per field of MpcParams, typed by its annotation."""
    return Table(tuple(_mpc_key(f.name, f.type if isinstance(f.type, str) else f.type.__name__)
                       for f in fields(MpcParams)))


SCENARIO = Table((
    Key("name", String(pattern=NAME_PATTERN, what="name"), "scenario name, also the run directory "
        "runs/<name>; letters, digits, '.', '_', '-'", default="the file's stem"),
    Key("robot", String(ROBOT_NAMES, what="robot"), "robot model: hrp4 or op3", required=True),
    Key("duration_s", POSITIVE, "simulated time in s, > 0", required=True),
    Key("seed", Integer(minimum=0), "seed of every random choice, >= 0", default="0"),
    Key("terrain", TERRAIN, "the world; absent or empty: flat ground at z = 0", default="flat"),
    Key("command", ListOf(COMMAND_SEGMENT), "piecewise constant velocity command (paper section "
        "6); exactly one of command and footsteps", default="one of the two"),
    Key("planner", PLANNER, "overrides of the robot's planner defaults", default="{}"),
    Key("footsteps", ListOf(FOOTSTEP), "explicit footstep plan; exactly one of command and "
        "footsteps", default="one of the two"),
    Key("com_height_m", POSITIVE, "default reference CoM height over the ZMP in m, > 0",
        default="robot's"),
    Key("pushes", ListOf(PUSH, 0), "external forces on the robot's base", default="[]"),
    Key("criteria", CRITERIA, "pass conditions; the scenario passes when all hold",
        default="no_fall only"),
    Key("mpc", mpc_table(), "overrides of the robot's IS-MPC parameters", default="{}"),
    Key("plant", PLANT, "overrides of the plant settings", default="{}"),
))


def kind_label(kind: Kind) -> str:
    """Short human name of a kind, for messages and docs."""
    if isinstance(kind, Number):
        bounds = []
        if kind.minimum is not None:
            bounds.append(f">= {kind.minimum:g}")
        if kind.exclusive_minimum is not None:
            bounds.append(f"> {kind.exclusive_minimum:g}")
        if kind.exclusive_maximum is not None:
            bounds.append(f"< {kind.exclusive_maximum:g}")
        if kind.maximum is not None:
            bounds.append(f"<= {kind.maximum:g}")
        return "number" + (f" ({', '.join(bounds)})" if bounds else "")
    if isinstance(kind, Integer):
        return "integer" + (f" (>= {kind.minimum})" if kind.minimum is not None else "")
    if isinstance(kind, String):
        return " \\| ".join(kind.choices) if kind.choices else "string"
    if isinstance(kind, Interval):
        return "[low, high]"
    if isinstance(kind, Vector3):
        return "[x, y, z]"
    if isinstance(kind, ListOf):
        return "list"
    return {Boolean: "boolean", Table: "mapping"}[type(kind)]


def iter_keys(table: Table = SCENARIO, prefix: str = ""):
    """Yield (dotted path, Key) for every key, depth first; list items appear as `path[]`."""
    for key in table.keys:
        path = f"{prefix}{key.name}"
        yield path, key
        if isinstance(key.kind, Table):
            yield from iter_keys(key.kind, path + ".")
        elif isinstance(key.kind, ListOf):
            yield from iter_keys(key.kind.item, path + "[].")


def keys_markdown() -> str:
    """A markdown table of every scenario key: path, type, required/default, description."""
    rows = ["| key | type | default | description |", "|---|---|---|---|"]
    for path, key in iter_keys():
        default = "required" if key.required else (key.default or "none")
        doc = key.doc.replace("|", "\\|")
        rows.append(f"| `{path}` | {kind_label(key.kind)} | {default} | {doc} |")
    return "\n".join(rows) + "\n"
