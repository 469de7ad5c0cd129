"""FMI 3.0: the model description of an FMI 3.0 co-simulation FMU made from the FMI 2.0 one.

An FMI 3.0 FMU of the real-time model (``export(..., fmi_version=3)``) is the native FMU
(:mod:`.native`) with an FMI 3.0 model description: the native shim answers the FMI 3.0 calls as
their FMI 2.0 counterparts, so the variables are the same, with the same value references,
declared as FMI 3.0 ``Float64`` variables, plus the independent variable ``time`` that FMI 3.0
requires (value reference :func:`time_value_reference`, answered by the shim).  Its binary is
for 64-bit Linux only (``binaries/x86_64-linux``).
"""

from __future__ import annotations

import copy
import xml.etree.ElementTree as ET

from ..errors import FileFormatError

#: the FMI 3.0 platform folder of the binary
PLATFORM = "x86_64-linux"
#: attributes of an FMI 2.0 ``Real`` carried over to the FMI 3.0 ``Float64``
_REAL_ATTRIBUTES = ("start", "min", "max", "nominal", "unit", "displayUnit", "declaredType")


def _variables(md2: ET.Element) -> list[ET.Element]:
    mv = md2.find("ModelVariables")
    if mv is None:
        raise FileFormatError("<FMI 2.0 model description>", "ModelVariables", None, "missing")
    return list(mv.findall("ScalarVariable"))


def time_value_reference(xml2: bytes) -> int:
    """The value reference of ``time`` in the FMI 3.0 description of ``xml2``: one past the
    largest of the FMI 2.0 variables."""
    md2 = ET.fromstring(xml2)
    return 1 + max(int(v.get("valueReference")) for v in _variables(md2))


def model_description(xml2: bytes, step: float) -> bytes:
    """The FMI 3.0 ``modelDescription.xml`` for the FMI 2.0 one ``xml2`` (pythonfmu's), whose
    model step is ``step`` [s] (``fixedInternalStepSize``)."""
    md2 = ET.fromstring(xml2)
    if md2.get("fmiVersion") != "2.0":
        raise FileFormatError("<FMI 2.0 model description>", "fmiVersion", md2.get("fmiVersion"), "expected 2.0")
    cs2 = md2.find("CoSimulation")
    root = ET.Element(
        "fmiModelDescription",
        {
            "fmiVersion": "3.0",
            "modelName": md2.get("modelName", ""),
            "instantiationToken": md2.get("guid", ""),
            "description": md2.get("description", ""),
            "author": md2.get("author", ""),
            "generationTool": f"offhighway ({md2.get('generationTool', 'PythonFMU')} runtime)",
            "generationDateAndTime": md2.get("generationDateAndTime", ""),
            "variableNamingConvention": "structured",
        },
    )
    ET.SubElement(
        root,
        "CoSimulation",
        {
            "modelIdentifier": cs2.get("modelIdentifier"),
            "needsExecutionTool": "true",
            "canBeInstantiatedOnlyOncePerProcess": "false",
            "canGetAndSetFMUState": "false",
            "canSerializeFMUState": "false",
            "canHandleVariableCommunicationStepSize": "true",
            "fixedInternalStepSize": f"{step:.16g}",
            "hasEventMode": "false",
            "providesIntermediateUpdate": "false",
            "mightReturnEarlyFromDoStep": "false",
            "canReturnEarlyAfterIntermediateUpdate": "false",
        },
    )
    units = md2.find("UnitDefinitions")
    if units is not None:  # the same element in FMI 3.0 (time's unit added)
        units = copy.deepcopy(units)
        if not any(u.get("name") == "s" for u in units.findall("Unit")):
            ET.SubElement(ET.SubElement(units, "Unit", {"name": "s"}), "BaseUnit", {"s": "1"})
        root.append(units)
    cats = md2.find("LogCategories")
    if cats is not None:
        out = ET.SubElement(root, "LogCategories")
        for c in cats.findall("Category"):
            ET.SubElement(out, "Category", {k: v.replace("fmi2", "fmi3") for k, v in c.attrib.items()})
    de = md2.find("DefaultExperiment")
    if de is not None:
        ET.SubElement(root, "DefaultExperiment", dict(de.attrib))
    mv = ET.SubElement(root, "ModelVariables")
    variables = _variables(md2)
    ET.SubElement(
        mv,
        "Float64",
        {
            "name": "time",
            "valueReference": str(time_value_reference(xml2)),
            "causality": "independent",
            "variability": "continuous",
            "description": "[s] simulation time",
            **({"unit": "s"} if units is not None else {}),
        },
    )
    outputs, unknowns = [], []
    for v in variables:
        real = v.find("Real")
        if real is None:
            raise FileFormatError("<FMI 2.0 model description>", v.get("name"), None, "not a Real variable")
        attrs = {
            k: v.get(k)
            for k in ("name", "valueReference", "description", "causality", "variability", "initial")
            if v.get(k) is not None
        }
        attrs.update({k: real.get(k) for k in _REAL_ATTRIBUTES if real.get(k) is not None})
        ET.SubElement(mv, "Float64", attrs)
        if v.get("causality") == "output":
            outputs.append(v.get("valueReference"))
            if v.get("initial") in ("calculated", "approx"):
                unknowns.append(v.get("valueReference"))
    ms = ET.SubElement(root, "ModelStructure")
    for vr in outputs:
        ET.SubElement(ms, "Output", {"valueReference": vr})
    for vr in unknowns:  # FMI 3.0: each output of initial calculated
        ET.SubElement(ms, "InitialUnknown", {"valueReference": vr})
    ET.indent(root, space="\t")
    return b'<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="utf-8")
