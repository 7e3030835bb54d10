"""Synthetic rig records: a simulated run sampled the way a rig would record it.

For testing replay, calibration and estimation against a known truth: :func:`rig_record` takes a
:class:`drillstring.Result` (finely sampled) and returns a :class:`RigData` with the defects of real
surface and downhole data, each of them a field of :class:`Recording`:

* surface channels at ``surface_rate`` (5 Hz) with uniform time-stamp jitter (± ``jitter``) and a
  logging ``delay`` (the value stamped t is the truth at t − delay), each channel on its own stamps;
* relative Gaussian ``torque_noise`` (1 %) on torques, speeds quantised to ``speed_step`` (0.5 RPM);
* a ``gap`` (start, end) without any surface sample;
* downhole memory channels at ``downhole_rate`` (1 Hz) on their own clock (offset ``downhole_offset``).

Values are SI; the CSV written by :meth:`RigData.to_csv` or :func:`write_rig_csv` carries units.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Dict, Optional, Tuple, Union

import numpy as np

from ..metrics import rad_per_s
from .rigdata import Channel, RigData
from .units import to_si


@dataclass(frozen=True)
class Recording:
    """How a rig records a run (see the module docstring); defaults are those of docs/estimation.md."""

    surface: Tuple[str, ...] = ("topdrive.speed", "topdrive.torque", "hook.load")
    downhole: Tuple[str, ...] = ("bit.speed",)
    surface_rate: float = 5.0  # Hz
    jitter: float = 0.02  # s, uniform ± around the nominal stamp
    delay: float = 0.2  # s
    torque_noise: float = 0.01  # relative standard deviation
    speed_step: float = rad_per_s(0.5)  # rad/s, quantisation of speeds
    gap: Optional[Tuple[float, float]] = None  # s, no surface samples inside
    downhole_rate: float = 1.0  # Hz
    downhole_offset: float = 0.37  # s, the memory tool's clock against the surface clock
    hook_noise: float = 0.002  # relative standard deviation of the hook load


def _quantise(x: np.ndarray, step: float) -> np.ndarray:
    return np.round(x / step) * step if step > 0 else x


def rig_record(result, recording: Recording = Recording(), seed: int = 0, source: str = "synthetic") -> RigData:
    """The run ``result`` as a rig would have recorded it (module docstring); ``seed`` fixes the noise."""
    rng = np.random.default_rng(seed)
    t_run = np.asarray(result.time)
    t_end = float(t_run[-1])
    channels = []
    for name in recording.surface:
        n = int(np.floor(t_end * recording.surface_rate))
        stamps = np.arange(n + 1) / recording.surface_rate + rng.uniform(-recording.jitter, recording.jitter, n + 1)
        stamps = stamps[(stamps >= recording.delay) & (stamps <= t_end)]
        if recording.gap is not None:
            a, b = recording.gap
            stamps = stamps[(stamps < a) | (stamps > b)]
        stamps = np.sort(stamps)
        values = np.interp(stamps - recording.delay, t_run, result[name])
        values = _degrade(name, values, recording, rng)
        channels.append(Channel(name, stamps, values, unit=result.units[name], source=f"{source}:{name}"))
    for name in recording.downhole:
        n = int(np.floor((t_end - recording.downhole_offset) * recording.downhole_rate))
        stamps = recording.downhole_offset + np.arange(n + 1) / recording.downhole_rate
        values = _degrade(name, np.interp(stamps, t_run, result[name]), recording, rng)
        channels.append(Channel(name, stamps, values, unit=result.units[name], source=f"{source}:{name}"))
    return RigData(channels, source=source)


def _degrade(name: str, values: np.ndarray, rec: Recording, rng) -> np.ndarray:
    if name.endswith(".torque"):
        return values * (1.0 + rec.torque_noise * rng.standard_normal(values.size))
    if name.endswith(".speed"):
        return _quantise(values, rec.speed_step)
    if name == "hook.load":
        return values * (1.0 + rec.hook_noise * rng.standard_normal(values.size))
    return values


def write_rig_csv(data: RigData, path: Union[str, Path], columns: Dict[str, Tuple[str, str]],
                  digits: int = 6) -> Path:
    """Write ``data`` as a rig would: ``columns`` maps each channel to ``(mnemonic, unit)``, e.g.
    ``{"topdrive.torque": ("STOR", "kN.m")}``; one row per distinct stamp, empty cells where a channel
    has no sample. The index column is ``TIME [s]``."""
    path = Path(path)
    names = [n for n in columns]
    stamps = np.unique(np.concatenate([data[n].time for n in names]))
    cols = []
    for n in names:
        mnemonic, unit = columns[n]
        # SI -> the rig's unit: the inverse of reading, through the same pint conversion
        per_unit = to_si(np.ones(1), unit, data[n].unit)[0][0]
        col = np.full(stamps.size, "", dtype=object)
        col[np.searchsorted(stamps, data[n].time)] = [f"{v / per_unit:.{digits}g}" for v in data[n].values]
        cols.append(col)
    with path.open("w", encoding="utf-8", newline="") as f:
        f.write(",".join(["TIME [s]"] + [f"{columns[n][0]} [{columns[n][1]}]" for n in names]) + "\n")
        for i, s in enumerate(stamps):
            f.write(",".join([f"{s:.3f}"] + [c[i] for c in cols]) + "\n")
    return path


__all__ = ["Recording", "rig_record", "write_rig_csv"]
