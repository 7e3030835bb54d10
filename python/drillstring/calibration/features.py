"""Features of a record that stay well posed when the dynamics is chaotic.

Stick-slip is sensitive to the smallest change of parameters or initial state: two runs that differ in
the tenth digit are out of phase after a few cycles, so a point-by-point misfit of a long record is a
rough, multi-modal function of the parameters. What does not depend on phase:

deterministic parts
    the start-up (the break-away peak of the surface torque when the string first turns) and steady
    rotation plateaus (mean torque at a constant top-drive speed: fixes the dynamic friction and the
    viscous damping, together over several speeds).
phase-free limit-cycle features
    over a stretch at constant drive speed: the mean torque and, where the oscillation is a limit
    cycle (an amplitude of at least ``LIMIT_CYCLE`` = 5 % of the mean over the whole stretch and over its
    second half, which keeps at least ``SUSTAINED`` = 85 % of the first half's, :func:`limit_cycle`; a
    smaller one, or one that fades, is taken for a transient, whose size depends on the history of the
    record more than on the parameters),
    the oscillation amplitude
    ``sqrt(2·(var − noise var))`` (the amplitude of a sinusoid of that variance, with the white
    measurement noise taken out), the period (the first maximum of the autocorrelation after its first
    zero), and, if a downhole speed channel is there, the stuck fraction (samples with ``|ω| < 0.1
    rad/s``).

stick-slip cycles
    a plateau whose smoothed torque swings over at least ``SLIP_RANGE`` (half) of its mean, with at
    least ``MIN_SLIPS`` slips, is a stick-slip segment. Each slip is a fall of the 1-s mean torque from
    above the upper to below the lower of two levels set at 70 % and 30 % of the measured segment's
    range (:func:`slip_levels`, :func:`slips`); its peak is the torque at which the string broke free,
    its trough the lowest torque before the next wind-up. Over the cycles: the **break-away torque**
    (the mean of the upper half of the peaks: the string wound up from rest until the static friction
    gives, the premature slips of an irregular cycle left out), the **slip trough** (the trough of the
    slip map, the straight line through the (peak, trough) pairs, at a reference peak: the slip from a
    given break-away is nearly deterministic while the peaks scatter from cycle to cycle) and the
    **cycle mean** (the mean torque over whole cycles). These are defined whenever the string sticks
    and slips, whatever the phase or the number of cycles (:func:`cycle_features`).

The measurement noise variance of a channel is estimated as ``var(diff(x))/2`` over the stretch,
which is right for white noise on a signal that is smooth at the sampling rate.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

STUCK_SPEED = 0.1  # rad/s: a downhole channel below ~1 RPM counts as stuck (noise and 1 Hz sampling)
MIN_PLATEAU = 8.0  # s: shorter stretches of constant speed hold no usable mean or cycle
SETTLE = 0.3  # fraction of a plateau left out at its start (transient after a speed change)
PEAK_SMOOTHING = 1.0  # s: running mean before taking a start-up peak (noise would bias a plain max)
START_SPEED = 0.05  # rad/s: the drive counts as started above this
BREAKAWAY_DROP = 0.03  # a start-up peak is a maximum the torque then falls below by 3 % of the start-up's largest
LIMIT_CYCLE = 0.05  # an oscillation of at least 5 % of the mean level is a limit cycle, below a fading transient
SUSTAINED = 0.85  # ... and one whose second half keeps less than 85 % of its first half's amplitude fades
SLIP_RANGE = 0.5  # a stick-slip segment: the 1-s mean torque spans at least half its mean (full sticks, not a ripple)
MIN_SLIPS = 3  # ... with at least this many slips
SLIP_LEVELS = (0.3, 0.7)  # a slip falls from above 70 % to below 30 % of the segment's range (2nd-98th percentile)
CYCLE_FEATURES = ("breakaway", "slip_trough", "cycle_mean")


@dataclass(frozen=True)
class Segment:
    """A stretch ``[start, end]`` [s] of the record; ``kind`` is ``"plateau"`` or ``"startup"``."""

    kind: str
    start: float
    end: float
    level: float = float("nan")  # the drive speed of a plateau [rad/s]

    @property
    def label(self) -> str:
        if self.kind == "plateau":
            return f"plateau {self.level * 30.0 / np.pi:.0f} rpm [{self.start:.0f}-{self.end:.0f} s]"
        return f"startup [{self.start:.0f}-{self.end:.0f} s]"


def find_segments(time: np.ndarray, speed: np.ndarray, window: Optional[Tuple[float, float]] = None, *,
                  min_duration: float = MIN_PLATEAU, tolerance: float = 0.03,
                  startup_duration: float = 30.0) -> List[Segment]:
    """Start-ups and constant-speed plateaus of a drive-speed signal (``time`` [s], ``speed`` [rad/s]).

    A plateau is a longest stretch of at least ``min_duration`` in which the 1-s mean speed stays
    within ``tolerance`` (relative, at least 0.1 rad/s) of the stretch's median; its first ``SETTLE``
    fraction is left out. A start-up is the first ``startup_duration`` seconds after the speed leaves
    rest. Only segments inside ``window`` are returned.
    """
    t = np.asarray(time, dtype=float)
    w = np.asarray(speed, dtype=float)
    ok = np.isfinite(t) & np.isfinite(w)
    t, w = t[ok], w[ok]
    if t.size < 4:
        return []
    lo, hi = (t[0], t[-1]) if window is None else (float(window[0]), float(window[1]))
    grid = np.arange(t[0], t[-1] + 1e-9, 0.5)
    smooth = np.array([np.mean(w[(t >= g - 0.5) & (t <= g + 0.5)]) if np.any((t >= g - 0.5) & (t <= g + 0.5))
                       else np.interp(g, t, w) for g in grid])
    out: List[Segment] = []
    # start-ups: the speed rises from rest
    resting = np.abs(smooth) <= START_SPEED
    starts = [grid[i - 1] for i in range(1, grid.size) if resting[i - 1] and not resting[i]]
    if not resting[0] and abs(w[0]) < 0.1 * np.max(np.abs(w)):
        starts.insert(0, t[0])  # the record begins while the string is being started from rest
    for a in starts:
        b = min(a + startup_duration, grid[-1])
        if a >= lo - 1e-9 and b <= hi + 1e-9:
            out.append(Segment("startup", float(max(a, lo)), float(b)))
    m = max(int(round(min_duration / 0.5)), 2)  # grid points of the shortest plateau
    i = 0
    while i + m <= grid.size:
        level = float(np.median(smooth[i:i + m]))
        tol = max(tolerance * abs(level), 0.1)
        if abs(level) <= START_SPEED or np.max(np.abs(smooth[i:i + m] - level)) > tol:
            i += 1
            continue
        j = i + m
        while j < grid.size and abs(smooth[j] - level) <= tol:
            j += 1
        a, b = grid[i], grid[j - 1]
        a = a + SETTLE * (b - a)
        a, b = max(a, lo), min(b, hi)
        if b - a >= 0.5 * min_duration * (1.0 - SETTLE):
            out.append(Segment("plateau", float(a), float(b), level))
        i = j
    return sorted(out, key=lambda s: s.start)


def noise_variance(x: np.ndarray) -> float:
    """White-noise variance of a sampled signal, ``var(diff(x))/2``."""
    x = np.asarray(x, dtype=float)
    return float(np.var(np.diff(x)) / 2.0) if x.size > 2 else 0.0


def amplitude(x: np.ndarray) -> float:
    """``sqrt(2·(var(x) − noise var))``: the oscillation amplitude with the white noise taken out."""
    x = np.asarray(x, dtype=float)
    return float(np.sqrt(2.0 * max(np.var(x) - noise_variance(x), 0.0)))


def limit_cycle(t: np.ndarray, x: np.ndarray) -> bool:
    """Whether the oscillation of a stretch is a limit cycle: an amplitude of at least ``LIMIT_CYCLE`` of
    the mean, over the whole stretch and still over its second half, which is not below ``SUSTAINED``
    of the first half's (a transient after a speed change fades)."""
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if x.size < 6:
        return False
    level = LIMIT_CYCLE * abs(float(np.mean(x)))
    half = t >= 0.5 * (t[0] + t[-1])
    early, late = x[~half], x[half]
    if early.size < 3 or late.size < 3:
        return False
    return bool(amplitude(x) >= level and amplitude(late) >= max(level, SUSTAINED * amplitude(early)))


def period(t: np.ndarray, x: np.ndarray, max_period: Optional[float] = None) -> float:
    """Dominant period [s]: the first autocorrelation maximum after its first zero (NaN if none).

    The signal is put on a uniform grid first (its median interval), so uneven stamps do not matter.
    """
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if t.size < 8:
        return float("nan")
    dt = float(np.median(np.diff(t)))
    g = np.arange(t[0], t[-1], dt)
    y = np.interp(g, t, x)
    y = y - np.mean(y)
    if not np.any(y):
        return float("nan")
    n = y.size
    f = np.fft.rfft(y, 2 * n)
    ac = np.fft.irfft(f * np.conj(f))[:n]
    ac = ac / ac[0]
    limit = n // 2 if max_period is None else min(n // 2, int(max_period / dt))
    neg = np.nonzero(ac[:limit] < 0.0)[0]
    if neg.size == 0:
        return float("nan")
    k0 = neg[0]
    k = k0 + int(np.argmax(ac[k0:limit])) if limit > k0 else k0
    if ac[k] <= 0.1:  # no repeating cycle
        return float("nan")
    if 0 < k < n - 1:  # parabolic refinement of the peak
        a, b, c = ac[k - 1], ac[k], ac[k + 1]
        den = a - 2 * b + c
        shift = 0.5 * (a - c) / den if den != 0 else 0.0
        return float((k + shift) * dt)
    return float(k * dt)


def running_mean(t: np.ndarray, x: np.ndarray, width: float) -> np.ndarray:
    """The mean of ``x`` over ``[t - width/2, t + width/2]`` at every stamp."""
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    c = np.concatenate([[0.0], np.cumsum(x)])
    a = np.searchsorted(t, t - 0.5 * width, side="left")
    b = np.searchsorted(t, t + 0.5 * width, side="right")
    return (c[b] - c[a]) / np.maximum(b - a, 1)


def breakaway_peak(t: np.ndarray, x: np.ndarray, drop: float = BREAKAWAY_DROP) -> float:
    """The break-away peak of a start-up: the first maximum of the smoothed torque after which it falls
    by ``drop`` of the largest smoothed torque of the start-up (relative to that, not to the maximum so
    far: a ripple early in the wind-up, a few percent of a small torque, is no break-away); the largest
    smoothed value if it never falls that much."""
    s = running_mean(t, x, PEAK_SMOOTHING)
    fall = drop * float(np.max(np.abs(s))) if s.size else 0.0
    best = -np.inf
    for v in s:
        if v > best:
            best = v
        elif best > 0 and v < best - fall:
            return float(best)
    return float(np.max(s))


def segment_features(kind: str, t: np.ndarray, x: np.ndarray, quantity: str) -> Dict[str, float]:
    """The features of one channel over one segment: ``{"mean", "amplitude", "period"}`` for a
    plateau of a torque or speed, ``{"mean", "stuck_fraction"}`` for a downhole speed, ``{"peak"}``
    (the break-away peak) for a start-up."""
    if t.size < 3:
        raise ValueError(f"a segment of {quantity} has {t.size} samples; it needs at least 3")
    if kind == "startup":
        return {"peak": breakaway_peak(t, x)}
    if quantity == "bit.speed":
        return {"mean": float(np.mean(x)), "stuck_fraction": float(np.mean(np.abs(x) < STUCK_SPEED))}
    return {"mean": float(np.mean(x)), "amplitude": amplitude(x), "period": period(t, x, 0.5 * (t[-1] - t[0]))}


def feature_scale(name: str, value: float, t: np.ndarray, x: np.ndarray, rel_floor: float,
                  cycle_floor: float, part_cycle: bool = True) -> float:
    """How far a feature may differ before it counts as one standard deviation of misfit.

    The statistical uncertainty of the measured feature, but never less than ``rel_floor`` of a level
    or peak and ``cycle_floor`` of a limit-cycle feature (amplitude, period, stuck fraction): the
    features of a chaotic record scatter by that much between runs that differ only in phase. The mean
    over a stretch of oscillation carries the part-cycle error ``amplitude·period/(π·duration)``
    (unless ``part_cycle`` is false).
    """
    n = max(t.size, 1)
    noise = np.sqrt(max(noise_variance(x), 0.0))
    if name == "period":
        return max(cycle_floor * abs(value), 0.5 * float(np.median(np.diff(t))), 1e-6) if np.isfinite(value) else 1.0
    if name == "stuck_fraction":
        return max(cycle_floor, 1.0 / n)
    if name == "amplitude":
        return max(cycle_floor * max(abs(value), float(np.std(x))), noise / np.sqrt(n), 1e-12)
    if name == "peak":  # the smoothed maximum carries the noise of one smoothing window
        per_window = max(PEAK_SMOOTHING / max(float(np.median(np.diff(t))), 1e-12), 1.0)
        return max(rel_floor * max(abs(value), 1e-12), noise / np.sqrt(per_window))
    stat = noise / np.sqrt(n)
    partial = 0.0
    if name == "mean" and part_cycle:
        p = period(t, x, 0.5 * (t[-1] - t[0]))
        if np.isfinite(p):
            partial = amplitude(x) * p / (np.pi * max(t[-1] - t[0], 1e-12))
    return max(rel_floor * max(abs(value), 1e-12), stat, partial)


# --- stick-slip cycles -------------------------------------------------------------------------------
def slips(t: np.ndarray, x: np.ndarray, lower: float, upper: float) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The slips of a torque record: ``(peaks, peak_times, troughs)``.

    On the 1-s running mean, a slip is a fall from above ``upper`` to below ``lower``; its peak is the
    largest value since the torque last rose above ``upper`` (the break-away), its trough the smallest
    value before it rises above ``upper`` again (a trough is returned only once that rise is seen, so
    ``troughs[i]`` follows ``peaks[i]`` and a trailing fall has none). The hysteresis between the two
    levels keeps noise and partial slips from counting as cycles; a record that starts mid-fall
    begins with its first full wind-up.
    """
    t = np.asarray(t, dtype=float)
    s = running_mean(t, np.asarray(x, dtype=float), PEAK_SMOOTHING)
    peaks: List[float] = []
    times: List[float] = []
    troughs: List[float] = []
    state = "start"  # "start" -> "wait" (seen below lower) -> "rise" <-> "fall"
    best = worst = 0.0
    at = 0.0
    for ti, v in zip(t, s):
        if state == "rise":
            if v > best:
                best, at = v, ti
            if v < lower:
                peaks.append(best)
                times.append(at)
                state, worst = "fall", v
        elif state == "fall":
            worst = min(worst, v)
            if v > upper:
                troughs.append(worst)
                state, best, at = "rise", v, ti
        elif v < lower:
            state = "wait"
        elif state == "wait" and v > upper:
            state, best, at = "rise", v, ti
    return np.array(peaks), np.array(times), np.array(troughs)


def slip_levels(t: np.ndarray, x: np.ndarray) -> Optional[Tuple[float, float]]:
    """``(lower, upper)`` slip levels if the segment is a stick-slip one (module docstring), else None."""
    x = np.asarray(x, dtype=float)
    if x.size < 8:
        return None
    s = running_mean(np.asarray(t, dtype=float), x, PEAK_SMOOTHING)
    a, b = (float(v) for v in np.percentile(s, [2.0, 98.0]))
    if b - a < SLIP_RANGE * abs(float(np.mean(x))):
        return None
    lower, upper = a + SLIP_LEVELS[0] * (b - a), a + SLIP_LEVELS[1] * (b - a)
    return (lower, upper) if slips(t, x, lower, upper)[0].size >= MIN_SLIPS else None


def cycle_features(traces: Sequence[Tuple[np.ndarray, np.ndarray]], lower: float, upper: float,
                   reference: float) -> Tuple[Dict[str, float], Dict[str, float]]:
    """Break-away torque, slip trough and cycle mean over the slips of one or more records of a segment.

    ``traces`` are ``(t, x)`` pairs (the measured record, or the model's realisations: their cycles are
    pooled); records with fewer than two slips are not in the regime and are left out. ``reference``
    is the peak at which the slip map is read (the measured median peak). Returns ``(values,
    standard_errors)``; NaN values when no record sticks and slips.
    """
    peaks: List[float] = []
    pairs: List[Tuple[float, float]] = []
    means: List[float] = []  # per cycle, break-away to break-away
    spans: List[float] = []
    for t, x in traces:
        p, tp, tr = slips(t, x, lower, upper)
        if p.size < 2:
            continue
        peaks.extend(p)
        pairs.extend(zip(p[:tr.size], tr))
        for a, b in zip(tp[:-1], tp[1:]):
            inside = (t >= a) & (t < b)
            if np.any(inside):
                means.append(float(np.mean(x[inside])))
                spans.append(float(b - a))
    nan = {k: float("nan") for k in CYCLE_FEATURES}
    if len(peaks) < 2 or len(pairs) < 2:
        return nan, dict(nan)
    top = np.sort(peaks)[len(peaks) // 2:]
    pk, tr = (np.array(v) for v in zip(*pairs))
    if np.ptp(pk) > 0:
        slope, level = np.polyfit(pk - reference, tr, 1)
    else:
        slope, level = 0.0, float(np.mean(tr))
    scatter = tr - (level + slope * (pk - reference))
    values = {"breakaway": float(np.mean(top)), "slip_trough": float(level),
              "cycle_mean": float(np.average(means, weights=spans))}
    # standard errors from the cycle-to-cycle scatter
    errors = {"breakaway": float(np.std(top) / np.sqrt(top.size)),
              "slip_trough": float(np.std(scatter) / np.sqrt(max(pk.size - 2, 1))),
              "cycle_mean": float(np.std(means) / np.sqrt(max(len(means) - 1, 1)))}
    return values, errors

