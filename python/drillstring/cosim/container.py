"""The string + top-drive controller system as one fmpy container FMU (FMI 3.0 Co-Simulation).

::

    from drillstring import controllers
    from drillstring.cosim import container
    ctrl = controllers.SoftTorque.for_string({"well.inclination": 0.5})
    path = container.export_container("Loop.fmu", {"well.inclination": 0.5}, ctrl, step=0.01)
    import fmpy
    res = fmpy.simulate_fmu(str(path), stop_time=30.0, output_interval=0.01,
                            input=np.array([(0, 0), (5, 10)], dtype=[("time", float), ("setpoint.speed", float)]))

It nests the DrillString and TopDriveController FMUs (FMI 3) in fmpy's generic container binary
(``fmpy.container_fmu``). Container variables: input ``setpoint.speed``; outputs ``topdrive.speed``,
``topdrive.torque``, ``bit.speed``, ``bit.torque``, ``motor_torque``; parameters: every string parameter
given and every ``controller.*`` parameter of the controller, with their values as start values.

What the container does: a fixed internal step ``step`` (``fixedInternalStepSize``); at each step every
nested FMU steps with the inputs it got from the connections at the previous step, then the connections
are copied: Jacobi, every connection one step late — the same numbers as ``drillstring.cosim``'s
``algorithm="jacobi"`` (tested to 1e-13). Inputs of the container reach the controller without lag.
"""

from __future__ import annotations

import os
import shutil
import tempfile
import uuid
from pathlib import Path
from typing import Any, Mapping, Optional, Union

from .. import fmu as dfmu
from ..atomic import write_atomically
from ..controllers import Controller
from ..table import variable
from .ssp import check_system

STRING_OUTPUTS = ("topdrive.speed", "topdrive.torque", "bit.speed", "bit.torque")


def export_container(path: Union[str, os.PathLike], string_parameters: Optional[Mapping[str, float]],
                     controller: Controller, *, step: float) -> Path:
    """Writes the container FMU; ``step`` [s] is its fixed communication step (use a divisor of the
    controller's sample period)."""
    from fmpy import read_model_description
    from fmpy.container_fmu.cli import create_container_fmu
    from fmpy.container_fmu.config import Component, Configuration, Connection
    from fmpy.model_description import CoSimulation, DefaultExperiment, ModelDescription, ModelVariable, Unknown

    params = check_system(string_parameters, controller)
    if not (isinstance(step, (int, float)) and step > 0):
        raise ValueError(f"step: must be > 0, got {step!r}")
    target = Path(path)
    work = Path(tempfile.mkdtemp(prefix="ds-container-"))
    try:
        comps = {}
        for name, model in (("ctrl", "TopDriveController"), ("string", "DrillString")):
            p = dfmu.export(work / f"{model}.fmu", fmi_version=3, model=model)
            comps[name] = Component(name=name, filename=p, modelDescription=read_model_description(str(p)))
        vars_of = {n: {v.name: v for v in c.modelDescription.modelVariables} for n, c in comps.items()}
        md = ModelDescription(fmiVersion="3.0", modelName="DrillStringTopDriveLoop",
                              instantiationToken="{" + str(uuid.uuid4()) + "}",
                              description="DrillString driven by a TopDriveController (drillstring), fmpy container",
                              coSimulation=CoSimulation(modelIdentifier="container_fmu", fixedInternalStepSize=step),
                              defaultExperiment=DefaultExperiment(startTime="0", stopTime="10", stepSize=repr(step)))
        mappings = {}

        def add(name: str, causality: str, variability: str, start: Optional[str], target_component: Optional[str],
                target_name: Optional[str], type_: str = "Float64") -> ModelVariable:
            v = ModelVariable(name=name, valueReference=len(md.modelVariables), type=type_, causality=causality,
                              variability=variability)
            v.start = start
            md.modelVariables.append(v)
            if target_component is not None:
                mappings[v] = [(comps[target_component], vars_of[target_component][target_name])]
            return v

        add("time", "independent", "continuous", None, None, None)
        add("setpoint.speed", "input", "continuous", "0", "ctrl", "setpoint.speed")
        for name, value in params.items():
            integer = variable(name).type == "Integer"
            add(name, "parameter", "fixed", str(int(value)) if integer else repr(float(value)), "string", name,
                "Int32" if integer else "Float64")
        for name, value in controller.fmu_start_values().items():
            integer = name == "controller.type"
            add(name, "parameter", "fixed", str(int(value)) if integer else repr(float(value)), "ctrl", name,
                "Int32" if integer else "Float64")
        for name, comp in [(n, "string") for n in STRING_OUTPUTS] + [("motor_torque", "ctrl")]:
            o = add(name, "output", "continuous", None, comp, name)
            md.outputs.append(Unknown(variable=o))
            md.initialUnknowns.append(Unknown(variable=o))
        wires = [("string", "topdrive.speed", "ctrl", "measured.speed"),
                 ("string", "topdrive.torque", "ctrl", "measured.torque"),
                 ("ctrl", "motor_torque", "string", "topdrive.motor_torque")]
        conns = [Connection(startElement=comps[a], startConnectors=[vars_of[a][av]], endElement=comps[b],
                            endConnectors=[vars_of[b][bv]]) for a, av, b, bv in wires]
        cfg = Configuration(parallelDoStep=False, modelDescription=md, components=list(comps.values()),
                            connections=conns, variableMappings=mappings)
        unz = work / "container"
        unz.mkdir()
        out = work / "container.fmu"
        create_container_fmu(cfg, unz, out)
        write_atomically(target, lambda tmp: shutil.copyfile(out, tmp))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return target


# FMI 3 type names of the container's own variables (a nested FMI 2 variable keeps its value type)
# (None: not a container variable: fmpy writes no valid FMI 3 String start, and has no Enumeration/Binary/Clock)
CONTAINER_TYPES = {"Real": "Float64", "Integer": "Int32", "Enumeration": None, "String": None, "Binary": None,
                   "Clock": None}


def export_system(system: Any, path: Union[str, os.PathLike], *, step: float) -> Path:
    """Writes any :class:`drillstring.cosim.System` of FMUs as one fmpy container FMU (FMI 3.0) stepping
    them with the fixed step ``step`` (Jacobi, as fmpy's container does): the connections inside, every
    unconnected input as a container input ``"<component>.<variable>"`` (a constant external input or a
    start value as its start), every output as a container output, and the other start values as
    container parameters. Variables the container cannot expose (arrays; Enumeration, String, Binary and
    Clock variables) are left out unless a value is given for them.

    What the container cannot hold is refused by name: a Python component (export it with
    :mod:`.pythonfmu`), a connection that converts (it copies equal types only, so no rounding, and an
    FMI 2 Real is not an FMI 3 Float64 to it), a value given for a variable it cannot expose (arrays
    may be connected inside), and an input that varies in time given
    here (drive the container input instead). The container has no last shorter step."""
    from fmpy import read_model_description
    from fmpy.container_fmu.cli import create_container_fmu
    from fmpy.container_fmu.config import Component, Configuration, Connection
    from fmpy.model_description import CoSimulation, DefaultExperiment, ModelDescription, ModelVariable, Unknown

    from .components import FMUComponent

    if not (isinstance(step, (int, float)) and step > 0):
        raise ValueError(f"step: must be > 0, got {step!r}")
    for name, comp in system.components.items():
        if not isinstance(comp, FMUComponent):
            raise ValueError(f"container export: component {name} is a Python controller, which a container "
                             "cannot hold (export it as an FMU with drillstring.cosim.pythonfmu)")
    for sc, sv, dc, dv, _ in system.connections:
        a, b = system.components[sc].variable_type(sv), system.components[dc].variable_type(dv)
        if a != b:
            raise ValueError(f"container export: connection {sc}.{sv} → {dc}.{dv} converts {a[0]} to {b[0]}, "
                             "which the container does not (it copies equal types)")
    for d in system.external:
        if d not in system.constant_inputs:
            raise ValueError(f"container export: input {d[0]}.{d[1]} varies in time, which the container file "
                             "cannot hold (drive the container's input of that name instead)")

    def exposed_type(comp: str, var: str, given: bool) -> Optional[str]:
        """The container variable's type; None (not exposed) for what it cannot be, an error if a value
        given for it would be lost."""
        type_, shape = system.components[comp].variable_type(var)
        t = CONTAINER_TYPES.get(type_, type_)
        if (shape or t is None) and given:
            raise ValueError(f"container export: {comp}.{var} ({type_}{list(shape) if shape else ''}) has a "
                             "value given, but cannot be a variable of the container (arrays, Enumeration, "
                             "String, Binary and Clock cannot)")
        return None if shape else t

    def text(value: Any) -> str:
        if isinstance(value, bool):
            return str(value).lower()
        return repr(value) if isinstance(value, float) else str(value)

    target = Path(path)
    comps = {name: Component(name=name, filename=c.path, modelDescription=read_model_description(str(c.path)))
             for name, c in system.components.items()}
    md = ModelDescription(fmiVersion="3.0", modelName="CosimSystem", instantiationToken="{" + str(uuid.uuid4()) + "}",
                          description="a drillstring.cosim system as an fmpy container",
                          coSimulation=CoSimulation(modelIdentifier="container_fmu", fixedInternalStepSize=step),
                          defaultExperiment=DefaultExperiment(startTime="0", stepSize=repr(step)))
    mappings = {}

    def add(name: str, causality: str, variability: str, start: Optional[str], comp: Optional[str], var: Optional[str],
            type_: str) -> ModelVariable:
        v = ModelVariable(name=name, valueReference=len(md.modelVariables), type=type_, causality=causality,
                          variability=variability)
        v.start = start
        md.modelVariables.append(v)
        if comp is not None:
            mappings[v] = [(comps[comp], comps[comp].modelDescription.modelVariables[
                [x.name for x in comps[comp].modelDescription.modelVariables].index(var)])]
        return v

    add("time", "independent", "continuous", None, None, None, "Float64")
    connected = {(dc, dv) for _, _, dc, dv, _ in system.connections}
    for name, comp in system.components.items():
        for var in comp.inputs():
            if (name, var) in connected:
                continue
            start = system.constant_inputs.get((name, var), comp.start_values.get(var))
            t = exposed_type(name, var, start is not None)
            if t is None:
                continue
            add(f"{name}.{var}", "input", "continuous" if t.startswith("Float") else "discrete",
                text(start) if start is not None else ("0" if t not in ("String", "Boolean") else
                                                       "false" if t == "Boolean" else ""), name, var, t)
        for var, value in comp.start_values.items():
            if var in comp.inputs():
                continue
            t = exposed_type(name, var, True)
            assert t is not None
            add(f"{name}.{var}", "parameter", "fixed", text(value), name, var, t)
    for name, comp in system.components.items():
        for var in comp.outputs():
            t = exposed_type(name, var, False)
            if t is None:
                continue
            variability = "continuous" if t.startswith("Float") else "discrete"
            o = add(f"{name}.{var}", "output", variability, None, name, var, t)
            md.outputs.append(Unknown(variable=o))
            md.initialUnknowns.append(Unknown(variable=o))
    by_name = {n: {v.name: v for v in c.modelDescription.modelVariables} for n, c in comps.items()}
    conns = [Connection(startElement=comps[sc], startConnectors=[by_name[sc][sv]], endElement=comps[dc],
                        endConnectors=[by_name[dc][dv]]) for sc, sv, dc, dv, _ in system.connections]
    cfg = Configuration(parallelDoStep=False, modelDescription=md, components=list(comps.values()),
                        connections=conns, variableMappings=mappings)
    work = Path(tempfile.mkdtemp(prefix="ds-container-"))
    try:
        unz = work / "container"
        unz.mkdir()
        out = work / "container.fmu"
        create_container_fmu(cfg, unz, out)
        write_atomically(target, lambda tmp: shutil.copyfile(out, tmp))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return target


__all__ = ["CONTAINER_TYPES", "STRING_OUTPUTS", "export_container", "export_system"]
