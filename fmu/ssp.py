"""An SSP file (System Structure and Parameterization, SSP 1.0) connecting the cutting FMU and a controller FMU.

:func:`write_ssp` packs both FMUs into one ``.ssp`` archive with the system
structure a Modelica or FMI tool opens (``SystemStructure.ssd``): two
components, their connectors with units, the actuator loop as four signal
connections (the sensed motion to the controller, its force back), a
default experiment, and a parameter set (``resources/parameters.ssv``) bound
to the system. It follows the SSP 1.0 schema (fmpy checks it on reading), the
format SSP masters such as OMSimulator read; fmpy's
``fmpy.ssp.simulation.simulate_ssp`` (FMI 2.0) runs it, which the tests and
the tutorial do.

A master that steps the two FMUs one after the other and passes the values
afterwards (Jacobi, as fmpy's ``simulate_ssp``) delays the controller's force
by one communication step; a Gauss-Seidel master (OMSimulator, or
:func:`spindlekit.fmu.cosimulation.close_loop`) uses the controller's direct
feedthrough, which the controller FMU declares, and closes the loop without
delay. The cutting FMU declares no direct feedthrough, so no master finds an
algebraic loop.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path
from typing import Mapping

from spindlekit.errors import ParameterError

SSD = "http://ssp-standard.org/SSP1/SystemStructureDescription"
SSC = "http://ssp-standard.org/SSP1/SystemStructureCommon"
SSV = "http://ssp-standard.org/SSP1/SystemStructureParameterValues"
#: the actuator loop: (cutting FMU output, controller input) and (controller output, cutting FMU input)
LOOP = [(f"actuator_{q}_{d}", f"{q}_{d}") for q in ("displacement", "velocity") for d in "xy"]
FORCES = [(f"force_{d}", f"actuator_force_{d}") for d in "xy"]
FMU_TYPE = "application/x-fmu-sharedlibrary"


def _connectors(parent: ET.Element, variables) -> None:
    connectors = ET.SubElement(parent, f"{{{SSD}}}Connectors")
    for v in variables:
        connector = ET.SubElement(connectors, f"{{{SSD}}}Connector", name=v.name, kind=v.causality)
        ET.SubElement(connector, f"{{{SSC}}}Real", **({"unit": v.unit} if v.unit else {}))


def _parameter_set(name: str, values: Mapping[str, float]) -> bytes:
    ET.register_namespace("ssv", SSV)
    root = ET.Element(f"{{{SSV}}}ParameterSet", version="1.0", name=name)
    parameters = ET.SubElement(root, f"{{{SSV}}}Parameters")
    for key, value in values.items():
        parameter = ET.SubElement(parameters, f"{{{SSV}}}Parameter", name=key)
        ET.SubElement(parameter, f"{{{SSV}}}Real", value=repr(float(value)))
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True)


def write_ssp(path: str | Path, cutting: str | Path, controller: str | Path, *, stop_time: float,
              parameters: Mapping[str, float] | None = None, name: str = "actively_damped_cut") -> Path:
    """Write an SSP archive connecting a cutting FMU's actuator loop to a controller FMU.

    Parameters
    ----------
    path
        The ``.ssp`` file to write.
    cutting
        A cutting FMU of :func:`spindlekit.fmu.export` (best exported with
        ``control="external"``: the loop is the controller FMU's).
    controller
        A controller FMU of :func:`spindlekit.fmu.export_controller`.
    stop_time
        The default experiment's stop time, s.
    parameters
        Start values to bind, by ``component.variable`` name (components
        ``cut`` and ``controller``), e.g. ``{"cut.axial_depth": 6e-4}``.
    name
        The system's name.

    Returns
    -------
    pathlib.Path
        ``path``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from fmpy.ssp.ssd import read_ssd
    >>> from spindlekit import ModalModel, fmu
    >>> from spindlekit.components import CuttingProcess, EndMill, PDController
    >>> from spindlekit.fmu.ssp import write_ssp
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> modes = ModalModel.from_modes(x=[(921.99, 0.011, 1.3401e6)], y=[(921.99, 0.011, 1.3401e6)])
    >>> cut = fmu.export(modes, CuttingProcess(EndMill(0.02, 2), 6e8, 2e8, speed_rpm=10000), folder / "cut.fmu",
    ...                  control="external")
    >>> pd = fmu.export_controller(PDController(derivative=300.0), folder / "pd.fmu")
    >>> ssp = write_ssp(folder / "loop.ssp", cut, pd, stop_time=0.05, parameters={"controller.derivative": 500.0})
    >>> system = read_ssd(str(ssp)).system           # fmpy checks it against the SSP 1.0 schema
    >>> [c.name for c in system.elements]
    ['cut', 'controller']
    >>> len(system.connections)
    6
    """
    from fmpy import read_model_description

    path = Path(path)
    cutting, controller = Path(cutting), Path(controller)
    descriptions = {"cut": read_model_description(str(cutting)), "controller": read_model_description(str(controller))}
    for component, wanted in (("cut", [a for a, _ in LOOP] + [b for _, b in FORCES]),
                              ("controller", [b for _, b in LOOP] + [a for a, _ in FORCES])):
        names = {v.name for v in descriptions[component].modelVariables}
        missing = [n for n in wanted if n not in names]
        if missing:
            which = "cutting" if component == "cut" else "controller"
            raise ParameterError(f"fmu.write_ssp: parameter '{which}': the {component} FMU has no "
                                 f"{', '.join(missing)}; give a cutting FMU of fmu.export and a controller FMU of "
                                 "fmu.export_controller")
    ET.register_namespace("ssd", SSD)
    ET.register_namespace("ssc", SSC)
    root = ET.Element(f"{{{SSD}}}SystemStructureDescription", version="1.0", name=name,
                      generationTool="spindlekit")
    system = ET.SubElement(root, f"{{{SSD}}}System", name=name,
                           description="A milling cut whose actuator loop is closed by a controller FMU")
    if parameters:
        bindings = ET.SubElement(system, f"{{{SSD}}}ParameterBindings")
        ET.SubElement(bindings, f"{{{SSD}}}ParameterBinding", source="resources/parameters.ssv")
    driven = {end for _, end in LOOP + FORCES}
    elements = ET.SubElement(system, f"{{{SSD}}}Elements")
    for component, source in (("cut", cutting), ("controller", controller)):
        element = ET.SubElement(elements, f"{{{SSD}}}Component", name=component, type=FMU_TYPE,
                                source=f"resources/{component}.fmu")
        # every output, and the inputs the loop drives (the cut's speed, depth and feed keep their start values
        # or the parameter set's: a master may require every listed input to be connected)
        _connectors(element, [v for v in descriptions[component].modelVariables
                              if v.causality == "output" or (v.causality == "input" and v.name in driven)])
    connections = ET.SubElement(system, f"{{{SSD}}}Connections")
    for start, end in LOOP:
        ET.SubElement(connections, f"{{{SSD}}}Connection", startElement="cut", startConnector=start,
                      endElement="controller", endConnector=end)
    for start, end in FORCES:
        ET.SubElement(connections, f"{{{SSD}}}Connection", startElement="controller", startConnector=start,
                      endElement="cut", endConnector=end)
    ET.SubElement(root, f"{{{SSD}}}DefaultExperiment", startTime="0.0", stopTime=repr(float(stop_time)))
    ET.indent(root)
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(path.name + ".partial")
    with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("SystemStructure.ssd", ET.tostring(root, encoding="UTF-8", xml_declaration=True))
        archive.write(cutting, "resources/cut.fmu")
        archive.write(controller, "resources/controller.fmu")
        if parameters:
            archive.writestr("resources/parameters.ssv", _parameter_set("parameters", parameters))
    partial.replace(path)
    return path
