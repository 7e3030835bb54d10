"""The string + top-drive controller system as an SSP (System Structure and Parameterization 1.0): an SSD
with the two FMUs (FMI 2.0 Co-Simulation), their connections, a system input ``setpoint.speed`` and an
SSV parameter set, zipped with the FMUs under ``resources/``.

::

    from drillstring import controllers
    from drillstring.cosim import ssp
    ctrl = controllers.SoftTorque.for_string({"well.inclination": 0.5})
    path = ssp.export_ssp("system.ssp", {"topdrive.mode": 0, "well.inclination": 0.5}, ctrl)
    res = ssp.simulate(path, stop_time=30.0, step=0.01, setpoint=([0, 5], [0, 10]))   # fmpy.ssp.simulate_ssp

What fmpy's SSP master does (``fmpy.ssp.simulate_ssp``): fixed-step Jacobi. Every connector starts at 0;
at each step every FMU gets its inputs from the connector values of the previous step, steps, and its
outputs are copied along the connections: every connection lags one step, the one from the system
input ``setpoint.speed`` too (``drillstring.cosim``'s ``algorithm="jacobi"`` gives the same numbers,
with the set-point delayed by one step). It reads no parameter bindings from the SSD itself, so
:func:`simulate` passes the SSV parameter set explicitly; it records each row at the time the step
*started* with the values at its end (:func:`simulate` shifts the time to the end of the step).
"""

from __future__ import annotations

import os
import zipfile
from pathlib import Path
from typing import Any, Dict, Mapping, Optional, Union
from xml.sax.saxutils import quoteattr

import numpy as np

from .. import fmu as dfmu
from ..atomic import write_atomically
from ..controllers import Controller, schedule
from ..table import check_parameters, variable

SSD_NS = ('xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" '
          'xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"')
STRING, CONTROLLER = "string", "ctrl"
# (source component, source connector, destination component, destination connector); "" = the system
CONNECTIONS = [
    (STRING, "topdrive.speed", CONTROLLER, "measured.speed"),
    (STRING, "topdrive.torque", CONTROLLER, "measured.torque"),
    (CONTROLLER, "motor_torque", STRING, "topdrive.motor_torque"),
    ("", "setpoint.speed", CONTROLLER, "setpoint.speed"),
]
RECORDED_STRING_OUTPUTS = ("topdrive.speed", "topdrive.torque", "bit.speed", "bit.torque")


def _connector(name: str, kind: str) -> str:
    return f'          <ssd:Connector name={quoteattr(name)} kind="{kind}"><ssc:Real/></ssd:Connector>\n'


def _ssd(stop_time: float) -> str:
    string_conn = [("topdrive.motor_torque", "input")] + [(n, "output") for n in RECORDED_STRING_OUTPUTS]
    ctrl_conn = [("setpoint.speed", "input"), ("measured.speed", "input"), ("measured.torque", "input"),
                 ("motor_torque", "output")]
    out = ['<?xml version="1.0" encoding="UTF-8"?>\n',
           f'<ssd:SystemStructureDescription {SSD_NS} version="1.0" name="drillstring_topdrive" '
           'generationTool="drillstring">\n',
           '  <ssd:System name="system">\n',
           '    <ssd:Connectors>\n',
           '      <ssd:Connector name="setpoint.speed" kind="input"><ssc:Real/></ssd:Connector>\n',
           '    </ssd:Connectors>\n',
           '    <ssd:ParameterBindings>\n',
           '      <ssd:ParameterBinding source="resources/parameters.ssv"/>\n',
           '    </ssd:ParameterBindings>\n',
           '    <ssd:Elements>\n']
    for name, source, conns in ((STRING, "resources/DrillString.fmu", string_conn),
                                (CONTROLLER, "resources/TopDriveController.fmu", ctrl_conn)):
        out.append(f'      <ssd:Component name="{name}" type="application/x-fmu-sharedlibrary" source="{source}">\n')
        out.append('        <ssd:Connectors>\n')
        out += [_connector(n, k) for n, k in conns]
        out.append('        </ssd:Connectors>\n')
        out.append('      </ssd:Component>\n')
    out.append('    </ssd:Elements>\n    <ssd:Connections>\n')
    for sc, sv, dc, dv in CONNECTIONS:
        start = f'startElement="{sc}" ' if sc else ""
        out.append(f'      <ssd:Connection {start}startConnector={quoteattr(sv)} endElement="{dc}" '
                   f'endConnector={quoteattr(dv)}/>\n')
    out.append('    </ssd:Connections>\n  </ssd:System>\n')
    out.append(f'  <ssd:DefaultExperiment startTime="0" stopTime="{stop_time!r}"/>\n')
    out.append('</ssd:SystemStructureDescription>\n')
    return "".join(out)


def _ssv(string_parameters: Mapping[str, float], controller_parameters: Mapping[str, float]) -> str:
    out = ['<?xml version="1.0" encoding="UTF-8"?>\n',
           '<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" '
           'version="1.0" name="parameters">\n', '  <ssv:Parameters>\n']
    integers = {"controller.type"}
    for name in string_parameters:
        if variable(name).type == "Integer":
            integers.add(name)
    for prefix, params in ((STRING, string_parameters), (CONTROLLER, controller_parameters)):
        for name, value in params.items():
            kind = "Integer" if name in integers else "Real"
            text = str(int(value)) if kind == "Integer" else repr(float(value))
            out.append(f'    <ssv:Parameter name={quoteattr(prefix + "." + name)}><ssv:{kind} value="{text}"/>'
                       '</ssv:Parameter>\n')
    out.append('  </ssv:Parameters>\n</ssv:ParameterSet>\n')
    return "".join(out)


def export_ssp(path: Union[str, os.PathLike], string_parameters: Optional[Mapping[str, float]],
               controller: Controller, *, stop_time: float = 10.0) -> Path:
    """Writes the SSP (FMI 2 FMUs) of the DrillString FMU with ``string_parameters`` (``topdrive.mode``
    must be 0, the default) driven by the TopDriveController FMU set up as ``controller``."""
    params = check_system(string_parameters, controller)

    def write(tmp: str) -> None:
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
            z.writestr("SystemStructure.ssd", _ssd(stop_time))
            z.writestr("resources/parameters.ssv", _ssv(params, controller.fmu_start_values()))
            z.write(dfmu.packaged_fmu(2, "DrillString"), "resources/DrillString.fmu")
            z.write(dfmu.packaged_fmu(2, "TopDriveController"), "resources/TopDriveController.fmu")

    return write_atomically(Path(path), write)


def check_system(string_parameters: Optional[Mapping[str, float]], controller: object) -> Dict[str, float]:
    """The checked string parameters of a DrillString + TopDriveController system (SSP, container FMU):
    ``topdrive.mode`` must be 0 (the controller drives the motor torque) and ``controller`` one of
    drillstring.controllers. Raises ValueError naming what is wrong."""
    params = check_parameters(dict(string_parameters or {}))
    if params.get("topdrive.mode", 0) != 0:
        raise ValueError(f"topdrive.mode: the controller drives the motor torque, so it must be 0, "
                         f"got {params['topdrive.mode']}")
    if not isinstance(controller, Controller):
        raise ValueError(f"controller: must be a drillstring.controllers controller (it becomes the "
                         f"TopDriveController FMU), got {type(controller).__name__}")
    return params


def simulate(path: Union[str, os.PathLike], stop_time: float, step: float,
             setpoint: Any = 0.0) -> Dict[str, np.ndarray]:
    """Runs the SSP with ``fmpy.ssp.simulate_ssp`` (its parameter set passed explicitly); returns
    ``{"time": end of each step, "<component>.<connector>": values}``."""
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import read_ssv

    parameter_set = read_ssv(str(path), resource="resources/parameters.ssv")
    sp = schedule(setpoint, "setpoint")
    rows = simulate_ssp(str(path), stop_time=stop_time, step_size=step, parameter_set=parameter_set,
                        input={"setpoint.speed": sp})
    out = {"time": np.asarray(rows["time"]) + step}
    for name in rows.dtype.names:
        if name != "time":
            out[name] = np.asarray(rows[name])
    return out


# SSP 1.0 connector types (its types are FMI 2's) of the FMI types that have one
SSP_TYPES = {"Real": "Real", "Float64": "Real", "Integer": "Integer", "Int32": "Integer", "Boolean": "Boolean",
             "String": "String"}


def export_system(system: Any, path: Union[str, os.PathLike], *, stop_time: float, start_time: float = 0.0) -> Path:
    """Writes any :class:`drillstring.cosim.System` of FMUs as an SSP 1.0: an SSD with every FMU (zipped
    under ``resources/``), a connector for each connected input and each numeric output of an SSP type
    (String ones when connected), the connections, and an SSV with the start values and the constant
    external inputs (by variable name). So fmpy's SSP master runs it: it wants every input connector
    connected and reads every output connector, which it cannot for String.

    What SSP 1.0 cannot hold is refused naming it: a Python component (export it as an FMU with
    :mod:`.pythonfmu`), a connected or given variable of a type SSP 1.0 has no connector for (FMI 3's
    Float32, Int8..UInt64 but Int32, Binary; Enumeration, which would need the SSD's enumerations),
    arrays, a connection that converts (SSP connects equal types; no rounding), and an external input
    that varies in time (a master takes those separately, e.g. fmpy's ``simulate_ssp(input=...)``).
    Orderings, early termination and the stop time are the master's business, not the SSP's; the SSD's
    ``DefaultExperiment`` holds ``start_time`` and ``stop_time`` exactly."""
    from .components import FMUComponent

    for name, comp in system.components.items():
        if not isinstance(comp, FMUComponent):
            raise ValueError(f"SSP export: component {name} is a Python controller, which an SSP cannot hold "
                             "(export it as an FMU with drillstring.cosim.pythonfmu)")

    def ssp_type(comp: str, var: str, why: str) -> str:
        type_, shape = system.components[comp].variable_type(var)
        if shape:
            raise ValueError(f"SSP export: {comp}.{var} is an array ({type_}{list(shape)}), which SSP 1.0 "
                             f"connectors cannot hold ({why})")
        if type_ not in SSP_TYPES:
            raise ValueError(f"SSP export: {comp}.{var} is {type_}, which SSP 1.0 has no connector type for ({why})")
        return SSP_TYPES[type_]

    for sc, sv, dc, dv, _ in system.connections:
        a, b = ssp_type(sc, sv, "connected"), ssp_type(dc, dv, "connected")
        if a != b:
            raise ValueError(f"SSP export: connection {sc}.{sv} → {dc}.{dv} converts {a} to {b}, "
                             "which an SSP connection does not")
    for (dc, dv) in system.external:
        if (dc, dv) not in system.constant_inputs:
            raise ValueError(f"SSP export: input {dc}.{dv} varies in time, which an SSP cannot hold "
                             "(give it to the master that runs the SSP)")
    values: Dict[str, Any] = {}
    for name, comp in system.components.items():
        for var, value in comp.start_values.items():
            ssp_type(name, var, "a start value")
            values[f"{name}.{var}"] = value
    for (dc, dv), value in system.constant_inputs.items():
        ssp_type(dc, dv, "an input")
        values[f"{dc}.{dv}"] = value
    out = ['<?xml version="1.0" encoding="UTF-8"?>\n',
           f'<ssd:SystemStructureDescription {SSD_NS} version="1.0" name="system" generationTool="drillstring">\n',
           '  <ssd:System name="system">\n',
           '    <ssd:ParameterBindings>\n      <ssd:ParameterBinding source="resources/parameters.ssv"/>\n'
           '    </ssd:ParameterBindings>\n    <ssd:Elements>\n']
    sources = {}
    for name, comp in system.components.items():
        sources[name] = f"resources/{name}.fmu"
        out.append(f'      <ssd:Component name={quoteattr(name)} type="application/x-fmu-sharedlibrary" '
                   f'source="{sources[name]}">\n        <ssd:Connectors>\n')
        connected = ({dv for _, _, dc, dv, _ in system.connections if dc == name}
                     | {sv for sc, sv, _, _, _ in system.connections if sc == name})
        for var in [v for v in comp.inputs() if v in connected] + comp.outputs():
            type_, shape = comp.variable_type(var)
            if shape or type_ not in SSP_TYPES or (type_ == "String" and var not in connected):
                continue  # not connectable in SSP 1.0 (refused above if it is connected)
            kind = "input" if var in comp.inputs() else "output"
            out.append(f'          <ssd:Connector name={quoteattr(var)} kind="{kind}"><ssc:{SSP_TYPES[type_]}/>'
                       '</ssd:Connector>\n')
        out.append('        </ssd:Connectors>\n      </ssd:Component>\n')
    out.append('    </ssd:Elements>\n    <ssd:Connections>\n')
    for sc, sv, dc, dv, _ in system.connections:
        out.append(f'      <ssd:Connection startElement={quoteattr(sc)} startConnector={quoteattr(sv)} '
                   f'endElement={quoteattr(dc)} endConnector={quoteattr(dv)}/>\n')
    out.append('    </ssd:Connections>\n  </ssd:System>\n')
    out.append(f'  <ssd:DefaultExperiment startTime="{float(start_time)!r}" stopTime="{float(stop_time)!r}"/>\n')
    out.append('</ssd:SystemStructureDescription>\n')
    ssv = ['<?xml version="1.0" encoding="UTF-8"?>\n',
           '<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" '
           'version="1.0" name="parameters">\n', '  <ssv:Parameters>\n']
    for name, value in values.items():
        comp, var = name.split(".", 1)
        kind = ssp_type(comp, var, "a value")
        text = (str(value).lower() if kind == "Boolean" else str(int(value)) if kind == "Integer"
                else repr(float(value)) if kind == "Real" else str(value))
        ssv.append(f'    <ssv:Parameter name={quoteattr(name)}><ssv:{kind} value={quoteattr(text)}/></ssv:Parameter>\n')
    ssv.append('  </ssv:Parameters>\n</ssv:ParameterSet>\n')

    def write(tmp: str) -> None:
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
            z.writestr("SystemStructure.ssd", "".join(out))
            z.writestr("resources/parameters.ssv", "".join(ssv))
            for name, comp in system.components.items():
                z.write(comp.path, sources[name])

    return write_atomically(Path(path), write)


__all__ = ["CONNECTIONS", "SSP_TYPES", "check_system", "export_ssp", "export_system", "simulate"]
