"""``Result``: the sampled time series of a run, addressed by the names of the variable table.

CSV convention (``Result.to_csv`` / ``Result.from_csv``, see :mod:`drillstring.timeseries`): one header
line ``time,<name>,<name>,...`` with the exact public variable names and no units; every value is in the
SI unit the variable table gives (``drillstring variables`` prints them, ``Result.units`` holds them),
``time`` in seconds. Plain names keep the columns addressable by the same names in every tool (pandas,
fmpy, spreadsheets), and one fixed unit system makes a unit row unnecessary.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np

from . import metrics
from .core_types import GridDict
from .metrics import Samples
from .table import UnknownNameError, variable
from .table import units as table_units
from .timeseries import CSV_FORMAT, TimeSeries

__all__ = ["CSV_FORMAT", "Profiles", "Result"]


@dataclass(frozen=True)
class Profiles:
    """Speed and torque along the string at chosen times.

    ``times`` [s] are the actual step times taken (the last step at or before each requested time);
    ``depth`` [m] the node depths from the top; ``speed`` [rad/s] and ``torque`` [N·m] are
    ``[len(times), len(depth)]`` arrays.
    """

    times: np.ndarray
    depth: np.ndarray
    speed: np.ndarray
    torque: np.ndarray


class Result(TimeSeries):
    """Time series of one run: ``res["bit.speed"]``, ``res.time``, ``res.names``, ``res.units`` ...

    Attributes: ``time`` [s]; ``names`` (the recorded variables: every input, then every output, in
    table order); ``units`` (name → unit); ``dt`` (the solver's internal time step, s); ``parameters``
    (every parameter value the run used, defaults included); ``grid`` (the core's grid description:
    cells per section, depths, ...); ``profiles`` (a :class:`Profiles` or ``None``); ``wall_time``
    (seconds the run took); ``sections`` and ``side_friction_profile`` (what the run was given, or None).
    A result read back from CSV has only the time series (``dt`` etc. None).
    """

    def __init__(self, time: Samples, data: Mapping[str, Samples], *, dt: Optional[float] = None,
                 parameters: Optional[Dict[str, float]] = None, grid: Optional[GridDict] = None,
                 profiles: Optional[Profiles] = None, wall_time: Optional[float] = None,
                 sections: Optional[List[Dict[str, Any]]] = None,
                 side_friction_profile: Optional[Dict[str, List[float]]] = None):
        for name in data:
            variable(name)  # a column that is not in the table is a bug upstream; fail loudly
        all_units = table_units()
        super().__init__(time, data, units={n: all_units[n] for n in data})
        self.dt = dt
        self.parameters = dict(parameters) if parameters is not None else {}
        self.grid = grid
        self.profiles = profiles
        self.wall_time = wall_time
        self.sections = sections
        self.side_friction_profile = side_friction_profile

    def _missing(self, name: object) -> Exception:
        try:
            variable(name)  # type: ignore[arg-type]  # a name not in the table at all: suggestions
        except UnknownNameError as e:
            return e
        return UnknownNameError(f"{name!r} was not recorded in this result")

    @property
    def cells(self) -> Optional[int]:
        """Number of grid cells (segments) of the string, if known."""
        return int(self.grid["segments"]) if self.grid else None

    def __repr__(self) -> str:
        span = f"{self.time[0]:g}..{self.time[-1]:g} s" if self.samples else "empty"
        dt = f", dt={self.dt:.4g} s" if self.dt else ""
        return f"<Result {self.samples} samples, {span}, {len(self.names)} variables{dt}>"

    # --- import ---------------------------------------------------------------------------------
    @classmethod
    def from_csv(cls, path: Union[str, Path]) -> Result:
        """Read a CSV written by :meth:`to_csv` (columns other than table names are an error)."""
        path = Path(path)
        with path.open(newline="") as f:
            header = next(csv.reader(f), None)
        if not header or header[0] != "time":
            raise ValueError(f"{path}: first column must be 'time' (got {header[:1] if header else 'no header'})")
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        if data.shape[0] and data.shape[1] != len(header):
            raise ValueError(f"{path}: {data.shape[1]} columns of data but {len(header)} names in the header")
        columns = data.T if data.shape[0] else np.empty((len(header), 0))
        return cls(columns[0], {name: columns[i] for i, name in enumerate(header) if i > 0})

    # --- metrics --------------------------------------------------------------------------------
    def summary(self, window: Optional[Tuple[float, float]] = None) -> Dict[str, Any]:
        """Stick-slip metrics over ``window = (start, end)`` [s] (``None``: the whole record).

        Keys: ``window``, ``samples``, ``stick_slip_severity`` ((max − min)/(2·mean) of bit speed),
        ``bit_stuck_fraction`` (samples with |ω_bit| ≤ 1e-3 rad/s), bit and top speed mean/min/max in
        rad/s and RPM, surface (``topdrive.torque``) and bit torque mean/min/max [N·m], the mean
        fraction of stuck string nodes, and ``dt``, ``cells``, ``wall_time`` when known. Values are
        plain floats (JSON-ready); ``None`` where undefined (severity of a bit that does not turn
        forward on average).
        """
        if not self.samples:
            raise ValueError("summary: the result has no samples")
        mask = metrics.window_mask(self.time, window)
        t = self.time[mask]
        out: Dict[str, Any] = {"window": [float(t[0]), float(t[-1])], "samples": int(mask.sum())}
        if "bit.speed" in self._data:
            w = self._data["bit.speed"][mask]
            out["stick_slip_severity"] = metrics.stick_slip_severity(w)
            out["bit_stuck_fraction"] = metrics.stuck_fraction(w)
        for name, key in (("bit.speed", "bit_speed"), ("topdrive.speed", "topdrive_speed")):
            if name in self._data:
                x = self._data[name][mask]
                for stat, fn in (("mean", np.mean), ("min", np.min), ("max", np.max)):
                    out[f"{key}_{stat}"] = float(fn(x))
                    out[f"{key}_{stat}_rpm"] = metrics.rpm(float(fn(x)))
        for name, key in (("topdrive.torque", "surface_torque"), ("bit.torque", "bit_torque")):
            if name in self._data:
                x = self._data[name][mask]
                for stat, fn in (("mean", np.mean), ("min", np.min), ("max", np.max)):
                    out[f"{key}_{stat}"] = float(fn(x))
        if "string.stuck_fraction" in self._data:
            out["string_stuck_fraction_mean"] = float(np.mean(self._data["string.stuck_fraction"][mask]))
        if self.dt is not None:
            out["dt"] = float(self.dt)
        if self.cells is not None:
            out["cells"] = self.cells
        if self.wall_time is not None:
            out["wall_time"] = float(self.wall_time)
        return {k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in out.items()}
