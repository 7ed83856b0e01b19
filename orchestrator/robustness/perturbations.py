"""The perturbations of `ismpc robustness`, as data: each is a name and the `--set` overrides of
scenario keys that make it, so `ismpc run FILE --set KEY=VALUE` reproduces any one run.

A perturbation marked optional names a key that may not be in this version's key table yet (the
sensor model's); it is in the sets only when every key it sets is in the table, so none of them is
a no-op. A perturbation that only moves pushes is skipped for files without pushes.
"""
from __future__ import annotations

from dataclasses import dataclass

from ismpc.orchestrator.scenario.keys import iter_keys


@dataclass(frozen=True)
class Perturbation:
    name: str                      # part of the run names <scenario>--<name>
    overrides: tuple[str, ...]     # `--set` KEY.PATH=VALUE, applied after the user's own
    doc: str                       # what it changes, for the table in README.md / docs/robustness.md
    needs_pushes: bool = False     # skipped for a file without pushes (it would change nothing)
    optional: bool = False         # dropped while a key it sets is not in the key table

    def key_paths(self) -> list[str]:
        return [o.split("=", 1)[0].strip() for o in self.overrides]


TABLE: tuple[Perturbation, ...] = (
    Perturbation("friction-0.6", ("plant.friction=0.6",), "ground friction coefficient 0.6"),
    Perturbation("friction-0.8", ("plant.friction=0.8",), "ground friction coefficient 0.8"),
    Perturbation("friction-1.0", ("plant.friction=1.0",), "ground friction coefficient 1.0"),
    Perturbation("friction-1.2", ("plant.friction=1.2",), "ground friction coefficient 1.2"),
    Perturbation("physics-2khz", ("plant.physics_rate_hz=2000",), "physics at 2 kHz (default 1 kHz)"),
    Perturbation("solver-50", ("plant.solver_iterations=50",), "50 physics solver iterations per step"),
    Perturbation("solver-100", ("plant.solver_iterations=100",), "100 physics solver iterations per step"),
    Perturbation("mass-0.95", ("plant.mass_scale=0.95",), "every link's mass and inertia x 0.95 "
                 "(the controllers keep the URDF's)"),
    Perturbation("mass-1.05", ("plant.mass_scale=1.05",), "every link's mass and inertia x 1.05 "
                 "(the controllers keep the URDF's)"),
    Perturbation("trunk-com-fwd-1cm", ("plant.trunk_com_offset_m=0.01",), "the trunk's CoM 1 cm forward"),
    Perturbation("trunk-com-back-1cm", ("plant.trunk_com_offset_m=-0.01",), "the trunk's CoM 1 cm back"),
    Perturbation("sensor-noise", ("plant.sensor_noise=true",), "sensor noise on", optional=True),
    Perturbation("sensor-delay-1", ("plant.sensor_delay_ticks=1",), "one control period of sensor delay",
                 optional=True),
    Perturbation("push-earlier-0.1s", ("plant.push_time_shift_s=-0.1",), "each push of the file 0.1 s "
                 "earlier", needs_pushes=True),
    Perturbation("push-later-0.1s", ("plant.push_time_shift_s=0.1",), "each push of the file 0.1 s later",
                 needs_pushes=True),
)

_KEYS = {path for path, _ in iter_keys()}
PERTURBATIONS: dict[str, Perturbation] = {
    p.name: p for p in TABLE if not p.optional or all(k in _KEYS for k in p.key_paths())}

SETS: dict[str, tuple[str, ...]] = {
    "default": tuple(PERTURBATIONS),
    "quick": tuple(n for n in ("friction-0.8", "mass-1.05", "trunk-com-fwd-1cm", "push-later-0.1s")
                   if n in PERTURBATIONS),
}


def select(spec: str) -> list[Perturbation]:
    """The perturbations of a set name, or of a comma-separated list of perturbation names;
    ValueError naming the known ones otherwise."""
    if spec in SETS:
        return [PERTURBATIONS[n] for n in SETS[spec]]
    names = [n.strip() for n in spec.split(",") if n.strip()]
    unknown = [n for n in names if n not in PERTURBATIONS]
    if unknown or not names:
        raise ValueError(f"unknown perturbation set or name {', '.join(unknown) or repr(spec)}: the sets are "
                         f"{', '.join(SETS)}; the perturbations {', '.join(PERTURBATIONS)}")
    if len(set(names)) != len(names):
        raise ValueError(f"a perturbation is named twice in {spec!r}")
    return [PERTURBATIONS[n] for n in names]


def markdown_table() -> str:
    """The default set as a markdown table (README.md, docs/robustness.md)."""
    rows = ["| perturbation | `--set` | what |", "|---|---|---|"]
    for name in SETS["default"]:
        p = PERTURBATIONS[name]
        note = " (files with pushes only)" if p.needs_pushes else ""
        rows.append(f"| `{p.name}` | {', '.join(f'`{o}`' for o in p.overrides)} | {p.doc}{note} |")
    return "\n".join(rows) + "\n"
