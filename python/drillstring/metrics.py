"""Stick-slip metrics and unit conversions.

Everything inside the package is SI (rad/s, N·m); RPM appears only at the edges (plots, printed
summaries), through :func:`rpm` and :func:`rad_per_s`.

Definitions
-----------
stick-slip severity
    ``(max(ω) − min(ω)) / (2·mean(ω))`` of the bit speed over an analysis window: the half
    peak-to-peak amplitude relative to the mean. This is the usual field definition (downhole tools
    report it from min/max/mean RPM over a window). 0 means steady rotation; about 1 means the bit
    just touches zero once per cycle; above 1 it spends part of each cycle stuck while the peaks grow.
stuck fraction
    The fraction of samples in which ``|ω| <= threshold``. The core's stick is exact (a stuck bit has
    ω = 0), so the threshold only has to absorb the samples that are linearly interpolated across a
    stick or break-away step.
"""

from __future__ import annotations

import math
from typing import Optional, Sequence, Tuple, Union

import numpy as np

Samples = Union[Sequence[float], np.ndarray]  # a time series: a list or a numpy array

RPM_PER_RAD_PER_S = 60.0 / (2.0 * math.pi)

# 0.01 RPM: far below any physical creep, far above round-off of an exact zero.
DEFAULT_STUCK_THRESHOLD = 1e-3  # rad/s


def _scale(x, factor: float):
    # Scalars stay Python floats (for printing and JSON); anything array-like becomes an ndarray.
    if np.ndim(x) == 0:
        return float(x) * factor
    return np.asarray(x, dtype=float) * factor


def rpm(rad_per_s_value):
    """Angular speed in RPM from rad/s (scalar → float, array-like → ndarray)."""
    return _scale(rad_per_s_value, RPM_PER_RAD_PER_S)


def rad_per_s(rpm_value):
    """Angular speed in rad/s from RPM (scalar → float, array-like → ndarray)."""
    return _scale(rpm_value, 1.0 / RPM_PER_RAD_PER_S)


def _series(x, name: str) -> np.ndarray:
    a = np.asarray(x, dtype=float).ravel()
    if a.size == 0:
        raise ValueError(f"{name}: needs at least one sample")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: contains NaN or infinite values")
    return a


def stick_slip_severity(bit_speed: Samples) -> float:
    """``(max − min) / (2·mean)`` of the bit speed (any consistent unit; the ratio has none).

    Returns NaN when the mean speed is not positive (a string that does not turn forward on average
    has no meaningful severity).
    """
    w = _series(bit_speed, "bit_speed")
    mean = float(np.mean(w))
    if not mean > 0.0:
        return math.nan
    return float((np.max(w) - np.min(w)) / (2.0 * mean))


def stuck_fraction(bit_speed: Samples, threshold: float = DEFAULT_STUCK_THRESHOLD) -> float:
    """Fraction of samples with ``|bit_speed| <= threshold`` (rad/s)."""
    if not (threshold >= 0.0 and math.isfinite(threshold)):
        raise ValueError(f"threshold: must be finite and >= 0, got {threshold!r}")
    w = _series(bit_speed, "bit_speed")
    return float(np.mean(np.abs(w) <= threshold))


def window_mask(time: Samples, window: Optional[Tuple[float, float]]) -> np.ndarray:
    """Boolean mask of the samples with ``start <= t <= end``; ``None`` selects everything.

    An empty selection is an error rather than a silent NaN, since it always means a wrong window.
    """
    t = np.asarray(time, dtype=float)
    if window is None:
        return np.ones(t.shape, dtype=bool)
    try:
        start, end = (float(w) for w in window)
    except (TypeError, ValueError):
        raise ValueError(f"window: must be a pair (start, end) in seconds, got {window!r}") from None
    if not start <= end:
        raise ValueError(f"window: start must be <= end, got {window!r}")
    mask = (t >= start - 1e-12) & (t <= end + 1e-12)
    if not mask.any():
        span = f"[{t[0]:g}, {t[-1]:g}] s" if t.size else "empty"
        raise ValueError(f"window: [{start:g}, {end:g}] s contains no samples (the record spans {span})")
    return mask
