"""Sweep files: a base case and the axes of the grid over it (:class:`Sweep`, :func:`load_sweep`).

A sweep is a base case (a case file, docs/cases.md) and a grid over any number of axes, each a
parameter or a constant input of the variable table; every point of the grid is one run of the base case
with the axes' values. Errors are ``ValueError`` naming the file and the key.

Sweep file (TOML)::

    [sweep]
    name = "saldivar_mondie_wob_speed"
    base = "saldivar_mondie.toml"        # case file, relative to this file
    metrics = ["stick_slip_severity", "bit_stuck_fraction"]
    start = "case"                       # or "perturbed_steady_state" (linearisation point + kick)
    perturbation = 0.05                  # rad/s, bit-speed kick for start = "perturbed_steady_state"
    t_end = 60.0                         # optional: overrides the case's run length
    analysis_window = [30.0, 60.0]       # optional: overrides the case's window
    linear_boundary = "velocity_weakening"   # or "none"
    plot_metric = "stick_slip_severity"

    [sweep.set]                          # optional constant overrides of the base case
    "solver.cell_length" = 10.0

    [[sweep.axes]]
    name = "bit.weight_on_bit"
    values = [30000.0, 60000.0, 90000.0] # or: start, stop, num (inclusive linspace)

    [[sweep.axes]]
    name = "topdrive.speed_command"
    start = 6.0
    stop = 20.0
    num = 8
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Tuple, Union, cast

import numpy as np

from ..case import Case, load_case
from ..table import INPUT, PARAMETER, variable
from ..tomlfile import check_keys, read_toml
from .point import METRICS

__all__ = ["AXIS_KEYS", "Axis", "LINEAR", "STARTS", "SWEEP_KEYS", "Sweep", "load_sweep", "sweep_from_dict"]

SWEEP_KEYS = ("name", "base", "metrics", "start", "perturbation", "t_end", "analysis_window", "linear_boundary",
              "plot_metric", "set", "axes", "description")
AXIS_KEYS = ("name", "values", "start", "stop", "num")
STARTS = ("case", "perturbed_steady_state")
LINEAR = ("none", "velocity_weakening")


@dataclass
class Axis:
    """One axis of the grid: a parameter or constant input and its values (SI)."""

    name: str
    values: List[float]


@dataclass
class Sweep:
    """A base case and the grid of its axes; every point is one run of the base case with the axes' values."""

    name: str
    base: Case
    axes: List[Axis]
    metrics: List[str] = field(default_factory=lambda: ["stick_slip_severity", "bit_stuck_fraction"])
    start: str = "case"
    perturbation: float = 0.05
    linear_boundary: str = "none"
    plot_metric: Optional[str] = None
    description: str = ""

    def __post_init__(self):
        if not self.axes:
            raise ValueError("sweep.axes: at least one axis is needed")
        seen = set()
        for a in self.axes:
            v = variable(a.name)  # UnknownNameError names it
            if v.causality not in (PARAMETER, INPUT):
                raise ValueError(f"sweep.axes: {a.name!r} is an {v.causality}; an axis must be a parameter or an input")
            if a.name in seen:
                raise ValueError(f"sweep.axes: {a.name!r} appears twice")
            seen.add(a.name)
            if not a.values:
                raise ValueError(f"sweep.axes[{a.name}].values: must not be empty")
        for mname in self.metrics:
            if mname not in METRICS:
                raise ValueError(f"sweep.metrics: unknown metric {mname!r} (known: {', '.join(METRICS)})")
        if not self.metrics:
            raise ValueError("sweep.metrics: at least one metric is needed")
        if self.start not in STARTS:
            raise ValueError(f"sweep.start: must be one of {', '.join(STARTS)}, got {self.start!r}")
        if "growth_rate" in self.metrics and self.start != "perturbed_steady_state":
            raise ValueError("sweep.metrics: 'growth_rate' needs start = \"perturbed_steady_state\"")
        if self.linear_boundary not in LINEAR:
            raise ValueError(f"sweep.linear_boundary: must be one of {', '.join(LINEAR)}, got {self.linear_boundary!r}")
        if not (math.isfinite(self.perturbation) and self.perturbation != 0.0):
            raise ValueError(f"sweep.perturbation: must be finite and non-zero [rad/s], got {self.perturbation!r}")
        if self.plot_metric is None:
            self.plot_metric = self.metrics[0]
        elif self.plot_metric not in self.metrics:
            raise ValueError(f"sweep.plot_metric: {self.plot_metric!r} is not among sweep.metrics")

    @property
    def shape(self) -> Tuple[int, ...]:
        return tuple(len(a.values) for a in self.axes)

    def points(self) -> List[Tuple[int, ...]]:
        return [tuple(int(i) for i in idx) for idx in np.ndindex(*self.shape)]

    def overrides(self, index: Tuple[int, ...]) -> Dict[str, float]:
        return {a.name: float(a.values[i]) for a, i in zip(self.axes, index)}

    def fingerprint(self) -> str:
        """Hash of everything that decides the numbers (base case, axes, metrics, start)."""
        doc = {"base": self.base.to_toml(), "axes": [[a.name, list(map(float, a.values))] for a in self.axes],
               "metrics": list(self.metrics), "start": self.start, "perturbation": self.perturbation}
        return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()[:16]


def _axis(d: object, where: str) -> Axis:
    if not isinstance(d, dict):
        raise ValueError(f"{where}: must be a table with name and values (or start, stop, num)")
    check_keys(d, AXIS_KEYS, f"{where}.")
    if "name" not in d or not isinstance(d["name"], str):
        raise ValueError(f"{where}.name: missing (a parameter or input name)")
    if "values" in d:
        if any(k in d for k in ("start", "stop", "num")):
            raise ValueError(f"{where}: give either values or start/stop/num, not both")
        vals = d["values"]
        if not isinstance(vals, list) or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in vals):
            raise ValueError(f"{where}.values: must be an array of numbers")
        vals = [float(x) for x in vals]
    else:
        for k in ("start", "stop", "num"):
            if k not in d:
                raise ValueError(f"{where}.{k}: missing (or give values)")
        num = d["num"]
        if not isinstance(num, int) or isinstance(num, bool) or num < 1:
            raise ValueError(f"{where}.num: must be an integer >= 1, got {num!r}")
        vals = [float(x) for x in np.linspace(float(d["start"]), float(d["stop"]), num)]
    if not all(math.isfinite(x) for x in vals):
        raise ValueError(f"{where}.values: must be finite")
    return Axis(d["name"], vals)


def sweep_from_dict(doc: Mapping[str, Any], base_dir: Path = Path(".")) -> Sweep:
    """The :class:`Sweep` of a parsed sweep file (``base_dir``: where a relative ``sweep.base`` is)."""
    if "sweep" not in doc or not isinstance(doc["sweep"], dict):
        raise ValueError("missing [sweep] table")
    check_keys(doc, ("sweep",), "", "table")  # a sweep file has only [sweep]; the case is sweep.base
    sw = check_keys(doc["sweep"], SWEEP_KEYS, "sweep.")
    for k in ("name", "base", "axes"):
        if k not in sw:
            raise ValueError(f"sweep.{k}: missing")
    base = sw["base"]
    if isinstance(base, str):
        path = Path(base)
        case = load_case(path if path.is_absolute() else base_dir / path)
    elif isinstance(base, Case):
        case = base
    else:
        raise ValueError("sweep.base: must be the path of a case file")
    if "t_end" in sw:
        t_end = float(sw["t_end"])
        window = case.window(t_end) if "analysis_window" not in sw else None
        case = dataclasses.replace(case, t_end=t_end, analysis_window=window)
    if "analysis_window" in sw:
        window = cast(Tuple[float, float], tuple(float(x) for x in sw["analysis_window"]))  # validate() checks it
        case = dataclasses.replace(case, analysis_window=window)
    if "set" in sw:
        if not isinstance(sw["set"], dict):
            raise ValueError("sweep.set: must be a table NAME = VALUE")
        case = case.with_overrides(sw["set"])
    case = case.validate()
    axes_doc = sw["axes"]
    if not isinstance(axes_doc, list):
        raise ValueError("sweep.axes: must be an array of tables [[sweep.axes]]")
    axes = [_axis(a, f"sweep.axes[{i}]") for i, a in enumerate(axes_doc)]
    kw = {k: sw[k] for k in ("metrics", "start", "perturbation", "linear_boundary", "plot_metric", "description")
          if k in sw}
    if "perturbation" in kw:
        kw["perturbation"] = float(kw["perturbation"])
    return Sweep(name=str(sw["name"]), base=case, axes=axes, **kw)


def load_sweep(path: Union[str, Path]) -> Sweep:
    """Read a sweep file; errors are ``ValueError`` naming the file and the key."""
    path = Path(path)
    doc = read_toml(path, "sweep file")
    try:
        return sweep_from_dict(doc, path.parent)
    except ValueError as e:
        msg = str(e)
        raise ValueError(msg if msg.startswith(str(path.parent)) else f"{path}: {msg}") from None
