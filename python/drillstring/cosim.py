"""``drillstring.cosim``: a fixed-step co-simulation master on fmpy, for FMUs (ours and others', FMI 2.0
and 3.0 Co-Simulation, mixed) and Python controllers, connected by variable name.

::

    from drillstring import cosim, controllers
    sys = cosim.System()
    sys.add_fmu("string", "DrillString.fmu", {"topdrive.mode": 0, "well.inclination": 0.5})
    sys.add_controller("ctrl", controllers.ZTorque.for_string())      # or add_fmu(..., TopDriveController.fmu)
    sys.connect_topdrive("string", "ctrl")   # topdrive.speed → measured.speed, topdrive.torque → measured.torque,
                                             # motor_torque → topdrive.motor_torque
    sys.set_input("ctrl.setpoint.speed", ([0, 5], [0, 10]))
    res = sys.simulate(stop_time=60.0, step=0.01, algorithm="gauss-seidel",
                       record=["string.bit.speed", "string.topdrive.torque", "ctrl.motor_torque"])

Variables are addressed as ``"<component>.<variable>"`` (the component name has no dot).

Orderings, with communication points t_k = t_0 + k·h:

- ``"gauss-seidel"``: components are stepped in ``order`` (default: the order they were added); before its
  step each component's inputs are set from the current outputs of the components they are connected
  to, so a component later in the order sees the outputs of those already stepped. Put the controller
  first: it samples the string's outputs at t_k and its torque drives the string over [t_k, t_k+1) with
  no lag (what ``drillstring.controllers.closed_loop`` and fmpy's ``step_finished`` do).
- ``"jacobi"``: every input is set from the outputs at t_k before any component steps: every connection
  lags one step (fmpy's SSP master behaves so).

A Python component (``add_controller``) is anything with ``step(t, measurements) -> float`` or a plain
callable; at a communication step from t it is called with its inputs (the values connected to it, by
their names, e.g. ``measured.speed``) and its returned value becomes its output (``motor_torque``)
after the step, as the TopDriveController FMU does.

An FMU returning Error or Discard (or Fatal) stops the run with :class:`CosimError`, which names the
component, the call and the time, and carries the FMU's logged messages.
"""

from __future__ import annotations

import ctypes
import math
import time as _time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from .controllers import MEASUREMENTS, as_controller, schedule

ALGORITHMS = ("gauss-seidel", "jacobi")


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


def _split(qualified: str) -> Tuple[str, str]:
    if not isinstance(qualified, str) or "." not in qualified:
        raise ValueError(f"'{qualified}': address a variable as '<component>.<variable>'")
    comp, var = qualified.split(".", 1)
    return comp, var


# --- components ----------------------------------------------------------------------------------------
class Component:
    name: str

    def variable_names(self) -> List[str]:
        raise NotImplementedError

    def inputs(self) -> List[str]:
        raise NotImplementedError

    def outputs(self) -> List[str]:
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
        self.fmu = None
        self.messages: List[str] = []

    def variable_names(self):
        return list(self.vars)

    def inputs(self):
        return [n for n, v in self.vars.items() if v.causality == "input"]

    def outputs(self):
        return [n for n, v in self.vars.items() if v.causality == "output"]

    # logging
    def _log2(self, env, instance_name, status, category, message):
        self.messages.append(message.decode(errors="replace"))

    def _log3(self, env, status, category, message):
        self.messages.append(message.decode(errors="replace"))

    def _call(self, what: str, t: float, fn, *args, **kwargs):
        from fmpy.fmi1 import FMICallException
        try:
            return fn(*args, **kwargs)
        except FMICallException as e:
            status = {2: "Discard", 3: "Error", 4: "Fatal"}.get(getattr(e, "status", None), "an error")
            raise CosimError(self.name, what, t, status, self.messages) from None

    def instantiate(self, start_time: float, stop_time: Optional[float]):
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

    def exit_initialization(self, t: float):
        self._call("exitInitializationMode", t, self.fmu.exitInitializationMode)

    def set(self, values: Mapping[str, object], t: float):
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

    def do_step(self, t: float, h: float):
        if self.version == 2:
            self._call("doStep", t, self.fmu.doStep, currentCommunicationPoint=t, communicationStepSize=h)
        else:
            r = self._call("doStep", t, self.fmu.doStep, currentCommunicationPoint=t, communicationStepSize=h)
            if r is not None and len(r) >= 2 and r[1]:
                raise CosimError(self.name, "doStep", t, "terminateSimulation", self.messages)

    def terminate(self):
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

    def __init__(self, name: str, controller, inputs: Sequence[str] = MEASUREMENTS, output: str = "motor_torque"):
        self.name = name
        self.controller = as_controller(controller)
        self._inputs = list(inputs)
        self.output = output
        self.values = {n: 0.0 for n in self._inputs}
        self.value = 0.0

    def variable_names(self):
        return self._inputs + [self.output]

    def inputs(self):
        return list(self._inputs)

    def outputs(self):
        return [self.output]

    def instantiate(self, start_time, stop_time):
        self.value = 0.0

    def exit_initialization(self, t):
        pass

    def set(self, values: Mapping[str, float], t: float):
        for name, value in values.items():
            if name not in self.values:
                raise ValueError(f"{self.name}: no input '{name}' (inputs: {', '.join(self._inputs)})")
            self.values[name] = float(value)

    def get(self, names, t):
        out = []
        for name in names:
            if name == self.output:
                out.append(self.value)
            elif name in self.values:
                out.append(self.values[name])
            else:
                raise ValueError(f"{self.name}: no variable '{name}'")
        return out

    def do_step(self, t: float, h: float):
        try:
            u = float(self.controller.step(t, dict(self.values)))
        except Exception as e:
            raise CosimError(self.name, "step", t, type(e).__name__, [str(e)]) from e
        if not math.isfinite(u):
            raise CosimError(self.name, "step", t, "a non-finite output", [f"{self.output} = {u}"])
        self.value = u

    def terminate(self):
        pass


@dataclass
class CosimResult:
    """Recorded variables at the communication points: ``res["string.bit.speed"]``, ``res.time``."""

    time: np.ndarray
    data: Dict[str, np.ndarray]
    algorithm: str
    step: float
    wall_time: float
    stopped_early: bool = False

    def __getitem__(self, name: str) -> np.ndarray:
        if name == "time":
            return self.time
        try:
            return self.data[name]
        except KeyError:
            raise KeyError(f"'{name}' was not recorded (recorded: {', '.join(self.data)})") from None

    @property
    def names(self) -> List[str]:
        return list(self.data)

    def to_csv(self, path):
        names = self.names
        arr = np.column_stack([self.time] + [self.data[n] for n in names])
        np.savetxt(path, arr, delimiter=",", header=",".join(["time"] + names), comments="", fmt="%.12g")
        return Path(path)


class System:
    """Components, connections and external inputs; :meth:`simulate` runs them."""

    def __init__(self):
        self.components: Dict[str, Component] = {}
        self.connections: List[Tuple[str, str, str, str]] = []  # (src comp, src var, dst comp, dst var)
        self.external: Dict[Tuple[str, str], Callable[[float], float]] = {}

    def _add(self, comp: Component) -> Component:
        if not comp.name or "." in comp.name:
            raise ValueError(f"component name '{comp.name}': must be non-empty and have no '.'")
        if comp.name in self.components:
            raise ValueError(f"component '{comp.name}' exists already")
        self.components[comp.name] = comp
        return comp

    def add_fmu(self, name: str, path, start_values: Optional[Mapping[str, object]] = None, *,
                logging_on: bool = False) -> FMUComponent:
        return self._add(FMUComponent(name, path, start_values, logging_on))

    def add_controller(self, name: str, controller, *, inputs: Sequence[str] = MEASUREMENTS,
                       output: str = "motor_torque") -> PythonComponent:
        return self._add(PythonComponent(name, controller, inputs, output))

    def _resolve(self, qualified: str, kind: str) -> Tuple[str, str]:
        comp, var = _split(qualified)
        if comp not in self.components:
            raise ValueError(f"'{qualified}': no component '{comp}' (components: {', '.join(self.components)})")
        c = self.components[comp]
        names = c.outputs() if kind == "output" else c.inputs() if kind == "input" else c.variable_names()
        if var not in names:
            raise ValueError(f"'{qualified}': '{var}' is not an {kind} of {comp}"
                             + (f" ({kind}s: {', '.join(names)})" if len(names) < 30 else ""))
        return comp, var

    def connect(self, source: str, destination: str) -> None:
        """Connects output ``source`` ("comp.var") to input ``destination``; an input takes one source."""
        s = self._resolve(source, "output")
        d = self._resolve(destination, "input")
        if any((c[2], c[3]) == d for c in self.connections) or d in self.external:
            raise ValueError(f"'{destination}' is connected already")
        self.connections.append((*s, *d))

    def connect_topdrive(self, string: str, controller: str) -> None:
        """The standard string ↔ controller wiring (DrillString with topdrive.mode 0)."""
        self.connect(f"{string}.topdrive.speed", f"{controller}.measured.speed")
        self.connect(f"{string}.topdrive.torque", f"{controller}.measured.torque")
        self.connect(f"{controller}.motor_torque", f"{string}.topdrive.motor_torque")

    def set_input(self, destination: str, value) -> None:
        """Drives input ``destination`` from a constant, ``(times, values)`` or a function of time."""
        d = self._resolve(destination, "input")
        if any((c[2], c[3]) == d for c in self.connections):
            raise ValueError(f"'{destination}' is connected to an output already")
        self.external[d] = schedule(value, destination)

    def simulate(self, stop_time: float, step: float, *, start_time: float = 0.0,
                 algorithm: str = "gauss-seidel", order: Optional[Sequence[str]] = None,
                 record: Optional[Sequence[str]] = None,
                 progress: Union[bool, Callable[[float], object], None] = False) -> CosimResult:
        """Runs from ``start_time`` to ``stop_time`` with communication step ``step``; records ``record``
        (qualified names of any variables; default: every output of every component) at every point."""
        if algorithm not in ALGORITHMS:
            raise ValueError(f"algorithm: must be one of {', '.join(ALGORITHMS)}, got {algorithm!r}")
        for label, x in (("start_time", start_time), ("stop_time", stop_time), ("step", step)):
            if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
                raise ValueError(f"{label}: must be a finite number, got {x!r}")
        if step <= 0:
            raise ValueError(f"step: must be > 0, got {step}")
        if stop_time <= start_time:
            raise ValueError(f"stop_time: must be after start_time = {start_time}, got {stop_time}")
        if not self.components:
            raise ValueError("the system has no components")
        names = list(order) if order is not None else list(self.components)
        if sorted(names) != sorted(self.components):
            raise ValueError(f"order: must list every component once ({', '.join(self.components)}), got {names}")
        if record is None:
            record = [f"{c}.{v}" for c, comp in self.components.items() for v in comp.outputs()]
        rec = [self._resolve(r, "variable") for r in record]
        n_steps = int(math.floor((stop_time - start_time) / step + 1e-9))
        comps = [self.components[n] for n in names]
        by_dest: Dict[str, List[Tuple[str, str, str]]] = {n: [] for n in names}
        for sc, sv, dc, dv in self.connections:
            by_dest[dc].append((sc, sv, dv))
        ext_by: Dict[str, List[Tuple[str, Callable]]] = {n: [] for n in names}
        for (dc, dv), f in self.external.items():
            ext_by[dc].append((dv, f))

        report = (lambda f: True)
        bar = None
        if progress is True:
            from .progress import ProgressBar
            bar = ProgressBar(stop_time, force=True, label="co-simulating")
            report = bar
        elif callable(progress):
            report = progress

        times = np.empty(n_steps + 1)
        rows = np.empty((n_steps + 1, len(rec)))
        wall = _time.perf_counter()
        stopped = False
        try:
            for c in comps:
                c.instantiate(start_time, stop_time)
            # initial values: external inputs at t0 and connections (in order) before leaving initialisation
            for c in comps:
                self._set_inputs(c, by_dest, ext_by, start_time, None)
            for c in comps:
                c.exit_initialization(start_time)
            every = max(1, n_steps // 100)
            for k in range(n_steps + 1):
                t = start_time + k * step
                times[k] = t
                snapshot = None
                if algorithm == "jacobi" or k == n_steps:
                    snapshot = self._outputs_now(comps, by_dest, t)
                if k == n_steps:
                    self._record(rows, k, rec, t)
                    break
                if algorithm == "jacobi":
                    for c in comps:
                        self._set_inputs(c, by_dest, ext_by, t, snapshot)
                    self._record(rows, k, rec, t)
                    for c in comps:
                        c.do_step(t, step)
                else:
                    # record at t before anything moves, with the inputs the first component will see
                    for i, c in enumerate(comps):
                        self._set_inputs(c, by_dest, ext_by, t, None)
                        if i == 0:
                            self._record(rows, k, rec, t)
                        c.do_step(t, step)
                if k % every == 0 and report((k + 1) / n_steps) is False:
                    times, rows = times[:k + 1], rows[:k + 1]
                    stopped = True
                    break
        finally:
            for c in comps:
                c.terminate()
        return CosimResult(times, {r: rows[:, i] for i, r in enumerate(record)}, algorithm, step,
                           _time.perf_counter() - wall, stopped)

    # --- helpers
    def _outputs_now(self, comps, by_dest, t) -> Dict[Tuple[str, str], float]:
        needed = {}
        for c in comps:
            for sc, sv, dv in by_dest[c.name]:
                needed.setdefault(sc, set()).add(sv)
        out = {}
        for sc, vs in needed.items():
            vs = sorted(vs)
            for v, x in zip(vs, self.components[sc].get(vs, t)):
                out[(sc, v)] = x
        return out

    def _set_inputs(self, c, by_dest, ext_by, t, snapshot):
        values = {}
        for dv, f in ext_by[c.name]:
            values[dv] = f(t)
        for sc, sv, dv in by_dest[c.name]:
            values[dv] = snapshot[(sc, sv)] if snapshot is not None else self.components[sc].get([sv], t)[0]
        if values:
            c.set(values, t)

    def _record(self, rows, k, rec, t):
        for i, (comp, var) in enumerate(rec):
            rows[k, i] = self.components[comp].get([var], t)[0]


# --- system files ----------------------------------------------------------------------------------------
def load_system(path: Union[str, Path]) -> Tuple[System, dict]:
    """Reads a system TOML file; returns the system and the ``[simulation]`` settings.

    ::

        [simulation]
        stop_time = 30.0
        step = 0.01
        algorithm = "gauss-seidel"        # or "jacobi"
        order = ["ctrl", "string"]
        record = ["string.bit.speed", "string.topdrive.torque", "ctrl.motor_torque"]
        output = "cosim.csv"              # optional, relative to the file

        [[fmu]]
        name = "string"
        path = "DrillString.fmu"          # or model = "DrillString" (the packaged FMU), fmi_version = 2
        start_values = { "topdrive.mode" = 0, "well.inclination" = 0.5 }

        [[controller]]                    # a drillstring controller run in Python
        name = "ctrl"
        type = "ZTorque"                  # StiffPI, SoftTorque, ZTorque
        for_string = "string"             # tune from that FMU's start values (impedance, inertia, f_c)
        parameters = { highpass_frequency = 0.05 }

        [[connection]]
        from = "string.topdrive.speed"
        to = "ctrl.measured.speed"

        [inputs]
        "ctrl.setpoint.speed" = { times = [0, 5], values = [0, 10] }
    """
    try:
        import tomllib
    except ModuleNotFoundError:  # pragma: no cover
        import tomli as tomllib
    from . import controllers as C
    from . import fmu as dfmu

    path = Path(path)
    try:
        doc = tomllib.loads(path.read_text())
    except OSError as e:
        raise ValueError(f"{path}: cannot read ({e.strerror})") from None
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"{path}: not valid TOML: {e}") from None
    known = {"simulation", "fmu", "controller", "connection", "inputs", "topdrive_loop"}
    for key in doc:
        if key not in known:
            raise ValueError(f"{path}: unknown table [{key}] (known: {', '.join(sorted(known))})")
    system = System()
    starts: Dict[str, dict] = {}
    for i, f in enumerate(doc.get("fmu", [])):
        where = f"{path}: [[fmu]] #{i + 1}"
        extra = set(f) - {"name", "path", "model", "fmi_version", "start_values", "logging"}
        if extra:
            raise ValueError(f"{where}: unknown key(s) {', '.join(sorted(extra))}")
        if "name" not in f:
            raise ValueError(f"{where}: needs a name")
        if ("path" in f) == ("model" in f):
            raise ValueError(f"{where}: give either path or model")
        p = path.parent / f["path"] if "path" in f else dfmu.packaged_fmu(f.get("fmi_version", 2), f["model"])
        system.add_fmu(f["name"], p, f.get("start_values", {}), logging_on=bool(f.get("logging", False)))
        starts[f["name"]] = dict(f.get("start_values", {}))
    classes = {"StiffPI": C.StiffPI, "SoftTorque": C.SoftTorque, "ZTorque": C.ZTorque}
    for i, c in enumerate(doc.get("controller", [])):
        where = f"{path}: [[controller]] #{i + 1}"
        extra = set(c) - {"name", "type", "for_string", "parameters"}
        if extra:
            raise ValueError(f"{where}: unknown key(s) {', '.join(sorted(extra))}")
        if c.get("type") not in classes:
            raise ValueError(f"{where}: type must be one of {', '.join(classes)}, got {c.get('type')!r}")
        cls = classes[c["type"]]
        kw = dict(c.get("parameters", {}))
        if "for_string" in c:
            string = c["for_string"]
            if string not in starts:
                raise ValueError(f"{where}: for_string = {string!r} is not an [[fmu]]")
            params = {k: v for k, v in starts[string].items() if k != "case.file"}
            ctrl = cls.for_string(params, **kw)
        else:
            ctrl = cls(**kw)
        system.add_controller(c["name"], ctrl)
    for loop in doc.get("topdrive_loop", []):
        system.connect_topdrive(loop["string"], loop["controller"])
    for i, conn in enumerate(doc.get("connection", [])):
        if set(conn) != {"from", "to"}:
            raise ValueError(f"{path}: [[connection]] #{i + 1}: needs exactly 'from' and 'to'")
        system.connect(conn["from"], conn["to"])
    for name, value in doc.get("inputs", {}).items():
        if isinstance(value, dict):
            value = (value.get("times"), value.get("values"))
        system.set_input(name, value)
    sim = dict(doc.get("simulation", {}))
    extra = set(sim) - {"stop_time", "step", "start_time", "algorithm", "order", "record", "output"}
    if extra:
        raise ValueError(f"{path}: [simulation]: unknown key(s) {', '.join(sorted(extra))}")
    for key in ("stop_time", "step"):
        if key not in sim:
            raise ValueError(f"{path}: [simulation] needs {key}")
    if "output" in sim:
        sim["output"] = str(path.parent / sim["output"])
    return system, sim


def run_system(path: Union[str, Path], progress=False) -> CosimResult:
    system, sim = load_system(path)
    output = sim.pop("output", None)
    res = system.simulate(progress=progress, **sim)
    if output:
        res.to_csv(output)
    return res


__all__ = ["ALGORITHMS", "CosimError", "CosimResult", "FMUComponent", "PythonComponent", "System", "load_system",
           "run_system"]
