"""Offline calibration: fit parameters of the variable table to a measured record.

The model is driven by the record (:mod:`.replay`) and compared through an objective:

``"features"`` (default, for any record)
    the phase-free features of :mod:`.features` over the start-ups and constant-speed plateaus found
    in the drive speed inside the window: start-up peaks, plateau mean torque, oscillation amplitude
    and period, and the stuck fraction of a downhole ``bit.speed`` channel when it is a target; on a
    plateau where the torque sticks and slips, the break-away torque, the slip trough and the cycle
    mean of its cycles instead (and no start-up peaks: the cycles hold many break-aways).
``"trace"`` (short deterministic windows only)
    the point-by-point difference at every measured stamp: right for a start-up or a pick-up, wrong
    for a long stick-slip record (the phase of chaotic cycles cannot be matched).

Every residual is scaled by the measured feature's uncertainty (:func:`.features.feature_scale`), so
the misfit is a sum of squares in standard deviations.

Realisations: whether the model's string sticks and slips on a stretch, and how its cycles fall, is a
lottery decided by the smallest detail of the drive at a speed change (under the stick band, steady
rotation and stick-slip coexist at low speed). On a record with stick-slip each candidate therefore runs
``realisations`` times (3) on drives dithered within their resolution where they change (common random
numbers: the same drives for every candidate), the cycles are pooled over the runs that stick and slip
(one more run, up to 8, while none does) and the other features are the median over the runs in the
record's regime. The spread of single realisations, which is what the record is, enters the scales.

Methods: ``"least_squares"`` is a bounded least-squares (``scipy.optimize.least_squares``,
trust-region reflective) on the parameters scaled by their initial values, with a forward-difference
Jacobian whose columns are simulated in parallel; ``"global"`` runs a differential evolution first (for
multi-modal misfits) and polishes its best point; ``"staged"`` (the default, ``"auto"``, on a record
with stick-slip) fits the steady plateaus first, scans each parameter over its bounds on the full
misfit, then takes Gauss-Newton steps on a central-difference design (:func:`_staged_search`,
:func:`_gauss_newton`). Candidates run on Dask (a ``LocalCluster`` by default, ``scheduler=`` for a
cluster) or, with ``serial=True``, in this process.

Uncertainty: the covariance ``s²·(JᵀJ)⁻¹`` of the scaled parameters at the optimum, with ``s²`` the
reduced misfit when it exceeds 1, widened to the range of every evaluated candidate whose misfit lies
within the 68 % threshold of the best (the features of a chaotic record make the misfit rough, where
a local slope alone would be over-confident). A parameter whose relative standard deviation exceeds
``identified_below`` (5 %) is reported as not identified: the record does not constrain it (a
start-up with plateaus cannot fix the static friction coefficient, which only a stick-slip phase
at low speed exposes).
"""

from __future__ import annotations

import dataclasses
import json
import math
import sys
import time as _time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from ..case import Case
from ..data import RigData
from ..table import PARAMETER, check_name, defaults, variable
from . import features as feat
from .replay import _names, drive_setup, replay, resolve_window, simulate_driven

OBJECTIVES = ("features", "trace")
METHODS = ("auto", "least_squares", "global", "staged")
IDENTIFIED_BELOW = 0.05  # relative standard deviation above which a parameter is "not identified"
# (a 2-sigma interval wider than ±10 % does not calibrate a friction factor)
FD_STEP = 0.05  # relative forward-difference step of the Jacobian: wide enough to step over the fine-scale
# roughness that chaotic features add to the misfit, so the slopes (and the uncertainty) are those of the trend
PENALTY = 1e3  # scaled residual of a candidate that failed to run (out of range, NaN feature)
REALISATION_STEP = 1e-7  # relative offsets of the replicas at the fit that measure the misfit's chaotic scatter
SCATTER_STEP = 0.01  # relative offset of the replicas that measure the model's own feature scatter
PROFILE_SPAN = 0.2  # the misfit profiles run over ±20 % of each fitted value
DEFAULT_SPAN = 4.0  # default bounds: initial/4 .. initial*4, inside the table's range
STICK_SLIP_REALISATIONS = 3  # runs per candidate on a record with stick-slip (the regime of each is a lottery)
MAX_REALISATIONS = 8  # ... raised up to this while none of them sticks and slips where the record does
PRIOR_WIDTH = 0.5  # staged fit, stage 1: relative width of the prior that holds what the plateaus do not fix
SCAN_POINTS = 12  # stage 2: points of each parameter's scan over its bounds
GN_STEP = (0.1, 0.05)  # stage 3: relative half-steps of the central-difference design, first and smallest
GN_ITERATIONS = 8


@dataclass(frozen=True)
class FitParameter:
    """A fitted parameter: its ``initial`` value and bounds ``[lower, upper]`` (SI)."""

    name: str
    initial: float
    lower: float
    upper: float


def fit_parameters(case: Case, fit: Union[str, Sequence[str]],
                   bounds: Optional[Mapping[str, Tuple[float, float]]] = None,
                   initial: Optional[Mapping[str, float]] = None) -> List[FitParameter]:
    """The fitted parameters with their start values (case, else default) and bounds.

    Any real parameter of the table can be fitted; bounds default to a factor 4 either side of the
    start, clipped to the table's range.
    """
    names = _names(fit, "fit")
    bounds = dict(bounds or {})
    initial = dict(initial or {})
    for n in list(bounds) + list(initial):
        if n not in names:
            raise ValueError(f"bounds/initial: {n!r} is not among the fitted parameters ({', '.join(names)})")
    out = []
    base = defaults()
    for name in names:
        v = check_name(name, PARAMETER, "parameter")
        if v.type != "Real":
            raise ValueError(f"fit: {name} is an integer switch; only real parameters can be fitted")
        x0 = float(initial.get(name, case.parameters.get(name, base[name])))
        if not (math.isfinite(x0) and x0 != 0.0):
            raise ValueError(f"fit: {name} starts at {x0:g}; give a non-zero start value (initial={{{name!r}: ...}})")
        if name in bounds:
            try:
                lo, hi = (float(b) for b in bounds[name])
            except (TypeError, ValueError):
                raise ValueError(f"bounds: {name} needs (lower, upper), got {bounds[name]!r}") from None
        else:
            lo, hi = sorted((x0 / DEFAULT_SPAN, x0 * DEFAULT_SPAN))
            lo = max(lo, v.min if v.min_inclusive else v.min + 1e-12 * max(abs(v.min), 1.0))
            hi = min(hi, v.max)
        if not (lo < hi):
            raise ValueError(f"bounds: {name} needs lower < upper, got [{lo:g}, {hi:g}]")
        if lo < v.min or hi > v.max or (lo == v.min and not v.min_inclusive):
            raise ValueError(f"bounds: {name} [{lo:g}, {hi:g}] leaves its allowed range {v.range_text}")
        if not (lo <= x0 <= hi):
            raise ValueError(f"fit: {name} starts at {x0:g}, outside its bounds [{lo:g}, {hi:g}]")
        out.append(FitParameter(name, x0, lo, hi))
    return out


@dataclass
class Problem:
    """Everything a worker needs to turn parameter values into the misfit vector (picklable)."""

    case: Case
    data: RigData
    drive: List[str]
    target: List[str]
    window: Tuple[float, float]
    objective: str
    segments: List[feat.Segment]
    keys: List[Tuple[str, str, str]]  # (channel, segment label or "trace", feature name or stamp index)
    measured: np.ndarray
    scale: np.ndarray
    # (channel, segment label) of each stick-slip segment -> (lower, upper slip level, reference peak)
    regimes: Dict[Tuple[str, str], Tuple[float, float, float]] = field(default_factory=dict)
    realisations: int = 1  # runs per candidate (drive realisations, pooled)
    max_realisations: int = 1  # ... raised one at a time up to this while a stick-slip segment has no cycle
    dither: Dict[str, float] = field(default_factory=dict)  # half-width of each drive channel's dither (SI)
    seed: int = 0

    @property
    def stick_slip(self) -> bool:
        return bool(self.regimes)

    def realisation(self, index: int) -> RigData:
        """The data with the drive of realisation ``index``: 0 is the measured drive; others add a uniform
        dither within the drive's resolution (``dither``) to the samples where the drive changes, seeded
        by ``(seed, index)``, so every candidate sees the same realisations (common random numbers).
        Where the drive holds still its samples are exact up to one offset, far below anything the torque
        shows: a sample-by-sample dither there would shake a plateau the record never shook."""
        if index == 0 or not self.dither:
            return self.data
        rng = np.random.default_rng([int(self.seed), int(index)])
        data = self.data
        for name in self.drive:
            ch = data[name]
            data = data.with_channel(dataclasses.replace(
                ch, values=ch.values + rng.uniform(-1.0, 1.0, ch.samples) * self.dither.get(name, 0.0)
                * _changing(ch.values)))
        return data

    def simulated(self, values: Mapping[str, float], realisation_set: int = 0,
                  t_end: Optional[float] = None, single: bool = False) -> np.ndarray:
        """The features (or trace) of the model with ``values``; NaN where it could not be computed.

        The model runs ``realisations`` times (set ``realisation_set`` of the drive realisations) and the
        features are pooled over the runs; while a stick-slip segment has no run that sticks and slips,
        one more realisation is run, up to ``max_realisations``. ``t_end`` stops the runs early (only the
        features of segments that end before it are then meaningful); ``single`` runs the set's first
        realisation alone (what one record is: the scatter of the features between realisations)."""
        end = self.window[1] if t_end is None else min(float(t_end), self.window[1])
        sources: List[Callable[[str, np.ndarray], np.ndarray]] = []
        first = int(realisation_set) * self.max_realisations
        while True:
            run = simulate_driven(self.case, self.realisation(first + len(sources)), self.drive, end, values)
            sources.append(_reader(run))
            if len(sources) < (1 if single else self.realisations):
                continue
            out = np.array(_features(self, sources), dtype=float)
            if single or len(sources) >= self.max_realisations or not self._missing_cycle(out, end):
                return out

    def _missing_cycle(self, sim: np.ndarray, end: float) -> bool:
        for i, (channel, label, _what) in enumerate(self.keys):
            if (channel, label) in self.regimes and _segment(self, label).end <= end and not np.isfinite(sim[i]):
                return True
        return False

    def residual(self, sim: np.ndarray) -> np.ndarray:
        r = (sim - self.measured) / self.scale
        return np.where(np.isfinite(r), r, PENALTY)


def _reader(run) -> Callable[[str, np.ndarray], np.ndarray]:
    """``source(channel, stamps)``: a run's output read at the measured stamps."""
    def source(name: str, t: np.ndarray) -> np.ndarray:
        return np.interp(t, run.time, run[name])
    return source


def _segment(problem: Problem, label: str) -> feat.Segment:
    return next(s for s in problem.segments if s.label == label)


def _features(problem: Problem, sources: Sequence[Callable[[str, np.ndarray], np.ndarray]]) -> List[float]:
    """The feature vector in ``problem.keys`` order, from ``source(channel, stamps) -> values`` of each run.

    Runs are pooled per segment: the cycles of a stick-slip segment over every run that sticks and slips;
    the features of any other plateau and of a start-up are the median over the runs in the measured
    regime (runs that stick and slip where the record does not are left out, unless all do); a trace is
    the runs' mean."""
    out: List[float] = []
    cache: Dict[Tuple[str, str], Dict[str, Any]] = {}  # features, or the trace under "values"
    t0, t1 = problem.window
    for channel, label, what in problem.keys:
        ch = problem.data[channel]
        if label == "trace":
            if (channel, label) not in cache:
                c = ch.window(t0, t1)
                cache[(channel, label)] = {"values": np.mean([src(channel, c.time) for src in sources], axis=0)}
            out.append(float(cache[(channel, label)]["values"][int(what)]))
            continue
        if (channel, label) not in cache:
            seg = _segment(problem, label)
            c = ch.window(seg.start, seg.end)
            runs = [src(channel, c.time) for src in sources]
            if (channel, label) in problem.regimes:
                lower, upper, reference = problem.regimes[(channel, label)]
                cache[(channel, label)] = feat.cycle_features([(c.time, x) for x in runs], lower, upper, reference)[0]
            else:
                per_run = [feat.segment_features(seg.kind, c.time, x, channel) for x in runs]
                if seg.kind == "plateau" and channel.endswith("torque") and len(runs) > 1:
                    steady = [f for f, x in zip(per_run, runs) if feat.slip_levels(c.time, x) is None]
                    per_run = steady or per_run
                # the median over the runs: a run whose start-up or transient drew a rare outcome (a
                # regime lottery has long tails) does not move the feature
                cache[(channel, label)] = {k: float(np.nanmedian([f[k] for f in per_run])) if any(
                    np.isfinite(f[k]) for f in per_run) else float("nan") for k in per_run[0]}
        out.append(float(cache[(channel, label)][what]))
    return out


def evaluate(problem: Problem, values: Mapping[str, float], realisation_set: int = 0,
             t_end: Optional[float] = None, single: bool = False) -> np.ndarray:
    """Worker entry: the simulated feature vector, all NaN if the run fails (e.g. out of range)."""
    try:
        return problem.simulated(values, realisation_set, t_end, single)
    except (ValueError, RuntimeError):
        return np.full(len(problem.keys), np.nan)


def build_problem(case: Case, data: RigData, drive: Sequence[str], target: Sequence[str],
                  window: Tuple[float, float], objective: str, segments: Optional[Sequence[feat.Segment]],
                  rel_floor: float, cycle_floor: float = 0.02, realisations: Optional[int] = None,
                  seed: int = 0) -> Problem:
    """Decide the features from the measured record and compute their measured values and scales."""
    if objective not in OBJECTIVES:
        raise ValueError(f"objective: must be one of {', '.join(OBJECTIVES)}, got {objective!r}")
    drive_setup(data, drive)  # checks the drive channels
    for name in target:
        if variable(name).causality != "output":
            raise ValueError(f"target: {name!r} is {variable(name).causality}; only outputs can be targets")
        if name not in data:
            raise ValueError(f"target: the data has no channel {name!r} (channels: {', '.join(data.names)})")
    if realisations is not None and not (isinstance(realisations, int) and realisations >= 1):
        raise ValueError(f"realisations: must be an integer >= 1, got {realisations!r}")
    t0, t1 = window
    keys: List[Tuple[str, str, str]] = []
    measured: List[float] = []
    scale: List[float] = []
    regimes: Dict[Tuple[str, str], Tuple[float, float, float]] = {}
    if objective == "trace":
        segs: List[feat.Segment] = []
        for name in target:
            c = data[name].window(t0, t1)
            if c.samples < 2:
                raise ValueError(f"target: {name!r} has fewer than 2 samples in the window [{t0:g}, {t1:g}] s")
            rms = float(np.sqrt(np.mean(c.values ** 2)))
            sigma = max(math.sqrt(feat.noise_variance(c.values)), rel_floor * rms, 1e-12)
            for i, v in enumerate(c.values):
                keys.append((name, "trace", str(i)))
                measured.append(float(v))
                scale.append(sigma)
    else:
        if segments is None:
            if "topdrive.speed" not in data:
                raise ValueError("objective 'features' finds its segments in a topdrive.speed channel; the data "
                                 "has none, so give segments=[...] explicitly")
            sp = data["topdrive.speed"]
            segs = feat.find_segments(sp.time, sp.values, (t0, t1))
        else:
            segs = list(segments)
        if not segs:
            raise ValueError(f"objective 'features': no start-up and no constant-speed plateau of at least "
                             f"{feat.MIN_PLATEAU:g} s in the window [{t0:g}, {t1:g}] s; widen the window or use "
                             "objective='trace' for a short deterministic record")
        for name in target:  # stick-slip segments first: they decide how many realisations a candidate runs
            for seg in segs:
                c = data[name].window(seg.start, seg.end)
                if seg.kind == "plateau" and name.endswith("torque") and c.samples >= 3:
                    levels = feat.slip_levels(c.time, c.values)
                    if levels is not None:
                        reference = float(np.median(feat.slips(c.time, c.values, *levels)[0]))
                        regimes[(name, seg.label)] = (levels[0], levels[1], reference)
        if realisations is None:
            realisations = STICK_SLIP_REALISATIONS if regimes else 1
        for name in target:
            for seg in segs:
                c = data[name].window(seg.start, seg.end)
                if c.samples < 3:
                    continue
                if name == "bit.speed" and seg.kind == "startup":
                    continue  # a 1 Hz memory channel says little about a start-up peak
                if seg.kind == "startup" and regimes:
                    # A stick-slip stretch holds tens of break-aways; a start-up is one, whose peak hangs on
                    # the detail of the drive's ramp (under the stick band the drive realisations scatter
                    # it by several percent and it moves 2 % per 1 % of mu_s): it would pull the fit with a
                    # weight its heavy-tailed scatter does not earn
                    continue
                if (name, seg.label) in regimes:
                    # a stick-slip segment: the features of its cycles replace the mean, amplitude and period
                    lower, upper, reference = regimes[(name, seg.label)]
                    values, errors = feat.cycle_features([(c.time, c.values)], lower, upper, reference)
                    level = abs(float(np.mean(c.values)))
                    for what in feat.CYCLE_FEATURES:
                        keys.append((name, seg.label, what))
                        measured.append(values[what])
                        scale.append(max(errors[what], rel_floor * level, 1e-12))
                    continue
                values = feat.segment_features(seg.kind, c.time, c.values, name)
                cycle = "amplitude" in values and feat.limit_cycle(c.time, c.values)
                for what, v in values.items():
                    if what in ("amplitude", "period") and not cycle:
                        continue  # steady or a fading transient: only its mean is well posed
                    if what == "period" and not math.isfinite(v):
                        continue  # no measured cycle: nothing to match
                    keys.append((name, seg.label, what))
                    measured.append(v)
                    # With several realisations the run-to-run scatter of a plateau mean is measured (the
                    # spread of single realisations), so a fading transient's part-cycle error, which the
                    # model's own transient reproduces, is not added on top
                    scale.append(feat.feature_scale(what, v, c.time, c.values, rel_floor, cycle_floor,
                                                    part_cycle=cycle or realisations == 1))
        if not keys:
            raise ValueError("objective 'features': the targets have no samples in the segments found")
    if realisations is None:
        realisations = 1
    return Problem(case, data, list(drive), list(target), (t0, t1), objective, segs, keys,
                   np.array(measured), np.array(scale), regimes=regimes, realisations=realisations,
                   max_realisations=max(realisations, MAX_REALISATIONS if regimes else realisations),
                   dither={name: drive_resolution(data[name].values) for name in drive}, seed=seed)


def _changing(x: np.ndarray) -> np.ndarray:
    """1 where a sample differs from its predecessor or its successor (the drive is changing), else 0."""
    x = np.asarray(x, dtype=float)
    if x.size < 2:
        return np.zeros(x.size)
    d = np.diff(x) != 0.0
    return (np.concatenate([[False], d]) | np.concatenate([d, [False]])).astype(float)


def drive_resolution(values: np.ndarray) -> float:
    """Half the resolution of a drive signal: what a measured sample leaves unknown (SI).

    A quantised signal (every value a whole multiple of one step: the smallest gap between its values or
    a tenth of it at the finest) is known to half its step; a continuous one to its white noise (a robust
    estimate from the sample-to-sample differences, as the half-width of a uniform variable of that
    standard deviation), and at least to 1e-4 of its largest value."""
    x = np.asarray(values, dtype=float)
    x = x[np.isfinite(x)]
    if x.size < 3:
        return 0.0
    levels = np.unique(x)
    if levels.size > 1:
        gap = float(np.min(np.diff(levels)))
        for divisor in range(1, 11):  # the step may divide the smallest gap (a ramp skips levels)
            step = gap / divisor
            k = levels / step
            if step > 0 and np.all(np.abs(k - np.round(k)) <= 1e-6 * np.maximum(np.abs(k), 1.0)):
                return 0.5 * step
    d = np.diff(x)
    noise = 1.4826 * float(np.median(np.abs(d - np.median(d)))) / math.sqrt(2.0)
    return max(math.sqrt(3.0) * noise, 1e-4 * float(np.max(np.abs(x))))


# --- parallel evaluation ---------------------------------------------------------------------------
class Evaluator:
    """Runs batches of candidates serially or on Dask and counts them; the context closes a cluster."""

    def __init__(self, problem: Problem, *, serial: bool = False, client=None, scheduler: Optional[str] = None,
                 workers: int = 2, progress: Union[bool, Callable[[int, float], None]] = False):
        self.problem = problem
        self.evaluations = 0
        self.history: List[Tuple[Dict[str, float], float]] = []
        self.sims: List[np.ndarray] = []  # the feature vector of each evaluation (costs are rescored at the end)
        # its realisation set, end of run (None: the window's) and whether it ran one realisation alone
        self.runs: List[Tuple[int, Optional[float], bool]] = []
        self._client = client
        self._own: list = []
        self._progress = progress
        if not serial and client is None:
            try:
                from dask.distributed import Client, LocalCluster
            except ImportError:
                raise ValueError("parallel calibration needs dask[distributed] (pip install 'drillstring[sweep]'); "
                                 "or pass serial=True") from None
            if scheduler:
                self._client = Client(scheduler)
                self._own = [self._client]
            else:
                if not (isinstance(workers, int) and workers >= 1):
                    raise ValueError(f"workers: must be an integer >= 1, got {workers!r}")
                cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0")
                self._client = Client(cluster)
                self._own = [self._client, cluster]
        self._remote = self._client.scatter(problem, broadcast=True) if self._client is not None else None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self) -> None:
        for x in self._own:
            x.close()
        self._own = []

    def run(self, candidates: Sequence[Mapping[str, float]], realisation_set: int = 0,
            t_end: Optional[float] = None, single: bool = False) -> List[np.ndarray]:
        """The simulated feature vectors of ``candidates`` (dicts of parameter values), in order."""
        if self._client is None:
            sims = [evaluate(self.problem, c, realisation_set, t_end, single) for c in candidates]
        else:
            futures = [self._client.submit(evaluate, self._remote, dict(c), realisation_set, t_end, single,
                                           pure=False) for c in candidates]
            sims = self._client.gather(futures)
        for c, s in zip(candidates, sims):
            self.evaluations += 1
            cost = float(np.sum(self.problem.residual(s) ** 2))
            self.history.append((dict(c), cost))
            self.sims.append(s)
            self.runs.append((int(realisation_set), t_end, bool(single)))
            if callable(self._progress):
                self._progress(self.evaluations, cost)
            elif self._progress:
                print(f"calibrate: evaluation {self.evaluations}, misfit {cost:.6g}", file=sys.stderr, flush=True)
        return sims


# --- the result ------------------------------------------------------------------------------------
@dataclass
class CalibrationResult:
    """Fitted values, their uncertainty, the misfit and the evaluations (``to_dict`` for JSON)."""

    parameters: List[FitParameter]
    values: Dict[str, float]
    sigma: Dict[str, float]
    correlation: np.ndarray
    cost: float
    initial_cost: float
    residuals: Dict[str, float]
    features_measured: Dict[str, float]
    features_fitted: Dict[str, float]
    evaluations: int
    wall_time: float
    method: str
    objective: str
    window: Tuple[float, float]
    drive: List[str]
    target: List[str]
    message: str
    case: Case
    identified_below: float = IDENTIFIED_BELOW
    history: List[Tuple[Dict[str, float], float]] = field(default_factory=list)
    # per evaluation: (realisation set, end of run [s] or None for the window's end, one realisation alone)
    history_runs: List[Tuple[int, Optional[float], bool]] = field(default_factory=list)
    profiles: Dict[str, Tuple[List[float], List[float]]] = field(default_factory=dict)
    data: Optional[RigData] = None
    # range of the points within the 68 % misfit threshold
    interval: Dict[str, List[float]] = field(default_factory=dict)
    realisations: int = 1  # runs per candidate (drive realisations, pooled)

    def relative_sigma(self, name: str) -> float:
        return self.sigma[name] / abs(self.values[name]) if self.values[name] != 0 else math.inf

    def identified(self, name: str) -> bool:
        """Whether the record fixes ``name`` to better than ``identified_below`` (relative std)."""
        return bool(self.relative_sigma(name) < self.identified_below)

    @property
    def not_identified(self) -> List[str]:
        return [p.name for p in self.parameters if not self.identified(p.name)]

    @property
    def fitted_case(self) -> Case:
        """The case with the fitted values: what ``fitted_case.toml`` holds."""
        params = dict(self.case.parameters)
        params.update(self.values)
        desc = (self.case.description + " " if self.case.description else "") + (
            f"Calibrated ({self.objective}, window {self.window[0]:g}-{self.window[1]:g} s): "
            + ", ".join(f"{n} = {v:.6g}" for n, v in self.values.items()) + ".")
        return dataclasses.replace(self.case, parameters=params, description=desc).validate()

    def to_dict(self) -> dict:
        names = [p.name for p in self.parameters]
        n_res = len(self.residuals)
        return _clean({
            "fitted": {p.name: {"value": self.values[p.name], "initial": p.initial, "lower": p.lower,
                                "upper": p.upper, "sigma": self.sigma[p.name],
                                "relative_sigma": self.relative_sigma(p.name), "identified": self.identified(p.name),
                                "interval_68": self.interval.get(p.name),
                                "unit": variable(p.name).unit} for p in self.parameters},
            "not_identified": self.not_identified,
            "identified_below": self.identified_below,
            "correlation": {"names": names, "matrix": self.correlation.tolist()},
            "misfit": {"cost": self.cost, "initial_cost": self.initial_cost, "residuals": n_res,
                       "reduced": self.cost / max(n_res - len(names), 1)},
            "features": {k: {"measured": self.features_measured[k], "fitted": self.features_fitted[k],
                             "scaled_residual": self.residuals[k]} for k in self.residuals},
            "evaluations": self.evaluations, "realisations": self.realisations, "wall_time": self.wall_time,
            "method": self.method,
            "objective": self.objective, "window": list(self.window), "drive": self.drive, "target": self.target,
            "message": self.message,
            "history": [dict({"values": v, "cost": c}, **_run_info(self.history_runs, i))
                        for i, (v, c) in enumerate(self.history)],
        })

    def write(self, out: Union[str, Path], plot: bool = True) -> Dict[str, str]:
        """``calibration.json``, ``fitted_case.toml`` and (``plot``) ``fit.png`` and ``misfit.png``."""
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        files = {"json": str(out / "calibration.json"), "case": str(out / "fitted_case.toml")}
        (out / "calibration.json").write_text(json.dumps(self.to_dict(), indent=2) + "\n", encoding="utf-8")
        self.fitted_case.save(out / "fitted_case.toml")
        if plot and self.data is not None:
            from .plots import plot_misfit_profiles, plot_replay

            rep = replay(self.case, self.data, self.drive, self.target, window=self.window, parameters=self.values)
            files["fit"] = str(plot_replay(rep, out / "fit.png", title="fitted model"))
            if self.profiles:
                names = [p.name for p in self.parameters]
                files["misfit"] = str(plot_misfit_profiles(names, self.profiles, self.values, out / "misfit.png"))
        return files


def _clean(x):
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, (float, np.floating)):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, np.integer):
        return int(x)
    return x


# --- the fit ---------------------------------------------------------------------------------------
def calibrate(case: Case, data: RigData, fit: Union[str, Sequence[str]], window: Optional[Sequence[float]] = None,
              drive: Union[str, Sequence[str]] = ("topdrive.speed",),
              target: Union[str, Sequence[str]] = ("topdrive.torque",), *, objective: str = "features",
              method: str = "auto", bounds: Optional[Mapping[str, Tuple[float, float]]] = None,
              initial: Optional[Mapping[str, float]] = None, segments: Optional[Sequence[feat.Segment]] = None,
              rel_floor: float = 0.002, cycle_floor: float = 0.02, max_evaluations: int = 200,
              identified_below: float = IDENTIFIED_BELOW, profile_points: int = 5, scatter_replicas: int = 6,
              realisation_replicas: int = 4, realisations: Optional[int] = None,
              serial: bool = False, client=None, scheduler: Optional[str] = None,
              workers: int = 2, progress: Union[bool, Callable[[int, float], None]] = False,
              seed: int = 0) -> CalibrationResult:
    """Fit the parameters ``fit`` of ``case`` to the measured ``target`` channels of ``data``.

    ``window = (t0, t1)`` [s] is the part of the record compared (the run starts at 0); ``drive``
    the channels that drive the model (:func:`.replay.replay`); ``objective`` and ``method`` as in the
    module docstring (``"auto"``: ``"staged"`` when the record has a stick-slip segment, else
    ``"least_squares"``); ``bounds``/``initial`` per parameter (default: the case's value, a factor 4
    either side); ``rel_floor`` and ``cycle_floor`` the smallest relative scales of the residuals of
    levels and peaks (0.2 %) and of limit-cycle features (2 %, :func:`.features.feature_scale`);
    ``profile_points`` > 0 evaluates the misfit on that many points along each parameter (±20 %, the
    others at their fit: the misfit figure, and points for the confidence set below).

    ``realisations``: runs per candidate, each with the measured drive dithered within its resolution
    (default 3 on a record with stick-slip, whose regime is a lottery for the model, else 1); the
    features are pooled over them. On a record without stick-slip, ``scatter_replicas`` runs of the
    start point offset by ±1 % measure how much each feature scatters from one chaotic realisation to
    the next, and ``realisation_replicas`` runs at the fit offset by ±1e-7 how much the misfit does; with
    several realisations both are other sets of realisations at the same parameters instead (at the
    point the search found, and at the fit). The feature scatter is added (in quadrature) to the scales;
    the misfit scatter widens the confidence set below.

    Uncertainty: ``sigma`` is the larger of the Jacobian's ``s²·(JᵀJ)⁻¹`` and the half-range of every
    evaluated point within the 68 % misfit threshold (``interval``) raised by the misfit's own chaotic
    scatter, so a flat or rough direction is not reported as precise.
    """
    start = _time.perf_counter()
    if not isinstance(case, Case):
        raise ValueError(f"case: must be a drillstring.Case (drillstring.load_case), got {type(case).__name__}")
    if not isinstance(data, RigData):
        raise ValueError(f"data: must be a drillstring.data.RigData, got {type(data).__name__}")
    if method not in METHODS:
        raise ValueError(f"method: must be one of {', '.join(METHODS)}, got {method!r}")
    if not (isinstance(max_evaluations, int) and max_evaluations >= 1):
        raise ValueError(f"max_evaluations: must be an integer >= 1, got {max_evaluations!r}")
    for key, x in (("rel_floor", rel_floor), ("cycle_floor", cycle_floor)):
        if not (isinstance(x, (int, float)) and 0.0 <= x < 1.0):
            raise ValueError(f"{key}: must be in [0, 1), got {x!r}")
    params = fit_parameters(case, fit, bounds, initial)
    drive, target = _names(drive, "drive"), _names(target, "target")
    win = resolve_window(data, window)
    problem = build_problem(case, data, drive, target, win, objective, segments, rel_floor, cycle_floor,
                            realisations, seed)
    if method == "auto":
        method = "staged" if problem.stick_slip else "least_squares"
    names = [p.name for p in params]
    x0 = np.array([p.initial for p in params])
    lower = np.array([p.lower for p in params]) / x0
    upper = np.array([p.upper for p in params]) / x0
    lower, upper = np.minimum(lower, upper), np.maximum(lower, upper)  # a negative start flips the scaled bounds
    several = problem.realisations > 1 and problem.objective == "features"

    def values_of(u) -> Dict[str, float]:
        return {n: float(x) for n, x in zip(names, np.asarray(u) * x0)}

    with Evaluator(problem, serial=serial, client=client, scheduler=scheduler, workers=workers,
                   progress=progress) as ev:
        # simulated feature vectors by (point, realisation set, end of run); residuals are taken from
        # them with the current scales, which the measured scatter may still widen
        sims: Dict[Tuple[Tuple[float, ...], int, Optional[float], bool], np.ndarray] = {}

        def simulate(points: Sequence[np.ndarray], realisation_set: int = 0,
                     t_end: Optional[float] = None, single: bool = False) -> List[np.ndarray]:
            keys = [(tuple(np.asarray(p, dtype=float)), realisation_set, t_end, single) for p in points]
            todo = list(dict.fromkeys(k for k in keys if k not in sims))
            for k, sim in zip(todo, ev.run([values_of(k[0]) for k in todo], realisation_set, t_end, single)):
                sims[k] = sim
            return [sims[k] for k in keys]

        def residuals(points: Sequence[np.ndarray]) -> List[np.ndarray]:
            return [problem.residual(sim) for sim in simulate(points)]

        def fun(u):
            return residuals([np.asarray(u, dtype=float)])[0]

        def cost_of(u) -> float:
            return float(np.sum(fun(u) ** 2))

        def steps(u):
            h = np.where(u + FD_STEP <= upper, FD_STEP, -FD_STEP)
            return h

        def jac(u):
            u = np.asarray(u, dtype=float)
            h = steps(u)
            pts = [u] + [u + h[i] * np.eye(u.size)[i] for i in range(u.size)]
            r = residuals(pts)
            return np.column_stack([(r[i + 1] - r[0]) / h[i] for i in range(u.size)])

        base_scale = problem.scale.copy()
        extra = np.zeros_like(base_scale)  # the measured scatter's share of each scale, squared

        def add_scatter(sets: List[np.ndarray], factor: float = 1.0, only: Optional[Sequence[int]] = None,
                        spread: Optional[np.ndarray] = None) -> None:
            # The spread of each feature between runs that differ only in their realisation is added to
            # its scale (times ``factor``), so features that jump between neighbours weigh what they
            # deserve. A later measurement replaces an earlier one (``only``: of those features).
            spread = _spread(sets) if spread is None else spread
            idx = np.arange(extra.size) if only is None else np.asarray(list(only), dtype=int)
            extra[idx] = (factor * np.nan_to_num(spread) ** 2 * np.ones(extra.size))[idx]
            problem.scale = np.sqrt(base_scale ** 2 + extra)

        def single_runs(u, t_end: Optional[float] = None) -> List[np.ndarray]:
            # Single realisations at ``u``: the record is one of them, so their spread is the record's own
            # scatter about what the model predicts, and the model's estimate (pooled over
            # ``realisations``) has that spread over the pool: (1 + 1/realisations) · spread² in all.
            # Twice ``scatter_replicas`` of them: a regime lottery has long tails to sample.
            return [simulate([u], k, t_end, True)[0] for k in range(2 * int(scatter_replicas))]

        u_start = np.ones(len(names))
        message = ""
        if scatter_replicas and problem.objective == "features" and method != "staged":
            if several:
                add_scatter(single_runs(u_start), 1.0 + 1.0 / problem.realisations)
            else:
                # runs offset by ±1 % (another chaotic realisation) and runs on other drives the record
                # cannot tell from its own (a start-up may hang on the drive's detail): the larger spread
                rng = np.random.default_rng(seed)
                reps = [np.clip(u_start * (1.0 + SCATTER_STEP * rng.choice([-1.0, 1.0], len(names))), lower, upper)
                        for _ in range(int(scatter_replicas))]
                offsets = _spread(ev.run([values_of(p) for p in reps]))
                drives = _spread(single_runs(u_start))
                add_scatter([], spread=np.maximum(offsets, drives))
        initial_cost = cost_of(u_start)
        J: Optional[np.ndarray] = None
        r: Optional[np.ndarray] = None
        if method == "staged":
            u, note = _staged_search(problem, names, u_start, lower, upper, simulate, residuals, max_evaluations, ev,
                                     (lambda t_end, only: add_scatter(single_runs(u_start, t_end),
                                                                      1.0 + 1.0 / problem.realisations, only))
                                     if scatter_replicas else None)
            message += note
            if scatter_replicas:
                add_scatter(single_runs(u), 1.0 + 1.0 / problem.realisations)
            u, J, r, note = _gauss_newton(u, lower, upper, residuals, lambda: {
                k[0]: problem.residual(v) for k, v in sims.items() if k[1] == 0 and k[2] is None and not k[3]})
            message += note
            cost = float(np.sum(r ** 2))
        else:
            if method == "global":
                from scipy.optimize import differential_evolution

                def batch(_func, population):
                    return [float(np.sum(rr ** 2)) for rr in residuals([np.asarray(p, dtype=float)
                                                                       for p in population])]

                popsize = max(4, int(math.ceil(8 / max(len(names), 1))))
                de = differential_evolution(cost_of, list(zip(lower, upper)),
                                            maxiter=max(2, max_evaluations // (3 * popsize * len(names))),
                                            popsize=popsize, tol=1e-3, polish=False, seed=seed, workers=batch,
                                            updating="deferred", init="sobol")
                u_start = np.clip(de.x, lower, upper)
                message = f"differential evolution: {de.message}; "
            from scipy.optimize import least_squares

            budget = max(1, max_evaluations - ev.evaluations)
            sol = least_squares(fun, u_start, jac=jac, bounds=(lower, upper), method="trf", x_scale=1.0,
                                max_nfev=max(2, budget // (len(names) + 1)), xtol=1e-4, ftol=1e-6, gtol=1e-8)
            u = sol.x
            J = jac(u)
            r = fun(u)
            cost = float(np.sum(r ** 2))
            message += f"least squares: {sol.message}"
        cov_u = _covariance(J, cost, len(r))
        profiles: Dict[str, Tuple[List[float], List[float]]] = {}
        if profile_points and profile_points > 1:
            pts, where = [], []
            for i, n in enumerate(names):
                a, b = max(u[i] * (1.0 - PROFILE_SPAN), lower[i]), min(u[i] * (1.0 + PROFILE_SPAN), upper[i])
                for x in np.linspace(a, b, int(profile_points)):
                    p = u.copy()
                    p[i] = x
                    pts.append(p)
                    where.append((n, float(x * x0[i])))
            costs = [float(np.sum(rr ** 2)) for rr in residuals(pts)]
            for (n, x), c in zip(where, costs):
                profiles.setdefault(n, ([], []))
                profiles[n][0].append(x)
                profiles[n][1].append(c)
        full = {k[0]: problem.residual(v) for k, v in sims.items() if k[1] == 0 and k[2] is None and not k[3]}
        if method != "staged":
            # On a rough misfit the search may have passed a better point than where it stopped: take the
            # best. (Not after the staged fit: its estimate is the centre of a design whose slopes average
            # the realisations' scatter; the single best run is the luckiest draw, not a better fit.)
            best = min(full, key=lambda k: float(np.sum(full[k] ** 2)))
            if float(np.sum(full[best] ** 2)) < cost * (1.0 - 1e-9):
                u = np.array(best)
                J = jac(u)
                r = fun(u)
                cost = float(np.sum(r ** 2))
                cov_u = _covariance(J, cost, len(r))
                message += "; the best point evaluated is taken (better than where the search stopped)"
        sd_u = np.sqrt(np.maximum(np.diag(cov_u), 0.0))
        with np.errstate(invalid="ignore", divide="ignore"):
            corr = cov_u / np.outer(sd_u, sd_u)
        corr = np.where(np.isfinite(corr), corr, np.nan)
        # The misfit of a chaotic record is itself a draw: runs at the fit that differ only in the
        # realisation (other drive realisations, or offsets of REALISATION_STEP far below any physical
        # effect) scatter in cost. A point whose misfit lies within that scatter of the best cannot be
        # told from it by this record.
        noise = 0.0
        if realisation_replicas and problem.objective == "features":
            if several:
                # a set in which no run found the record's regime (its cycle features are missing) is a
                # failure to reproduce it, not scatter of the misfit: it is left out
                reps = [problem.residual(simulate([u], k)[0]) for k in range(1, int(realisation_replicas) + 1)]
                rep_costs = [float(np.sum(rr ** 2)) for rr in reps if not np.any(rr >= PENALTY)] or [cost]
            else:
                offsets = REALISATION_STEP * np.arange(1, int(realisation_replicas) + 1)
                reps = [np.clip(u * (1.0 + d * np.resize([1.0, -1.0], u.size)), lower, upper) for d in offsets]
                rep_costs = [float(np.sum(rr ** 2)) for rr in residuals(reps)]
            noise = max(0.0, float(np.mean(rep_costs)) - cost) + float(np.std(rep_costs + [cost]))
        full = {k[0]: problem.residual(v) for k, v in sims.items() if k[1] == 0 and k[2] is None and not k[3]}
        sd_set, interval = _confidence_set(full, u, cost, len(r), noise)
        sd_u = np.maximum(sd_u, sd_set)
        labels = [f"{ch} | {lab} | {what}" for ch, lab, what in problem.keys]
        fitted_sim = problem.measured + r * problem.scale
        evaluations = ev.evaluations
        # every evaluation scored with the final scales (the scatter measured on the way widens them)
        history = [(v, _covered_cost(problem, sm, run[1])) for (v, _), sm, run in zip(ev.history, ev.sims, ev.runs)]
        history_runs = list(ev.runs)
        initial_cost = cost_of(np.ones(len(names)))
    values = values_of(u)
    sigma = {n: float(sd_u[i] * abs(x0[i])) for i, n in enumerate(names)}
    bounds_seen = {n: sorted((float(interval[i][0] * x0[i]), float(interval[i][1] * x0[i])))
                   for i, n in enumerate(names)}
    return CalibrationResult(
        parameters=params, values=values, sigma=sigma, correlation=corr, cost=cost, initial_cost=initial_cost,
        residuals=dict(zip(labels, map(float, r))), features_measured=dict(zip(labels, map(float, problem.measured))),
        features_fitted=dict(zip(labels, map(float, fitted_sim))), evaluations=evaluations,
        wall_time=_time.perf_counter() - start, method=method, objective=objective, window=win, drive=drive,
        target=target, message=message, case=case, identified_below=identified_below, history=history,
        history_runs=history_runs, realisations=problem.realisations,
        profiles=profiles, data=data, interval=bounds_seen)


def _spread(sets: Sequence[np.ndarray]) -> np.ndarray:
    """Standard deviation of each feature over the sets where it is finite (0 where fewer than two are)."""
    arr = np.array(sets, dtype=float)
    if arr.ndim != 2 or arr.shape[0] < 2:
        return np.zeros(arr.shape[-1] if arr.ndim else 0)
    ok = np.isfinite(arr)
    n = ok.sum(axis=0)
    x = np.where(ok, arr, 0.0)
    mean = x.sum(axis=0) / np.maximum(n, 1)
    var = (np.where(ok, arr - mean, 0.0) ** 2).sum(axis=0) / np.maximum(n, 1)
    return np.where(n >= 2, np.sqrt(var), 0.0)


def _covered_cost(problem: Problem, sim: np.ndarray, t_end: Optional[float]) -> float:
    """The misfit of an evaluation over the features its run covers (a run stopped at ``t_end`` covers the
    segments that end before it)."""
    r = problem.residual(sim)
    if t_end is not None:
        r = r[[lab != "trace" and _segment(problem, lab).end <= t_end for _, lab, _ in problem.keys]]
    return float(np.sum(r ** 2))


def _run_info(runs: Sequence[Tuple[int, Optional[float], bool]], i: int) -> Dict[str, Any]:
    """What an evaluation of the history ran, where it was not the candidate's usual runs."""
    if i >= len(runs):
        return {}
    out: Dict[str, Any] = {}
    if runs[i][0]:
        out["realisation_set"] = runs[i][0]
    if runs[i][1] is not None:
        out["run_end"] = runs[i][1]
    if runs[i][2]:
        out["single_realisation"] = True
    return out


def _staged_search(problem: Problem, names: List[str], u: np.ndarray, lower: np.ndarray, upper: np.ndarray,
                   simulate, residuals, max_evaluations: int, ev, plateau_scatter=None) -> Tuple[np.ndarray, str]:
    """Stages 1 and 2 of the staged fit: the point from which the local fit (stage 3) starts.

    1. The steady plateaus alone (their mean torque, deterministic and cheap: the runs stop after the last
       of them; their realisations' scatter measured first), with a prior of relative width
       ``PRIOR_WIDTH`` around the start: this fixes what they can (μ_d, and with two speeds the damping)
       and holds the rest.
    2. A scan of ``SCAN_POINTS`` over its bounds of each parameter in turn, the widest after stage 1 first,
       on the full misfit with the others held: from a start whose string does not stick and slip where
       the record does, no local method can find the stick-slip features, so the search must be global
       (μ_s: only sticking shows it). The parameters stage 1 fixed are scanned too: at the start values
       a plateau may itself stick and slip, and its mean then moves with μ_s through the regime, so
       stage 1 can fix a parameter only in seeming.
    """
    from scipy.optimize import least_squares

    n = u.size
    steady = [i for i, (ch, lab, what) in enumerate(problem.keys)
              if lab != "trace" and what == "mean" and (ch, lab) not in problem.regimes
              and _segment(problem, lab).kind == "plateau"]
    note = ""
    width = np.full(n, np.inf)
    if steady:
        t_end = min(problem.window[1], max(_segment(problem, problem.keys[i][1]).end for i in steady) + 1.0)
        if plateau_scatter is not None:
            # the plateaus' own scatter first (a plateau right after a start-up carries its transient,
            # a lottery under the stick band), so that stage 1 does not chase it
            plateau_scatter(t_end, steady)

        def stage1(v):
            sim = simulate([np.asarray(v, dtype=float)], 0, t_end)[0]
            return np.concatenate([problem.residual(sim)[steady], (np.asarray(v) - 1.0) / PRIOR_WIDTH])

        def jac1(v):
            v = np.asarray(v, dtype=float)
            h = np.where(v + FD_STEP <= upper, FD_STEP, -FD_STEP)
            r0 = stage1(v)
            return np.column_stack([(stage1(v + h[i] * np.eye(n)[i]) - r0) / h[i] for i in range(n)])

        sol = least_squares(stage1, u, jac=jac1, bounds=(lower, upper), method="trf", max_nfev=10 * (n + 1),
                            xtol=1e-4, ftol=1e-6)
        u = sol.x
        # What the plateaus fix, from central differences as wide as half the prior: a plateau mean that
        # moves with a parameter only through the realisation (e.g. the start-up transient it follows)
        # would look sensitive to it on a narrow step
        h = 0.5 * PRIOR_WIDTH * np.abs(u)
        cols = []
        for i in range(n):
            a, b = np.clip(u - h[i] * np.eye(n)[i], lower, upper), np.clip(u + h[i] * np.eye(n)[i], lower, upper)
            cols.append((stage1(b) - stage1(a)) / max(b[i] - a[i], 1e-12))
        Jp = np.column_stack(cols)
        with np.errstate(invalid="ignore", divide="ignore"):
            width = np.sqrt(np.maximum(np.diag(np.linalg.pinv(Jp.T @ Jp)), 0.0)) / np.maximum(np.abs(u), 1e-12)
        note += (f"stage 1 (plateaus): {', '.join(f'{m} {x:.3g} (±{w:.0%})' for m, x, w in zip(names, u, width))}; ")
    search = list(np.argsort(-width, kind="stable"))
    for i in search:
        if ev.evaluations + SCAN_POINTS > max_evaluations:
            break
        lo, hi = lower[i], upper[i]
        grid = np.geomspace(lo, hi, SCAN_POINTS) if lo > 0 else np.linspace(lo, hi, SCAN_POINTS)
        pts = [u] + [np.where(np.arange(n) == i, g, u) for g in grid]
        costs = [float(np.sum(rr ** 2)) for rr in residuals(pts)]
        u = pts[int(np.argmin(costs))].copy()
        note += f"stage 2 (scan of {names[i]}): {u[i]:.3g} of the start; "
    return u, note


def _gauss_newton(u: np.ndarray, lower: np.ndarray, upper: np.ndarray, residuals, evaluated):
    """Stage 3 of the staged fit: Gauss-Newton steps on a central-difference design.

    Each iteration runs the centre and ±``GN_STEP`` along each parameter and fits the residuals'
    intercept and slopes by least squares over those points and every earlier run inside the design's
    box: wide steps and a regression rather than a
    one-sided difference, so the slopes are those of the trend and not of the realisations' scatter
    (a trust-region search stalls on a misfit that is noisy at the scale of its steps). The step is at
    most twice the design's width; the width halves to its smallest value once the steps are within it.
    Returns the centre, the design's Jacobian and intercept (the fitted residuals) and a note."""
    n = u.size
    d = np.full(n, GN_STEP[0])
    J = np.zeros((0, n))
    a = np.zeros(0)
    it = 0
    for it in range(1, GN_ITERATIONS + 1):
        pts = [u] + [np.clip(u + sgn * d[i] * np.eye(n)[i], lower, upper) for i in range(n) for sgn in (-1.0, 1.0)]
        rows = list(residuals(pts))
        for key, rp in evaluated().items():  # earlier runs inside the design's box add to the regression
            p = np.array(key)
            if np.all(np.abs(p - u) <= d * (1.0 + 1e-9)) and not any(np.array_equal(p, q) for q in pts):
                pts.append(p)
                rows.append(rp)
        res = np.array(rows)
        ok = ~np.any(res >= PENALTY, axis=1)  # a design point whose run failed or lost the regime says nothing
        X = np.column_stack([np.ones(len(pts)), np.array(pts) - u])
        if ok.sum() < n + 1 or np.linalg.matrix_rank(X[ok]) < n + 1:
            ok = np.ones(len(pts), dtype=bool)
        coef = np.linalg.lstsq(X[ok], res[ok], rcond=None)[0]
        a, J = coef[0], coef[1:].T
        A = J.T @ J
        step = -np.linalg.lstsq(A + 1e-6 * np.trace(A) / n * np.eye(n), J.T @ a, rcond=None)[0]
        step = np.clip(step, -2.0 * d, 2.0 * d)
        new = np.clip(u + step, lower, upper)
        # a step inside the features' own uncertainty (or the design's half-width) is noise, not progress
        sd = np.sqrt(np.maximum(np.diag(np.linalg.pinv(A)), 0.0))
        small = bool(np.all(np.abs(new - u) <= np.maximum(0.5 * d, sd)))
        if (small and np.all(d <= GN_STEP[1])) or it == GN_ITERATIONS:
            break  # the estimate is the centre of the last design, where its slopes and intercept hold
        u = new
        if small:
            d = np.maximum(0.5 * d, GN_STEP[1])
    return u, J, a, f"stage 3 (Gauss-Newton on a central design): {it} iterations"


def _confidence_set(cache: Mapping[Tuple[float, ...], np.ndarray], u: np.ndarray, cost: float, m: int,
                    noise: float = 0.0):
    """Half-width and range, per scaled parameter, of every evaluated point whose misfit is within the
    68 % threshold ``cost + s²·χ²₀.₆₈(n) + noise`` of the best (``noise``: the scatter of the misfit
    between chaotic realisations at the fit): an uncertainty that also sees a rough or multi-modal
    misfit, where the local Jacobian alone would be too confident."""
    from scipy.stats import chi2

    n = u.size
    s2 = max(1.0, cost / max(m - n, 1))
    threshold = cost + s2 * float(chi2.ppf(0.6827, n)) + noise
    near = np.array([k for k, r in cache.items() if float(np.sum(r ** 2)) <= threshold] or [tuple(u)])
    lo, hi = near.min(axis=0), near.max(axis=0)
    return 0.5 * (hi - lo), list(zip(lo, hi))


def _covariance(J: np.ndarray, cost: float, m: int) -> np.ndarray:
    """``s²·(JᵀJ)⁻¹`` through the SVD; a direction the residuals do not feel gets an infinite variance."""
    n = J.shape[1]
    U, s, Vt = np.linalg.svd(J, full_matrices=False)
    tiny = s <= (s[0] if s.size else 0.0) * 1e-8 + 1e-300
    inv = np.where(tiny, np.inf, 1.0 / np.where(tiny, 1.0, s) ** 2)
    s2 = max(1.0, cost / max(m - n, 1))
    with np.errstate(invalid="ignore"):
        cov = (Vt.T * inv) @ Vt if not tiny.any() else _singular_cov(Vt, inv)
    return cov * s2


def _singular_cov(Vt: np.ndarray, inv: np.ndarray) -> np.ndarray:
    # Directions with no information: every parameter that takes part in one gets an infinite variance.
    finite = np.isfinite(inv)
    cov = (Vt[finite].T * inv[finite]) @ Vt[finite]
    blind = np.any(np.abs(Vt[~finite]) > 1e-6, axis=0)
    cov[blind, :] = np.nan
    cov[:, blind] = np.nan
    cov[blind, blind] = np.inf
    return cov
