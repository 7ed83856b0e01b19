"""The values exchanged in the co-simulation: one numpy vector per FMI type, moved by the wiring.

Each component (the host and every FMU) owns a segment of the vector of each
type (Real, Integer, Boolean): its outputs, all of them for an FMU (so that the
host can read any), its output ports for the host. After an FMU steps, one
fmi2Get<Type> call per type fills its segment; before it steps, its connected
inputs are gathered from the vectors by index arrays computed once from the
checked wiring and set with one fmi2Set<Type> call per type.
"""
from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from ismpc.orchestrator.cosim.slave import EXCHANGED_TYPES, CosimError, FmuInstance, IoBlock
from ismpc.orchestrator.cosim.wiring import HOST, CheckedWiring, Port

_CAST = {"Real": float, "Integer": int, "Boolean": bool}
_DTYPES = {"Real": np.float64, "Integer": np.int32, "Boolean": np.int32}


class Bus:
    """Value vectors and the precomputed value-reference / index arrays of every FMU."""

    def __init__(self, wiring: CheckedWiring, fmus: Mapping[str, FmuInstance],
                 host_ports: tuple[Port, ...]) -> None:
        self.fmus = dict(fmus)
        names: dict[str, dict[str, list[str]]] = {c: {t: [] for t in EXCHANGED_TYPES}
                                                  for c in (HOST, *self.fmus)}
        for p in host_ports:
            if p.causality == "output":
                names[HOST][p.type].append(p.name)
        for c, fmu in self.fmus.items():
            for v in fmu.model_description.modelVariables:
                if v.causality == "output" and v.type in EXCHANGED_TYPES:
                    names[c][v.type].append(v.name)
        self.names = names
        self.index: dict[str, dict[str, tuple[str, int]]] = {c: {} for c in names}
        self._segments: dict[str, dict[str, tuple[int, int]]] = {c: {} for c in names}
        sizes = {t: 0 for t in EXCHANGED_TYPES}
        for c, by_type in names.items():
            for t, ns in by_type.items():
                self._segments[c][t] = (sizes[t], sizes[t] + len(ns))
                for k, n in enumerate(ns):
                    self.index[c][n] = (t, sizes[t] + k)
                sizes[t] += len(ns)
        self.data = {t: np.zeros(max(n, 1), dtype=_DTYPES[t]) for t, n in sizes.items()}
        self._out = {c: {t: fmu.block(t, names[c][t]) for t in EXCHANGED_TYPES}
                     for c, fmu in self.fmus.items()}
        self._in: dict[str, dict[str, tuple[IoBlock, np.ndarray]]] = {}
        targets: dict[str, dict[str, list[tuple[str, int]]]] = {}
        for link in wiring.links:
            if link.type not in EXCHANGED_TYPES:
                raise CosimError(f"{link.source_component}.{link.source} -> {link.target_component}."
                                 f"{link.target}: {link.type} values are set once, not exchanged per step")
            if link.target_component == HOST:
                continue   # the host reads FMU outputs from the vectors directly
            t, i = self.index[link.source_component][link.source]
            targets.setdefault(link.target_component, {}).setdefault(t, []).append((link.target, i))
        for c, by_type in targets.items():
            self._in[c] = {t: (self.fmus[c].block(t, [n for n, _ in pairs]),
                               np.array([i for _, i in pairs], dtype=np.intp))
                           for t, pairs in by_type.items()}
        self._changed = {c: True for c in self.fmus}

    def set_host(self, values: Mapping[str, Any]) -> None:
        """Host output ports by name (the signals it computes for this step)."""
        for name, value in values.items():
            t, i = self.index[HOST][name]
            self.data[t][i] = value

    def write_inputs(self, component: str) -> None:
        """Gather the component's connected inputs and set them, one call per FMI type."""
        fmu = self.fmus[component]
        for t, (block, idx) in self._in.get(component, {}).items():
            np.take(self.data[t], idx, out=block.values[:block.n])
            fmu.write(block)

    def read_outputs(self, component: str) -> None:
        """Get all outputs of the component into its segments, one call per FMI type."""
        fmu, changed = self.fmus[component], False
        for t, block in self._out[component].items():
            if not block.n:
                continue
            fmu.read(block)
            lo, hi = self._segments[component][t]
            segment, got = self.data[t][lo:hi], block.values[:block.n]
            changed = changed or not np.array_equal(segment, got)
            segment[:] = got
        self._changed[component] = changed

    def changed(self, component: str) -> bool:
        """True when the last read_outputs of the component changed any value."""
        return self._changed[component]

    def value(self, component: str, name: str) -> Any:
        """One output of the component (float, int, bool), without building values()'s dict."""
        t, i = self.index[component][name]
        return _CAST[t](self.data[t][i].item())

    def values(self, component: str) -> dict[str, Any]:
        """name -> value (float, int, bool) of the component's segment."""
        out: dict[str, Any] = {}
        for t, ns in self.names[component].items():
            lo, hi = self._segments[component][t]
            cast = _CAST[t]
            out.update(zip(ns, (cast(x) for x in self.data[t][lo:hi].tolist())))
        return out
