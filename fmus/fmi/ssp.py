"""An SSP 1.0 file of the controller chain: planner -> mpc -> kinematics.

The wiring is by name: every output of an upstream FMU whose name is an input
of a downstream one is connected (plan[i].* from the planner to the MPC and the
kinematics; com_ref_*, next_footstep_*, phase, support_side, phase_time_left_s
from the MPC to the kinematics). Parameter values (and start values of
unconnected inputs) go into one inline parameter set per component. The fixed
step of the Open Simulation Platform annotation is the MPC sampling time. The
estimator FMU is not in it: its inputs are the plant's sensors and its outputs
reach the MPC and the kinematics through the host (ismpc.orchestrator.cosim.fmu_chain).
"""
from __future__ import annotations

import zipfile
from pathlib import Path
from typing import Any, Mapping
from xml.dom.minidom import parseString
from xml.etree.ElementTree import Element, SubElement, tostring

CHAIN = ("planner", "mpc", "kinematics")
_NS = {
    "xmlns:ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "xmlns:ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "xmlns:ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "xmlns:osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}


def chain_connections(variables: Mapping[str, tuple]) -> list[tuple[str, str, str, str]]:
    """(start component, output, end component, input) for every name match down the chain.

    variables: component -> its FmiVar table.
    """
    out = []
    for i, src in enumerate(CHAIN):
        outputs = [v.name for v in variables[src] if v.causality == "output"]
        for dst in CHAIN[i + 1:]:
            inputs = {v.name for v in variables[dst] if v.causality == "input"}
            out += [(src, name, dst, name) for name in outputs if name in inputs]
    return out


def _value_text(typ: str, value: Any) -> str:
    if typ == "Boolean":
        return "true" if value else "false"
    if typ == "Real":
        return repr(float(value))
    return str(int(value)) if typ == "Integer" else str(value)


def system_structure(variables: Mapping[str, tuple], parameters: Mapping[str, Mapping[str, Any]],
                     step_s: float, stop_s: float) -> bytes:
    """SystemStructure.ssd text; components refer to resources/<kind>.fmu."""
    root = Element("ssd:SystemStructureDescription", {**_NS, "name": "ismpc_controllers",
                                                      "version": "1.0"})
    system = SubElement(root, "ssd:System", name="ismpc_controllers",
                        description="IS-MPC controller chain: planner, mpc, kinematics")
    connections = chain_connections(variables)
    used = {(c, n) for a, o, b, i in connections for c, n in ((a, o), (b, i))}
    elements = SubElement(system, "ssd:Elements")
    for kind in CHAIN:
        table = {v.name: v for v in variables[kind]}
        comp = SubElement(elements, "ssd:Component", name=kind, source=f"resources/{kind}.fmu",
                          type="application/x-fmu-sharedlibrary")
        connectors = SubElement(comp, "ssd:Connectors")
        for v in variables[kind]:
            if (kind, v.name) in used:
                con = SubElement(connectors, "ssd:Connector", name=v.name, kind=v.causality)
                SubElement(con, f"ssc:{v.type}", {"unit": v.unit} if v.unit else {})
        values = parameters.get(kind, {})
        if values:
            bindings = SubElement(comp, "ssd:ParameterBindings")
            pv = SubElement(SubElement(bindings, "ssd:ParameterBinding"), "ssd:ParameterValues")
            pset = SubElement(pv, "ssv:ParameterSet", version="1.0", name=f"{kind}_values")
            params = SubElement(pset, "ssv:Parameters")
            for name, value in values.items():
                typ = table[name].type
                SubElement(SubElement(params, "ssv:Parameter", name=name), f"ssv:{typ}",
                           value=_value_text(typ, value))
    conns = SubElement(system, "ssd:Connections")
    for a, o, b, i in connections:
        SubElement(conns, "ssd:Connection", startElement=a, startConnector=o, endElement=b,
                   endConnector=i)
    exp = SubElement(root, "ssd:DefaultExperiment", startTime="0.0", stopTime=repr(float(stop_s)))
    ann = SubElement(SubElement(exp, "ssd:Annotations"), "ssc:Annotation",
                     type="com.opensimulationplatform")
    SubElement(SubElement(ann, "osp:Algorithm"), "osp:FixedStepAlgorithm",
               baseStepSize=repr(float(step_s)))
    return parseString(tostring(root, "UTF-8")).toprettyxml(indent="  ", encoding="UTF-8")


def write_ssp(fmu_dir: Path, out_path: Path, parameters: Mapping[str, Mapping[str, Any]] | None = None,
              step_s: float = 0.01, stop_s: float = 2.0) -> Path:
    """Write out_path (.ssp archive: SystemStructure.ssd and resources/<kind>.fmu)."""
    from ismpc.fmus.fmi.build import variable_table

    fmu_dir, out_path = Path(fmu_dir), Path(out_path)
    variables = {kind: variable_table(kind) for kind in CHAIN}
    ssd = system_structure(variables, parameters or {}, step_s, stop_s)
    with zipfile.ZipFile(out_path, "w", zipfile.ZIP_DEFLATED) as zf:
        zf.writestr("SystemStructure.ssd", ssd)
        for kind in CHAIN:
            zf.write(fmu_dir / f"{kind}.fmu", f"resources/{kind}.fmu")
    return out_path
