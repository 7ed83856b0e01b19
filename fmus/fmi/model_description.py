"""The modelDescription.xml of the native FMUs, written from their Python variable tables
(ismpc.fmus.fmi.variables.FmiVar): descriptions, variabilities and units, the units declared,
and the ModelStructure (Outputs, InitialUnknowns) as FMI 2.0 section 2.2.8 requires.
"""
from __future__ import annotations

from typing import Iterable
from xml.dom.minidom import parseString
from xml.etree.ElementTree import Element, SubElement, tostring

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.fmi.variables import FmiVar

# unit name -> (SI base unit exponents, factor): value in base units = factor * value
UNITS: dict[str, tuple[dict[str, int], float]] = {
    "1": ({}, 1.0),
    "m": ({"m": 1}, 1.0),
    "m/s": ({"m": 1, "s": -1}, 1.0),
    "m/s2": ({"m": 1, "s": -2}, 1.0),
    "s": ({"s": 1}, 1.0),
    "s2": ({"s": 2}, 1.0),
    "ms": ({"s": 1}, 1e-3),
    "1/s": ({"s": -1}, 1.0),
    "1/s2": ({"s": -2}, 1.0),
    "kg": ({"kg": 1}, 1.0),
    "N": ({"kg": 1, "m": 1, "s": -2}, 1.0),
    "N.m": ({"kg": 1, "m": 2, "s": -2}, 1.0),
    "rad": ({"rad": 1}, 1.0),
    "rad/s": ({"rad": 1, "s": -1}, 1.0),
}

def _unit_definitions(units: Iterable[str]) -> Element:
    node = Element("UnitDefinitions")
    for name in sorted(set(units)):
        if name not in UNITS:
            raise ConfigError(f"unit {name!r} has no definition; add it to "
                              f"ismpc.fmus.fmi.model_description.UNITS (known: {sorted(UNITS)})")
        exponents, factor = UNITS[name]
        unit = SubElement(node, "Unit", name=name)
        base = {k: str(e) for k, e in exponents.items()}
        if factor != 1.0:
            base["factor"] = repr(factor)
        SubElement(unit, "BaseUnit", base)
    return node


def _model_structure(variables: list[Element]) -> Element:
    """Outputs: every output. InitialUnknowns: outputs with initial calculated or approx
    (the default for outputs) and calculated parameters (FMI 2.0, section 2.2.8)."""
    node = Element("ModelStructure")
    outputs = SubElement(node, "Outputs")
    initial = SubElement(node, "InitialUnknowns")
    for index, sv in enumerate(variables, start=1):
        causality, init = sv.get("causality", "local"), sv.get("initial")
        if causality == "output":
            SubElement(outputs, "Unknown", index=str(index))
        if (causality == "output" and init in (None, "calculated", "approx")) or \
                (causality == "calculatedParameter" and init in (None, "calculated", "approx")):
            SubElement(initial, "Unknown", index=str(index))
    for child in (outputs, initial):
        if not len(child):
            node.remove(child)
    return node


def native_model_description(model_name: str, identifier: str, guid: str, description: str,
                             variables: tuple[FmiVar, ...], variable_step: bool) -> bytes:
    """modelDescription.xml of a native FMU (FMI 2.0 co-simulation): value reference = index in
    the variable table, units declared, ModelStructure as FMI 2.0 section 2.2.8 requires."""
    root = Element("fmiModelDescription", fmiVersion="2.0", modelName=model_name, guid=guid,
                   description=description, generationTool="ismpc", variableNamingConvention="structured",
                   numberOfEventIndicators="0")
    SubElement(root, "CoSimulation", modelIdentifier=identifier, needsExecutionTool="false",
               canHandleVariableCommunicationStepSize="true" if variable_step else "false",
               canInterpolateInputs="false", canBeInstantiatedOnlyOncePerProcess="false",
               canNotUseMemoryManagementFunctions="true", canGetAndSetFMUstate="false",
               canSerializeFMUstate="false", providesDirectionalDerivative="false")
    root.append(_unit_definitions(v.unit for v in variables if v.type == "Real"))
    SubElement(root, "LogCategories")
    # HRP-4's control period: a host that takes the default experiment steps the MPC right
    SubElement(root, "DefaultExperiment", startTime="0.0", stopTime="2.0", stepSize="0.01")
    SubElement(root.find("LogCategories"), "Category", name="logStatusError",
               description="a failed initialisation or step, with what failed")
    mv = SubElement(root, "ModelVariables")
    scalars = []
    for vr, v in enumerate(variables):
        sv = SubElement(mv, "ScalarVariable", name=v.name, valueReference=str(vr),
                        description=v.description, causality=v.causality,
                        variability=v.fmi_variability)
        attrs = {}
        if v.type == "Real":
            attrs["unit"] = v.unit
        if v.causality != "output":
            start = v.initial_value
            attrs["start"] = (("true" if start else "false") if v.type == "Boolean"
                              else str(start) if v.type == "String" else repr(start))
        else:
            sv.set("initial", "calculated")
        SubElement(sv, v.type, attrs)
        scalars.append(sv)
    root.append(_model_structure(scalars))
    return parseString(tostring(root, "UTF-8")).toprettyxml(indent="  ", encoding="UTF-8")
