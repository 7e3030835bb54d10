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
from typing import Mapping, Optional, Union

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


__all__ = ["STRING_OUTPUTS", "export_container"]
