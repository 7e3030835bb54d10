"""``Channel`` and ``RigData``: measured time series, each channel on its own time stamps, in SI.

A rig records surface channels at 1-10 Hz, often asynchronously, with gaps; downhole channels come
later from memory at other rates. So a :class:`RigData` never forces one time base on its channels:
each :class:`Channel` keeps its own stamps, and :meth:`RigData.resample` aligns them only when asked.
What was wrong with the stamps as read (NaN samples dropped, repeated stamps, stamps out of order,
gaps) is kept in :attr:`RigData.issues` rather than silently repaired.

Resampling
----------
``method="zoh"`` holds the last sample (what a rig historian does), ``"linear"`` interpolates between
samples. When the new interval ``dt`` is longer than a channel's own median interval, the channel is
first averaged over each output interval ``[t - dt/2, t + dt/2]`` (exactly, as the integral of its
hold or linear interpolant): a boxcar anti-alias filter that removes what a plain pick of every n-th
sample would fold into the slow band. Points that fall in a gap of a channel (more than ``gap_factor``
times its median interval without a sample) or outside its first and last stamps are NaN unless
``fill=True``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Dict, Iterable, Iterator, List, Optional, Sequence, Tuple, Union

import numpy as np
from numpy.typing import ArrayLike

METHODS = ("zoh", "linear")
DEFAULT_GAP_FACTOR = 3.0  # a pause longer than 3 median intervals is a gap, not jitter


@dataclass(frozen=True)
class Channel:
    """One measured signal: ``time`` [s] (strictly increasing) and ``values`` in ``unit`` (SI).

    ``source`` says where it came from (file and column), ``source_unit`` the unit it was written in.
    """

    name: str
    time: np.ndarray
    values: np.ndarray
    unit: str = "1"
    source: str = ""
    source_unit: str = ""

    def __post_init__(self):
        t = np.asarray(self.time, dtype=float)
        v = np.asarray(self.values, dtype=float)
        if t.ndim != 1 or v.shape != t.shape:
            raise ValueError(f"{self.name}: time and values must be 1-D of the same length")
        if t.size and (not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0.0)):
            raise ValueError(f"{self.name}: time stamps must be finite and strictly increasing "
                             "(use channel_from_samples to sort and report raw stamps)")
        object.__setattr__(self, "time", t)
        object.__setattr__(self, "values", v)

    @property
    def samples(self) -> int:
        return int(self.time.size)

    @property
    def span(self) -> Tuple[float, float]:
        if not self.samples:
            raise ValueError(f"{self.name}: has no samples")
        return float(self.time[0]), float(self.time[-1])

    @property
    def median_interval(self) -> float:
        """The median time between samples [s] (NaN for fewer than two samples)."""
        return float(np.median(np.diff(self.time))) if self.samples > 1 else float("nan")

    def gaps(self, factor: float = DEFAULT_GAP_FACTOR) -> List[Tuple[float, float]]:
        """The pauses longer than ``factor`` median intervals, as ``(last stamp before, first after)``."""
        if self.samples < 3:
            return []
        d = np.diff(self.time)
        idx = np.nonzero(d > factor * np.median(d))[0]
        return [(float(self.time[i]), float(self.time[i + 1])) for i in idx]

    def window(self, start: float, end: float) -> Channel:
        """The samples with ``start <= t <= end``."""
        m = (self.time >= start) & (self.time <= end)
        return replace(self, time=self.time[m], values=self.values[m])

    def shifted(self, delay: float) -> Channel:
        """The channel with every stamp moved by ``-delay`` (undo a known transmission delay)."""
        return replace(self, time=self.time - float(delay))

    def at(self, t: ArrayLike, method: str = "linear") -> np.ndarray:
        """Values interpolated at ``t`` (hold or linear; constant beyond the ends, no filter)."""
        t = np.asarray(t, dtype=float)
        _check_method(method)
        if not self.samples:
            raise ValueError(f"{self.name}: has no samples")
        if method == "linear":
            return np.interp(t, self.time, self.values)
        i = np.clip(np.searchsorted(self.time, t, side="right") - 1, 0, self.samples - 1)
        return self.values[i]


def channel_from_samples(name: str, time: ArrayLike, values: ArrayLike, *, unit: str = "1",
                         source: str = "", source_unit: str = "") -> Tuple[Channel, List[str]]:
    """A :class:`Channel` from raw samples, and what had to be repaired in words.

    NaN values are dropped, stamps out of order are sorted (stable) and of repeated stamps the last
    sample is kept; each repair is reported, as are gaps.
    """
    t = np.asarray(time, dtype=float)
    v = np.asarray(values, dtype=float)
    issues: List[str] = []
    where = source or name
    bad_t = ~np.isfinite(t)
    if bad_t.any():
        issues.append(f"{where}: {int(bad_t.sum())} samples without a valid time stamp dropped")
    nan = ~np.isfinite(v) & ~bad_t
    if nan.any():
        issues.append(f"{where}: {int(nan.sum())} NaN samples dropped")
    keep = np.isfinite(t) & np.isfinite(v)
    t, v = t[keep], v[keep]
    if t.size > 1 and np.any(np.diff(t) < 0.0):
        n = int(np.sum(np.diff(t) < 0.0))
        issues.append(f"{where}: {n} time stamps out of order (sorted)")
        order = np.argsort(t, kind="stable")
        t, v = t[order], v[order]
    if t.size > 1 and np.any(np.diff(t) == 0.0):
        last = np.append(np.diff(t) != 0.0, True)
        issues.append(f"{where}: {int(np.sum(~last))} repeated time stamps (the last sample of each kept)")
        t, v = t[last], v[last]
    ch = Channel(name, t, v, unit=unit, source=source, source_unit=source_unit)
    for a, b in ch.gaps():
        issues.append(f"{where}: gap of {b - a:.3g} s between t = {a:.6g} s and {b:.6g} s")
    return ch, issues


class RigData:
    """Channels by name (variable-table names where a column map gave them), each on its own stamps.

    ``data["topdrive.torque"]`` is a :class:`Channel`; ``data.names``, ``data.issues`` (what loading
    found wrong), ``data.source`` (the file), ``data.index`` (``"time"`` or, for depth-indexed logs,
    ``"depth"``: then every channel's ``time`` holds depth in metres).
    """

    def __init__(self, channels: Iterable[Channel], *, source: str = "", issues: Sequence[str] = (),
                 index: str = "time"):
        self._channels: Dict[str, Channel] = {}
        for ch in channels:
            if ch.name in self._channels:
                raise ValueError(f"{source or 'data'}: two channels are named {ch.name!r}")
            self._channels[ch.name] = ch
        self.source = str(source)
        self.issues: List[str] = list(issues)
        if index not in ("time", "depth"):
            raise ValueError(f"index: must be 'time' or 'depth', got {index!r}")
        self.index = index

    # --- access ------------------------------------------------------------------------------------
    def __getitem__(self, name: str) -> Channel:
        try:
            return self._channels[name]
        except KeyError:
            channels = ", ".join(self.names)
            raise KeyError(f"{self.source or 'data'}: no channel {name!r} (channels: {channels})") from None

    def __contains__(self, name: object) -> bool:
        return name in self._channels

    def __iter__(self) -> Iterator[str]:
        return iter(self._channels)

    def __len__(self) -> int:
        return len(self._channels)

    @property
    def names(self) -> List[str]:
        return list(self._channels)

    @property
    def units(self) -> Dict[str, str]:
        return {n: c.unit for n, c in self._channels.items()}

    @property
    def span(self) -> Tuple[float, float]:
        """The first and last stamp over all channels."""
        spans = [c.span for c in self._channels.values() if c.samples]
        if not spans:
            raise ValueError(f"{self.source or 'data'}: no samples")
        return min(s[0] for s in spans), max(s[1] for s in spans)

    def __repr__(self) -> str:
        parts = ", ".join(f"{n} ({c.samples} samples)" for n, c in self._channels.items())
        return f"<RigData {self.source or ''} {parts}>"

    # --- derived data ------------------------------------------------------------------------------
    def select(self, names: Sequence[str]) -> RigData:
        return RigData([self[n] for n in names], source=self.source, issues=self.issues, index=self.index)

    def window(self, start: float, end: float) -> RigData:
        """Every channel cut to ``start <= t <= end``."""
        return RigData([c.window(start, end) for c in self._channels.values()], source=self.source,
                       issues=self.issues, index=self.index)

    def shifted(self, delays: Dict[str, float]) -> RigData:
        """Channels named in ``delays`` moved earlier by their delay [s] (known transmission lags)."""
        for n in delays:
            self[n]  # unknown names are errors
        return RigData([c.shifted(delays.get(n, 0.0)) for n, c in self._channels.items()], source=self.source,
                       issues=self.issues, index=self.index)

    def with_channel(self, channel: Channel) -> RigData:
        chans = dict(self._channels)
        chans[channel.name] = channel
        return RigData(chans.values(), source=self.source, issues=self.issues, index=self.index)

    def resample(self, dt: float, method: str = "zoh", *, names: Optional[Sequence[str]] = None,
                 start: Optional[float] = None, end: Optional[float] = None, anti_alias: bool = True,
                 fill: bool = False, gap_factor: float = DEFAULT_GAP_FACTOR) -> Resampled:
        """All (or ``names``) channels on one time base ``start, start + dt, ...`` (module docstring)."""
        _check_method(method)
        if not (isinstance(dt, (int, float)) and np.isfinite(dt) and dt > 0):
            raise ValueError(f"dt: must be a finite number > 0, got {dt!r}")
        names = list(self.names if names is None else names)
        chans = [self[n] for n in names]
        lo, hi = self.select(names).span
        start = lo if start is None else float(start)
        end = hi if end is None else float(end)
        if not end >= start:
            raise ValueError(f"resample: end {end:g} is before start {start:g}")
        t = start + dt * np.arange(int(np.floor((end - start) / dt + 1e-9)) + 1)
        values = {c.name: _resample_channel(c, t, dt, method, anti_alias, fill, gap_factor) for c in chans}
        return Resampled(t, values, {c.name: c.unit for c in chans}, method=method, dt=float(dt))

    def to_csv(self, path: Union[str, Path], fmt: str = "%.10g") -> Path:
        """Write the channels as one CSV ``time [s],<name> [unit],...``: one row per distinct stamp,
        an empty cell where a channel has no sample (what :func:`drillstring.data.load_csv` reads)."""
        path = Path(path)
        stamps = np.unique(np.concatenate([c.time for c in self._channels.values()])) if len(self) else np.empty(0)
        cols = []
        for c in self._channels.values():
            col = np.full(stamps.size, "", dtype=object)
            pos = np.searchsorted(stamps, c.time)
            col[pos] = [fmt % v for v in c.values]
            cols.append(col)
        head = ",".join([f"{self.index} [{'s' if self.index == 'time' else 'm'}]"] +
                        [f"{n} [{c.unit}]" for n, c in self._channels.items()])
        with path.open("w", encoding="utf-8", newline="") as f:
            f.write(head + "\n")
            for i, s in enumerate(stamps):
                f.write(",".join([fmt % s] + [col[i] for col in cols]) + "\n")
        return path


@dataclass
class Resampled:
    """Channels on one time base: ``time`` [s] and ``values[name]`` (NaN in gaps unless filled)."""

    time: np.ndarray
    values: Dict[str, np.ndarray]
    units: Dict[str, str] = field(default_factory=dict)
    method: str = "zoh"
    dt: float = 0.0

    def __getitem__(self, name: str) -> np.ndarray:
        if name == "time":
            return self.time
        return self.values[name]

    @property
    def names(self) -> List[str]:
        return list(self.values)

    def table(self) -> np.ndarray:
        """``[samples, 1 + channels]``: time then every channel, in ``names`` order."""
        return np.column_stack([self.time] + [self.values[n] for n in self.names])


def _check_method(method: str) -> None:
    if method not in METHODS:
        raise ValueError(f"method: must be one of {', '.join(METHODS)}, got {method!r}")


def _resample_channel(c: Channel, t: np.ndarray, dt: float, method: str, anti_alias: bool, fill: bool,
                      gap_factor: float) -> np.ndarray:
    if c.samples == 0:
        return np.full(t.shape, np.nan)
    if c.samples == 1:
        out = np.full(t.shape, c.values[0])
    elif anti_alias and dt > c.median_interval * (1.0 + 1e-9):
        out = _window_mean(c, t, dt, method)
    else:
        out = c.at(t, method)
    if not fill:
        out = out.copy()
        out[(t < c.time[0] - 1e-12) | (t > c.time[-1] + 1e-12)] = np.nan
        for a, b in c.gaps(gap_factor):
            out[(t > a + 1e-12) & (t < b - 1e-12)] = np.nan
    return out


def _window_mean(c: Channel, t: np.ndarray, dt: float, method: str) -> np.ndarray:
    """Mean of the hold or linear interpolant over ``[t - dt/2, t + dt/2]`` (clipped to the record)."""
    tt, v = c.time, c.values
    seg = np.diff(tt)
    if method == "linear":
        area = 0.5 * (v[:-1] + v[1:]) * seg
    else:
        area = v[:-1] * seg
    cum = np.concatenate([[0.0], np.cumsum(area)])

    def integral(x):
        x = np.clip(x, tt[0], tt[-1])
        i = np.clip(np.searchsorted(tt, x, side="right") - 1, 0, tt.size - 2)
        h = x - tt[i]
        if method == "linear":
            slope = (v[i + 1] - v[i]) / seg[i]
            part = v[i] * h + 0.5 * slope * h * h
        else:
            part = v[i] * h
        return cum[i] + part

    a = np.clip(t - 0.5 * dt, tt[0], tt[-1])
    b = np.clip(t + 0.5 * dt, tt[0], tt[-1])
    width = b - a
    out = np.empty(t.shape)
    ok = width > 0.0
    out[ok] = (integral(b[ok]) - integral(a[ok])) / width[ok]
    out[~ok] = c.at(t[~ok], method)
    return out
