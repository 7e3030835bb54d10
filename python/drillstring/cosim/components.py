"""The components of a co-simulation (:class:`drillstring.cosim.System`): FMUs and Python controllers.

Both expose the same life cycle to the master: ``instantiate(start, stop)``, ``set``/``get`` by variable
name, ``exit_initialization``, ``do_step(t, h)`` and ``terminate``. A failing call becomes
:class:`CosimError`, naming the component, the call and the time.
"""

from __future__ import annotations

import ctypes
import math
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

from ..controllers import MEASUREMENTS, as_controller

__all__ = ["Component", "CosimError", "FMUComponent", "PythonComponent"]


class CosimError(RuntimeError):
    """A component failed: ``component``, ``call``, ``time``, ``status`` and the FMU's ``messages``."""

    def __init__(self, component: str, call: str, time: float, status: str, messages: Sequence[str] = ()):
        self.component, self.call, self.time, self.status = component, call, time, status
        self.messages = list(messages)
        text = f"{component}: {call} returned {status} at t = {time:.9g} s"
        if self.messages:
            text += ": " + " | ".join(self.messages[-5:])
        text += " (simulation stopped)"
        super().__init__(text)



class Component:
    """What the master needs of a component: its variables, and the life cycle ``instantiate`` →
    ``set``/``get``/``do_step`` … → ``terminate`` (an FMU's, or a Python controller's)."""

    name: str

    def variable_names(self) -> List[str]:
        raise NotImplementedError

    def inputs(self) -> List[str]:
        raise NotImplementedError

    def outputs(self) -> List[str]:
        raise NotImplementedError

    def instantiate(self, start_time: float, stop_time: Optional[float]) -> None:
        raise NotImplementedError

    def exit_initialization(self, t: float) -> None:
        raise NotImplementedError

    def set(self, values: Mapping[str, Any], t: float) -> None:
        raise NotImplementedError

    def get(self, names: Sequence[str], t: float) -> List[float]:
        raise NotImplementedError

    def do_step(self, t: float, h: float) -> None:
        raise NotImplementedError

    def terminate(self) -> None:
        raise NotImplementedError


class FMUComponent(Component):
    """An FMU (FMI 2.0 or 3.0 Co-Simulation) driven through fmpy's FMU2Slave / FMU3Slave."""

    def __init__(self, name: str, path: Union[str, Path], start_values: Optional[Mapping[str, object]] = None,
                 logging_on: bool = False):
        from fmpy import extract, read_model_description

        self.name = name
        self.path = Path(path)
        if not self.path.exists():
            raise ValueError(f"{name}: FMU file {self.path} does not exist")
        self.md = read_model_description(str(self.path))
        if self.md.coSimulation is None:
            raise ValueError(f"{name}: {self.path} has no Co-Simulation interface")
        self.version = int(self.md.fmiVersion.split(".")[0])
        if self.version not in (2, 3):
            raise ValueError(f"{name}: FMI {self.md.fmiVersion} is not supported (FMI 2.0 and 3.0 are)")
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.start_values = dict(start_values or {})
        for key in self.start_values:
            if key not in self.vars:
                raise ValueError(f"{name}: no variable '{key}' in {self.path.name}")
        self.logging_on = logging_on
        self._unzipdir = extract(str(self.path))
        self.fmu: Any = None
        self.messages: List[str] = []

    def variable_names(self) -> List[str]:
        return list(self.vars)

    def inputs(self) -> List[str]:
        return [n for n, v in self.vars.items() if v.causality == "input"]

    def outputs(self) -> List[str]:
        return [n for n, v in self.vars.items() if v.causality == "output"]

    # logging
    def _log2(self, env: Any, instance_name: Any, status: Any, category: Any, message: bytes) -> None:
        self.messages.append(message.decode(errors="replace"))

    def _log3(self, env: Any, status: Any, category: Any, message: bytes) -> None:
        self.messages.append(message.decode(errors="replace"))

    def _call(self, what: str, t: float, fn: Any, *args: Any, **kwargs: Any) -> Any:
        from fmpy.fmi1 import FMICallException
        try:
            return fn(*args, **kwargs)
        except FMICallException as e:
            names: Dict[Any, str] = {2: "Discard", 3: "Error", 4: "Fatal"}
            status = names.get(getattr(e, "status", None), "an error")
            raise CosimError(self.name, what, t, status, self.messages) from None

    def instantiate(self, start_time: float, stop_time: Optional[float]) -> None:
        from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                               fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
        from fmpy.fmi3 import FMU3Slave

        kw = dict(guid=self.md.guid, unzipDirectory=self._unzipdir,
                  modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=self.name)
        if self.version == 2:
            import fmpy
            self.fmu = FMU2Slave(**kw)
            cb = fmi2CallbackFunctions()
            cb.logger = fmi2CallbackLoggerTYPE(self._log2)
            cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(fmpy.calloc)
            cb.freeMemory = fmi2CallbackFreeMemoryTYPE(fmpy.free)
            try:
                from fmpy.logging import addLoggerProxy
                addLoggerProxy(ctypes.byref(cb))
            except Exception:  # pragma: no cover
                pass
            self._callbacks = cb
            self._call("instantiate", start_time, self.fmu.instantiate, callbacks=cb, loggingOn=self.logging_on)
            self._call("setupExperiment", start_time, self.fmu.setupExperiment, startTime=start_time,
                       stopTime=stop_time)
            self.set(self.start_values, start_time)
            self._call("enterInitializationMode", start_time, self.fmu.enterInitializationMode)
        else:
            self.fmu = FMU3Slave(**kw)
            self._call("instantiate", start_time, self.fmu.instantiate, loggingOn=self.logging_on,
                       logMessage=self._log3)
            self.set(self.start_values, start_time)
            self._call("enterInitializationMode", start_time, self.fmu.enterInitializationMode,
                       startTime=start_time, stopTime=stop_time)

    def exit_initialization(self, t: float) -> None:
        self._call("exitInitializationMode", t, self.fmu.exitInitializationMode)

    def set(self, values: Mapping[str, Any], t: float) -> None:
        for name, value in values.items():
            v = self.vars.get(name)
            if v is None:
                raise ValueError(f"{self.name}: no variable '{name}'")
            vr = [v.valueReference]
            if v.type in ("Real", "Float64"):
                fn = self.fmu.setReal if self.version == 2 else self.fmu.setFloat64
                self._call(f"set {name} = {value!r}", t, fn, vr, [float(value)])
            elif v.type in ("Integer", "Int32"):
                fn = self.fmu.setInteger if self.version == 2 else self.fmu.setInt32
                self._call(f"set {name} = {value!r}", t, fn, vr, [int(value)])
            elif v.type == "Boolean":
                self._call(f"set {name}", t, self.fmu.setBoolean, vr, [bool(value)])
            elif v.type == "String":
                self._call(f"set {name}", t, self.fmu.setString, vr, [str(value)])
            else:
                raise ValueError(f"{self.name}.{name}: type {v.type} is not supported by this master")

    def get(self, names: Sequence[str], t: float) -> List[float]:
        out = []
        for name in names:
            v = self.vars[name]
            if v.type in ("Real", "Float64"):
                fn = self.fmu.getReal if self.version == 2 else self.fmu.getFloat64
            elif v.type in ("Integer", "Int32"):
                fn = self.fmu.getInteger if self.version == 2 else self.fmu.getInt32
            elif v.type == "Boolean":
                fn = self.fmu.getBoolean
            else:
                raise ValueError(f"{self.name}.{name}: type {v.type} cannot be recorded or connected")
            out.append(float(self._call(f"get {name}", t, fn, [v.valueReference])[0]))
        return out

    def do_step(self, t: float, h: float) -> None:
        if self.version == 2:
            self._call("doStep", t, self.fmu.doStep, currentCommunicationPoint=t, communicationStepSize=h)
        else:
            r = self._call("doStep", t, self.fmu.doStep, currentCommunicationPoint=t, communicationStepSize=h)
            if r is not None and len(r) >= 2 and r[1]:
                raise CosimError(self.name, "doStep", t, "terminateSimulation", self.messages)

    def terminate(self) -> None:
        if self.fmu is None:
            return
        try:
            self.fmu.terminate()
        except Exception:
            pass
        try:
            self.fmu.freeInstance()
        except Exception:
            pass
        self.fmu = None


class PythonComponent(Component):
    """A Python controller: inputs by name (default the three measurements), one output."""

    def __init__(self, name: str, controller: Any, inputs: Sequence[str] = MEASUREMENTS, output: str = "motor_torque"):
        self.name = name
        self.controller = as_controller(controller)
        self._inputs = list(inputs)
        self.output = output
        self.values = {n: 0.0 for n in self._inputs}
        self.value = 0.0

    def variable_names(self) -> List[str]:
        return self._inputs + [self.output]

    def inputs(self) -> List[str]:
        return list(self._inputs)

    def outputs(self) -> List[str]:
        return [self.output]

    def instantiate(self, start_time: float, stop_time: Optional[float]) -> None:
        self.value = 0.0

    def exit_initialization(self, t: float) -> None:
        pass

    def set(self, values: Mapping[str, Any], t: float) -> None:
        for name, value in values.items():
            if name not in self.values:
                raise ValueError(f"{self.name}: no input '{name}' (inputs: {', '.join(self._inputs)})")
            self.values[name] = float(value)

    def get(self, names: Sequence[str], t: float) -> List[float]:
        out = []
        for name in names:
            if name == self.output:
                out.append(self.value)
            elif name in self.values:
                out.append(self.values[name])
            else:
                raise ValueError(f"{self.name}: no variable '{name}'")
        return out

    def do_step(self, t: float, h: float) -> None:
        try:
            u = float(self.controller.step(t, dict(self.values)))
        except Exception as e:
            raise CosimError(self.name, "step", t, type(e).__name__, [str(e)]) from e
        if not math.isfinite(u):
            raise CosimError(self.name, "step", t, "a non-finite output", [f"{self.output} = {u}"])
        self.value = u

    def terminate(self) -> None:
        pass
