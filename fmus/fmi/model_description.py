"""Complete the modelDescription.xml that pythonfmu generates, so that the FMU is valid FMI 2.0.

pythonfmu 0.7 writes no ModelStructure/InitialUnknowns, declares Integer and
Boolean variables without a variability (that is, continuous: illegal for
them) and has no way to give a Real its unit. fix_model_description() takes the
adapter's own variable table (ismpc.fmus.fmi.variables.FmiVar) as the truth for
description, variability and unit, declares the units used, and rebuilds the
ModelStructure (Outputs, InitialUnknowns) as FMI 2.0 section 2.2.8 requires.
"""
from __future__ import annotations

import zipfile
from pathlib import Path
from typing import Iterable
from xml.dom.minidom import parseString
from xml.etree.ElementTree import Element, SubElement, fromstring, tostring

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.fmi.variables import FmiVar

# unit name -> (SI base unit exponents, factor): value in base units = factor * value
UNITS: dict[str, tuple[dict[str, int], float]] = {
    "1": ({}, 1.0),
    "m": ({"m": 1}, 1.0),
    "m/s": ({"m": 1, "s": -1}, 1.0),
    "m/s2": ({"m": 1, "s": -2}, 1.0),
    "s": ({"s": 1}, 1.0),
    "ms": ({"s": 1}, 1e-3),
    "1/s": ({"s": -1}, 1.0),
    "1/s2": ({"s": -2}, 1.0),
    "kg": ({"kg": 1}, 1.0),
    "N": ({"kg": 1, "m": 1, "s": -2}, 1.0),
    "N.m": ({"kg": 1, "m": 2, "s": -2}, 1.0),
    "rad": ({"rad": 1}, 1.0),
    "rad/s": ({"rad": 1, "s": -1}, 1.0),
}
_CHILD_ORDER = ("ModelExchange", "CoSimulation", "UnitDefinitions", "TypeDefinitions",
                "LogCategories", "DefaultExperiment", "VendorAnnotations", "ModelVariables",
                "ModelStructure")
_TYPES = ("Real", "Integer", "Boolean", "String", "Enumeration")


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


def _strip_whitespace(node: Element) -> None:
    node.text = None if node.text is None or not node.text.strip() else node.text
    node.tail = None
    for c in node:
        _strip_whitespace(c)


def fix_model_description(xml: bytes, variables: Iterable[FmiVar]) -> bytes:
    """The model description with units, descriptions, variabilities and ModelStructure completed."""
    spec = {v.name: v for v in variables}
    root = fromstring(xml)
    _strip_whitespace(root)
    mv = root.find("ModelVariables")
    scalars = list(mv.findall("ScalarVariable"))
    names = [sv.get("name") for sv in scalars]
    missing = sorted(set(names) - set(spec))
    extra = sorted(set(spec) - set(names))
    if missing or extra:
        raise ConfigError(f"modelDescription and variable table differ: not in the table {missing}, "
                          f"not in the modelDescription {extra}")
    for sv in scalars:
        v = spec[sv.get("name")]
        type_node = next(c for c in sv if c.tag in _TYPES)
        if type_node.tag != v.type:
            raise ConfigError(f"variable {v.name}: modelDescription type {type_node.tag}, table {v.type}")
        sv.set("description", v.description)
        sv.set("variability", v.fmi_variability)
        if v.type == "Real":
            type_node.set("unit", v.unit)
    for old in root.findall("UnitDefinitions") + root.findall("ModelStructure"):
        root.remove(old)
    root.append(_unit_definitions(v.unit for v in spec.values() if v.type == "Real"))
    root.append(_model_structure(scalars))
    children = sorted(root, key=lambda c: _CHILD_ORDER.index(c.tag))
    for c in list(root):
        root.remove(c)
    root.extend(children)
    return parseString(tostring(root, "UTF-8")).toprettyxml(indent="  ", encoding="UTF-8")


def fix_fmu(fmu_path: Path, variables: Iterable[FmiVar]) -> None:
    """Rewrite fmu_path in place with the completed modelDescription.xml."""
    fmu_path = Path(fmu_path)
    with zipfile.ZipFile(fmu_path) as zf:
        entries = [(info, zf.read(info)) for info in zf.infolist()]
    tmp = fmu_path.with_suffix(".fmu.tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zf:
        for info, data in entries:
            if info.filename == "modelDescription.xml":
                data = fix_model_description(data, variables)
            zf.writestr(info.filename, data)
    tmp.replace(fmu_path)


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
