"""``Result``: the sampled time series of a run, addressed by the names of the variable table.

CSV convention (``Result.to_csv`` / ``Result.from_csv``): one header line ``time,<name>,<name>,...``
with the exact public variable names and no units; every value is in the SI unit the variable table
gives (``drillstring variables`` prints them, ``Result.units`` holds them), ``time`` in seconds. Plain
names keep the columns addressable by the same names in every tool (pandas, fmpy, spreadsheets), and
one fixed unit system makes a unit row unnecessary.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, Iterator, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import metrics
from .table import UnknownNameError, units as table_units, variable

CSV_FORMAT = "%.12g"  # 12 significant digits: far below any physical resolution, half the file size of 17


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


class Result:
    """Time series of one run: ``res["bit.speed"]``, ``res.time``, ``res.names``, ``res.units`` ...

    Attributes: ``time`` [s]; ``names`` (the recorded variables: every input, then every output, in
    table order); ``units`` (name → unit); ``dt`` (the solver's internal time step, s); ``parameters``
    (every parameter value the run used, defaults included); ``grid`` (the core's grid description:
    cells per section, depths, ...); ``profiles`` (a :class:`Profiles` or ``None``); ``wall_time``
    (seconds the run took); ``sections`` and ``side_friction_profile`` (what the run was given, or None).
    A result read back from CSV has only the time series (``dt`` etc. None).
    """

    def __init__(self, time: Sequence[float], data: Dict[str, Sequence[float]], *, dt: Optional[float] = None,
                 parameters: Optional[dict] = None, grid: Optional[dict] = None,
                 profiles: Optional[Profiles] = None, wall_time: Optional[float] = None,
                 sections: Optional[List[dict]] = None, side_friction_profile: Optional[dict] = None):
        self.time = np.asarray(time, dtype=float)
        self._data = {}
        for name, values in data.items():
            variable(name)  # a column that is not in the table is a bug upstream; fail loudly
            arr = np.asarray(values, dtype=float)
            if arr.shape != self.time.shape:
                raise ValueError(f"{name}: has {arr.shape[0] if arr.ndim else 0} samples, time has {self.time.size}")
            self._data[name] = arr
        self.names: List[str] = list(self._data)
        all_units = table_units()
        self.units: Dict[str, str] = {"time": "s", **{n: all_units[n] for n in self.names}}
        self.dt = dt
        self.parameters = dict(parameters) if parameters is not None else {}
        self.grid = grid
        self.profiles = profiles
        self.wall_time = wall_time
        self.sections = sections
        self.side_friction_profile = side_friction_profile

    # --- mapping-like access -------------------------------------------------------------------
    def __getitem__(self, name: str) -> np.ndarray:
        if name == "time":
            return self.time
        try:
            return self._data[name]
        except KeyError:
            variable(name)  # raises with suggestions if the name is not in the table at all
            raise UnknownNameError(f"{name!r} was not recorded in this result") from None

    def __contains__(self, name: object) -> bool:
        return name == "time" or name in self._data

    def __iter__(self) -> Iterator[str]:
        return iter(self.names)

    def keys(self) -> List[str]:
        return list(self.names)

    @property
    def samples(self) -> int:
        return int(self.time.size)

    @property
    def cells(self) -> Optional[int]:
        """Number of grid cells (segments) of the string, if known."""
        return int(self.grid["segments"]) if self.grid else None

    def __repr__(self) -> str:
        span = f"{self.time[0]:g}..{self.time[-1]:g} s" if self.samples else "empty"
        dt = f", dt={self.dt:.4g} s" if self.dt else ""
        return f"<Result {self.samples} samples, {span}, {len(self.names)} variables{dt}>"

    # --- export ---------------------------------------------------------------------------------
    def to_csv(self, path: Union[str, Path]) -> Path:
        """Write ``time`` and every recorded variable (see the module docstring for the convention)."""
        path = Path(path)
        table = np.column_stack([self.time] + [self._data[n] for n in self.names]) if self.samples else (
            np.empty((0, 1 + len(self.names))))
        np.savetxt(path, table, fmt=CSV_FORMAT, delimiter=",", header=",".join(["time"] + self.names),
                   comments="")
        return path

    @classmethod
    def from_csv(cls, path: Union[str, Path]) -> "Result":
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

    def to_dataframe(self):
        """The time series as a ``pandas.DataFrame`` indexed by time (pandas is optional)."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("to_dataframe needs pandas, which drillstring does not depend on: "
                              "pip install pandas (or use to_csv / the numpy arrays)") from None
        df = pd.DataFrame({n: self._data[n] for n in self.names}, index=pd.Index(self.time, name="time"))
        df.attrs["units"] = dict(self.units)
        return df

    # --- metrics --------------------------------------------------------------------------------
    def summary(self, window: Optional[Tuple[float, float]] = None) -> Dict[str, object]:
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
        out: Dict[str, object] = {"window": [float(t[0]), float(t[-1])], "samples": int(mask.sum())}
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
