"""``drillstring.cosim``'s master: :class:`System` (components, connections, external inputs) and its
fixed-step :meth:`System.simulate`, which returns a :class:`CosimResult`. The orderings are described in
the package docstring (:mod:`drillstring.cosim`).
"""

from __future__ import annotations

import math
import time as _time
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Set, Tuple, TypeVar, Union

import numpy as np

from ..controllers import MEASUREMENTS, schedule
from ..timeseries import TimeSeries
from .components import Component, CosimError, FMUComponent, PythonComponent

__all__ = ["ALGORITHMS", "CosimError", "CosimResult", "System"]

ALGORITHMS = ("gauss-seidel", "jacobi")

ComponentT = TypeVar("ComponentT", bound=Component)


def _split(qualified: str) -> Tuple[str, str]:
    if not isinstance(qualified, str) or "." not in qualified:
        raise ValueError(f"'{qualified}': address a variable as '<component>.<variable>'")
    comp, var = qualified.split(".", 1)
    return comp, var


class CosimResult(TimeSeries):
    """Recorded variables at the communication points: ``res["string.bit.speed"]``, ``res.time``, ``res.names``.

    Also: ``algorithm``, ``step`` [s], ``wall_time`` [s] and ``stopped_early`` (a progress callback
    returned False). ``res.data`` is the dict of recorded columns.
    """

    def __init__(self, time: Any, data: Mapping[str, Any], algorithm: str, step: float, wall_time: float,
                 stopped_early: bool = False):
        super().__init__(time, data)
        self.algorithm = algorithm
        self.step = step
        self.wall_time = wall_time
        self.stopped_early = stopped_early

    @property
    def data(self) -> Dict[str, np.ndarray]:
        return self._data

    def _missing(self, name: object) -> Exception:
        return KeyError(f"'{name}' was not recorded (recorded: {', '.join(self.names)})")

    def __repr__(self) -> str:
        return (f"<CosimResult {self.samples} points, {len(self.names)} variables, {self.algorithm}, "
                f"step {self.step:g} s>")


class System:
    """Components, connections and external inputs; :meth:`simulate` runs them."""

    def __init__(self) -> None:
        self.components: Dict[str, Component] = {}
        self.connections: List[Tuple[str, str, str, str]] = []  # (src comp, src var, dst comp, dst var)
        self.external: Dict[Tuple[str, str], Callable[[float], float]] = {}

    def _add(self, comp: ComponentT) -> ComponentT:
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

    def add_autodriller(self, name: str, autodriller) -> PythonComponent:
        """An autodriller run in Python (:class:`drillstring.autodriller.AutoDriller`): the inputs of the
        AutoDriller FMU (``setpoint.weight_on_bit``, ..., ``measured.weight_on_bit``), output
        ``hoist.velocity``."""
        from ..autodriller import MEASUREMENTS as AUTODRILLER_INPUTS, OUTPUT
        return self._add(PythonComponent(name, autodriller, AUTODRILLER_INPUTS, OUTPUT))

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

    def connect_autodriller(self, string: str, autodriller: str) -> None:
        """The standard string ↔ autodriller wiring (DrillString with axial.enabled 1, axial.top_mode 0):
        hook.load, topdrive.torque, bit.depth, bit.weight → measured.*, hoist.velocity → hoist.velocity."""
        from ..autodriller import OUTPUT, STRING_OUTPUTS
        for measured, source in STRING_OUTPUTS.items():
            self.connect(f"{string}.{source}", f"{autodriller}.{measured}")
        self.connect(f"{autodriller}.{OUTPUT}", f"{string}.{OUTPUT}")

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

        report: Callable[[float], object] = (lambda f: True)
        bar = None
        if progress is True:
            from ..progress import ProgressBar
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
        needed: Dict[str, Set[str]] = {}
        for c in comps:
            for sc, sv, _ in by_dest[c.name]:
                needed.setdefault(sc, set()).add(sv)
        out = {}
        for sc, wanted in needed.items():
            vs = sorted(wanted)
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
