"""Reads the scalar variables of an FMI 2.0 modelDescription.xml (standard library only).

Shared by build_fmu.py (the FMU's documentation/index.html) and variables_table.py (the
variables table of docs/model.md), so both show exactly what the modelDescription.xml says.
"""
from __future__ import annotations

import dataclasses
import xml.etree.ElementTree as ET
from pathlib import Path

TYPE_TAGS = ("Real", "Integer", "Boolean", "String", "Enumeration")


@dataclasses.dataclass(frozen=True)
class Variable:
    """One ScalarVariable, with the attributes of its type element flattened in."""

    name: str
    value_reference: int
    type: str
    causality: str
    variability: str
    start: str
    unit: str
    description: str


@dataclasses.dataclass(frozen=True)
class ModelInfo:
    """The header facts of a modelDescription.xml and its variables, in file order."""

    model_name: str
    guid: str
    fmi_version: str
    description: str
    model_identifier: str
    generation_tool: str
    variables: list[Variable]


def read(path: str | Path) -> ModelInfo:
    """Parses `path`; raises ValueError when it is not an FMI 2.0 Co-Simulation description."""
    root = ET.parse(path).getroot()
    if root.tag != "fmiModelDescription":
        raise ValueError(f"{path}: root element is <{root.tag}>, not <fmiModelDescription>")
    cs = root.find("CoSimulation")
    if cs is None or not cs.get("modelIdentifier"):
        raise ValueError(f"{path}: no <CoSimulation modelIdentifier=...> element")
    mv = root.find("ModelVariables")
    if mv is None:
        raise ValueError(f"{path}: no <ModelVariables> element")
    variables = []
    for sv in mv.findall("ScalarVariable"):
        type_el = next((child for child in sv if child.tag in TYPE_TAGS), None)
        if type_el is None:
            raise ValueError(f"{path}: variable {sv.get('name')!r} has no type element")
        variables.append(
            Variable(
                name=sv.get("name", ""),
                value_reference=int(sv.get("valueReference", "-1")),
                type=type_el.tag,
                # FMI 2.0 defaults when the attribute is absent (section 2.2.7)
                causality=sv.get("causality", "local"),
                variability=sv.get("variability", "continuous"),
                start=type_el.get("start", ""),
                unit=type_el.get("unit", ""),
                description=sv.get("description", ""),
            )
        )
    return ModelInfo(
        model_name=root.get("modelName", ""),
        guid=root.get("guid", ""),
        fmi_version=root.get("fmiVersion", ""),
        description=root.get("description", ""),
        model_identifier=cs.get("modelIdentifier", ""),
        generation_tool=root.get("generationTool", ""),
        variables=variables,
    )


CAUSALITY_ORDER = {"parameter": 0, "calculatedParameter": 1, "input": 2, "output": 3, "local": 4}


def grouped(variables: list[Variable]) -> list[Variable]:
    """Parameters first, then inputs, then outputs (file order kept within each group)."""
    return sorted(variables, key=lambda v: CAUSALITY_ORDER.get(v.causality, 9))
