"""Offline calibration: fit parameters of the variable table to a measured record.

The model is driven by the record (:mod:`.replay`) and compared through an objective:

``"features"`` (default, for any record)
    the phase-free features of :mod:`.features` over the start-ups and constant-speed plateaus found
    in the drive speed inside the window: start-up peaks, plateau mean torque, oscillation amplitude
    and period, and the stuck fraction of a downhole ``bit.speed`` channel when it is a target.
``"trace"`` (short deterministic windows only)
    the point-by-point difference at every measured stamp: right for a start-up or a pick-up, wrong
    for a long stick-slip record (the phase of chaotic cycles cannot be matched).

Every residual is scaled by the measured feature's uncertainty (:func:`.features.feature_scale`), so
the misfit is a sum of squares in standard deviations. The fit is a bounded least-squares
(``scipy.optimize.least_squares``, trust-region reflective) on the parameters scaled by their initial
values, with a forward-difference Jacobian whose columns are simulated in parallel; ``method="global"``
runs a differential evolution first (for multi-modal misfits) and polishes its best point. Candidates
run on Dask (a ``LocalCluster`` by default, ``scheduler=`` for a cluster) or, with ``serial=True``, in
this process.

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
METHODS = ("least_squares", "global")
IDENTIFIED_BELOW = 0.05  # relative standard deviation above which a parameter is "not identified"
# (a 2-sigma interval wider than ±10 % does not calibrate a friction factor)
FD_STEP = 0.05  # relative forward-difference step of the Jacobian: wide enough to step over the fine-scale
# roughness that chaotic features add to the misfit, so the slopes (and the uncertainty) are those of the trend
PENALTY = 1e3  # scaled residual of a candidate that failed to run (out of range, NaN feature)
REALISATION_STEP = 1e-7  # relative offsets of the replicas at the fit that measure the misfit's chaotic scatter
SCATTER_STEP = 0.01  # relative offset of the replicas that measure the model's own feature scatter
PROFILE_SPAN = 0.2  # the misfit profiles run over ±20 % of each fitted value
DEFAULT_SPAN = 4.0  # default bounds: initial/4 .. initial*4, inside the table's range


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

    def simulated(self, values: Mapping[str, float]) -> np.ndarray:
        """The features (or trace) of the model with ``values``; NaN where it could not be computed."""
        res = simulate_driven(self.case, self.data, self.drive, self.window[1], values)
        return np.array(_features(self, lambda name, t: np.interp(t, res.time, res[name])), dtype=float)

    def residual(self, sim: np.ndarray) -> np.ndarray:
        r = (sim - self.measured) / self.scale
        return np.where(np.isfinite(r), r, PENALTY)


def _features(problem: Problem, source: Callable[[str, np.ndarray], np.ndarray]) -> List[float]:
    """The feature vector in ``problem.keys`` order, from ``source(channel, stamps) -> values``."""
    out: List[float] = []
    cache: Dict[Tuple[str, str], Dict[str, Any]] = {}  # features, or the trace under "values"
    t0, t1 = problem.window
    for channel, label, what in problem.keys:
        ch = problem.data[channel]
        if label == "trace":
            if (channel, label) not in cache:
                c = ch.window(t0, t1)
                cache[(channel, label)] = {"values": source(channel, c.time)}
            out.append(float(cache[(channel, label)]["values"][int(what)]))
            continue
        if (channel, label) not in cache:
            seg = next(s for s in problem.segments if s.label == label)
            c = ch.window(seg.start, seg.end)
            cache[(channel, label)] = feat.segment_features(seg.kind, c.time, source(channel, c.time), channel)
        out.append(float(cache[(channel, label)][what]))
    return out


def evaluate(problem: Problem, values: Mapping[str, float]) -> np.ndarray:
    """Worker entry: the simulated feature vector, all NaN if the run fails (e.g. out of range)."""
    try:
        return problem.simulated(values)
    except (ValueError, RuntimeError):
        return np.full(len(problem.keys), np.nan)


def build_problem(case: Case, data: RigData, drive: Sequence[str], target: Sequence[str],
                  window: Tuple[float, float], objective: str, segments: Optional[Sequence[feat.Segment]],
                  rel_floor: float, cycle_floor: float = 0.02) -> Problem:
    """Decide the features from the measured record and compute their measured values and scales."""
    if objective not in OBJECTIVES:
        raise ValueError(f"objective: must be one of {', '.join(OBJECTIVES)}, got {objective!r}")
    drive_setup(data, drive)  # checks the drive channels
    for name in target:
        if variable(name).causality != "output":
            raise ValueError(f"target: {name!r} is {variable(name).causality}; only outputs can be targets")
        if name not in data:
            raise ValueError(f"target: the data has no channel {name!r} (channels: {', '.join(data.names)})")
    t0, t1 = window
    keys: List[Tuple[str, str, str]] = []
    measured: List[float] = []
    scale: List[float] = []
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
        for name in target:
            for seg in segs:
                c = data[name].window(seg.start, seg.end)
                if c.samples < 3:
                    continue
                if name == "bit.speed" and seg.kind == "startup":
                    continue  # a 1 Hz memory channel says little about a start-up peak
                values = feat.segment_features(seg.kind, c.time, c.values, name)
                cycle = values.get("amplitude", 0.0) >= feat.LIMIT_CYCLE * abs(values.get("mean", 0.0))
                for what, v in values.items():
                    if what in ("amplitude", "period") and not cycle:
                        continue  # steady or a fading transient: only its mean is well posed
                    if what == "period" and not math.isfinite(v):
                        continue  # no measured cycle: nothing to match
                    keys.append((name, seg.label, what))
                    measured.append(v)
                    scale.append(feat.feature_scale(what, v, c.time, c.values, rel_floor, cycle_floor))
        if not keys:
            raise ValueError("objective 'features': the targets have no samples in the segments found")
    return Problem(case, data, list(drive), list(target), (t0, t1), objective, segs, keys,
                   np.array(measured), np.array(scale))


# --- parallel evaluation ---------------------------------------------------------------------------
class Evaluator:
    """Runs batches of candidates serially or on Dask and counts them; the context closes a cluster."""

    def __init__(self, problem: Problem, *, serial: bool = False, client=None, scheduler: Optional[str] = None,
                 workers: int = 2, progress: Union[bool, Callable[[int, float], None]] = False):
        self.problem = problem
        self.evaluations = 0
        self.history: List[Tuple[Dict[str, float], float]] = []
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

    def run(self, candidates: Sequence[Mapping[str, float]]) -> List[np.ndarray]:
        """The simulated feature vectors of ``candidates`` (dicts of parameter values), in order."""
        if self._client is None:
            sims = [evaluate(self.problem, c) for c in candidates]
        else:
            futures = [self._client.submit(evaluate, self._remote, dict(c), pure=False) for c in candidates]
            sims = self._client.gather(futures)
        for c, s in zip(candidates, sims):
            self.evaluations += 1
            cost = float(np.sum(self.problem.residual(s) ** 2))
            self.history.append((dict(c), cost))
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
    profiles: Dict[str, Tuple[List[float], List[float]]] = field(default_factory=dict)
    data: Optional[RigData] = None
    # range of the points within the 68 % misfit threshold
    interval: Dict[str, List[float]] = field(default_factory=dict)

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
            "evaluations": self.evaluations, "wall_time": self.wall_time, "method": self.method,
            "objective": self.objective, "window": list(self.window), "drive": self.drive, "target": self.target,
            "message": self.message,
            "history": [{"values": v, "cost": c} for v, c in self.history],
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
              method: str = "least_squares", bounds: Optional[Mapping[str, Tuple[float, float]]] = None,
              initial: Optional[Mapping[str, float]] = None, segments: Optional[Sequence[feat.Segment]] = None,
              rel_floor: float = 0.002, cycle_floor: float = 0.02, max_evaluations: int = 200,
              identified_below: float = IDENTIFIED_BELOW, profile_points: int = 5, scatter_replicas: int = 6,
              realisation_replicas: int = 4,
              serial: bool = False, client=None, scheduler: Optional[str] = None,
              workers: int = 2, progress: Union[bool, Callable[[int, float], None]] = False,
              seed: int = 0) -> CalibrationResult:
    """Fit the parameters ``fit`` of ``case`` to the measured ``target`` channels of ``data``.

    ``window = (t0, t1)`` [s] is the part of the record compared (the run starts at 0); ``drive``
    the channels that drive the model (:func:`.replay.replay`); ``objective`` and ``method`` as in the
    module docstring; ``bounds``/``initial`` per parameter (default: the case's value, a factor 4 either
    side); ``rel_floor`` and ``cycle_floor`` the smallest relative scales of the residuals of levels and
    peaks (0.2 %) and of limit-cycle features (2 %, :func:`.features.feature_scale`); ``profile_points`` > 0
    evaluates the misfit on that many points along each parameter (±20 %, the others at their fit: the
    misfit figure, and points for the confidence set below).

    ``scatter_replicas`` runs of the start point offset by ±1 % measure how much each feature scatters
    from one chaotic realisation to the next; that spread is added (in quadrature) to its scale.
    ``realisation_replicas`` runs at the fit offset by ±1e-7 (another realisation, the same physics)
    measure how much the misfit itself scatters; the confidence set below is widened by that scatter.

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
    problem = build_problem(case, data, drive, target, win, objective, segments, rel_floor, cycle_floor)
    names = [p.name for p in params]
    x0 = np.array([p.initial for p in params])
    lower = np.array([p.lower for p in params]) / x0
    upper = np.array([p.upper for p in params]) / x0
    lower, upper = np.minimum(lower, upper), np.maximum(lower, upper)  # a negative start flips the scaled bounds

    def values_of(u) -> Dict[str, float]:
        return {n: float(x) for n, x in zip(names, np.asarray(u) * x0)}

    with Evaluator(problem, serial=serial, client=client, scheduler=scheduler, workers=workers,
                   progress=progress) as ev:
        cache: Dict[Tuple[float, ...], np.ndarray] = {}

        def residuals(points: Sequence[np.ndarray]) -> List[np.ndarray]:
            todo = [p for p in points if tuple(p) not in cache]
            for p, s in zip(todo, ev.run([values_of(p) for p in todo])):
                cache[tuple(p)] = problem.residual(s)
            return [cache[tuple(p)] for p in points]

        def fun(u):
            return residuals([np.asarray(u, dtype=float)])[0]

        def steps(u):
            h = np.where(u + FD_STEP <= upper, FD_STEP, -FD_STEP)
            return h

        def jac(u):
            u = np.asarray(u, dtype=float)
            h = steps(u)
            pts = [u] + [u + h[i] * np.eye(u.size)[i] for i in range(u.size)]
            r = residuals(pts)
            return np.column_stack([(r[i + 1] - r[0]) / h[i] for i in range(u.size)])

        u_start = np.ones(len(names))
        if scatter_replicas and problem.objective == "features":
            # The model's own scatter of each feature: replicas within ±SCATTER_STEP of the start differ
            # in the chaotic realisation of the stick-slip more than in the physics. Their spread is
            # added to the scales, so features that jump between neighbours weigh what they deserve.
            rng = np.random.default_rng(seed)
            reps = [np.clip(u_start * (1.0 + SCATTER_STEP * rng.choice([-1.0, 1.0], len(names))), lower, upper)
                    for _ in range(int(scatter_replicas))]
            sims = np.array(ev.run([values_of(p) for p in reps]))
            spread = np.nanstd(np.where(np.isfinite(sims), sims, np.nan), axis=0)
            problem.scale = np.sqrt(problem.scale ** 2 + np.nan_to_num(spread) ** 2)
        initial_cost = float(np.sum(fun(u_start) ** 2))
        message = ""
        if method == "global":
            from scipy.optimize import differential_evolution

            def batch(_func, population):
                return [float(np.sum(r ** 2)) for r in residuals([np.asarray(p, dtype=float) for p in population])]

            popsize = max(4, int(math.ceil(8 / max(len(names), 1))))
            de = differential_evolution(lambda u: float(np.sum(fun(u) ** 2)), list(zip(lower, upper)),
                                        maxiter=max(2, max_evaluations // (3 * popsize * len(names))), popsize=popsize,
                                        tol=1e-3, polish=False, seed=seed, workers=batch, updating="deferred",
                                        init="sobol")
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
        sd_u = np.sqrt(np.maximum(np.diag(cov_u), 0.0))
        with np.errstate(invalid="ignore", divide="ignore"):
            corr = cov_u / np.outer(sd_u, sd_u)
        corr = np.where(np.isfinite(corr), corr, np.nan)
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
        # On a rough misfit the search may have passed a better point than where it stopped: take the best.
        best = min(cache, key=lambda k: float(np.sum(cache[k] ** 2)))
        if float(np.sum(cache[best] ** 2)) < cost * (1.0 - 1e-9):
            u = np.array(best)
            J = jac(u)
            r = fun(u)
            cost = float(np.sum(r ** 2))
            cov_u = _covariance(J, cost, len(r))
            sd_u = np.sqrt(np.maximum(np.diag(cov_u), 0.0))
            with np.errstate(invalid="ignore", divide="ignore"):
                corr = np.where(np.isfinite(cov_u / np.outer(sd_u, sd_u)), cov_u / np.outer(sd_u, sd_u), np.nan)
            message += "; the best point evaluated is taken (better than where the search stopped)"
        # The misfit of a chaotic record is itself a draw: runs at the fit that differ only in the
        # realisation (offsets of REALISATION_STEP, far below any physical effect) scatter in cost. A point
        # whose misfit lies within that scatter of the best cannot be told from it by this record.
        noise = 0.0
        if realisation_replicas and problem.objective == "features":
            offsets = REALISATION_STEP * np.arange(1, int(realisation_replicas) + 1)
            reps = [np.clip(u * (1.0 + d * np.resize([1.0, -1.0], u.size)), lower, upper) for d in offsets]
            rep_costs = [float(np.sum(rr ** 2)) for rr in residuals(reps)]
            noise = max(0.0, float(np.mean(rep_costs)) - cost) + float(np.std(rep_costs + [cost]))
        sd_set, interval = _confidence_set(cache, u, cost, len(r), noise)
        sd_u = np.maximum(sd_u, sd_set)
        labels = [f"{ch} | {lab} | {what}" for ch, lab, what in problem.keys]
        fitted_sim = problem.measured + r * problem.scale
        evaluations = ev.evaluations
        history = list(ev.history)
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
        profiles=profiles, data=data, interval=bounds_seen)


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
