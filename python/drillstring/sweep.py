"""Simulation sweeps (stability maps from many runs), serial or on Dask (``dask.distributed``).

A sweep is a base case (a case file, docs/cases.md) and a grid over any number of axes, each a
parameter or a constant input of the variable table. Every point is one simulation; its metrics are
written to ``OUT/points/<i>_<j>....json`` as soon as it finishes, so an interrupted sweep resumes with
only the missing points, and a point that raises is recorded with its error (``status = "failed"``)
without affecting the others. The assembled results are an ``xarray.Dataset`` (one dimension per axis,
one variable per metric, plus ``status``, ``error`` and, when asked, the linear growth rate), written to
``OUT/sweep.nc`` when xarray has a netCDF backend, else to ``OUT/sweep.npz`` + ``OUT/sweep.json``
(see :func:`save_dataset` / :func:`load_dataset`). ``OUT/map.png`` is a heat map of one metric with the
linear stability boundary drawn on it.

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

import hashlib
import json
import math
import os
import sys
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Dict, Iterable, List, Optional, Sequence, Tuple, Union

import numpy as np

from .case import Case, load_case
from .table import INPUT, PARAMETER, variable

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

SWEEP_KEYS = ("name", "base", "metrics", "start", "perturbation", "t_end", "analysis_window", "linear_boundary",
              "plot_metric", "set", "axes", "description")
AXIS_KEYS = ("name", "values", "start", "stop", "num")
STARTS = ("case", "perturbed_steady_state")
LINEAR = ("none", "velocity_weakening")


# --- metrics -----------------------------------------------------------------------------------------------
def _needs(result, names: Sequence[str], metric: str):
    for n in names:
        if n in result.names:
            return np.asarray(result[n])
    raise ValueError(f"metric {metric!r}: needs one of the outputs {', '.join(names)} (axial dynamics), "
                     "which this build of the simulator does not have")


def _metric_functions():
    from . import metrics as m

    return {
        "stick_slip_severity": lambda r, k: m.stick_slip_severity(r["bit.speed"][k]),
        "bit_stuck_fraction": lambda r, k: m.stuck_fraction(r["bit.speed"][k]),
        "bit_speed_mean": lambda r, k: float(np.mean(r["bit.speed"][k])),
        "bit_speed_min": lambda r, k: float(np.min(r["bit.speed"][k])),
        "bit_speed_max": lambda r, k: float(np.max(r["bit.speed"][k])),
        "surface_torque_mean": lambda r, k: float(np.mean(r["topdrive.torque"][k])),
        "string_stuck_fraction_mean": lambda r, k: float(np.mean(r["string.stuck_fraction"][k])),
        "bit_bounce_fraction": lambda r, k: float(np.mean(_needs(r, ("bit.off_bottom", "bit.bounce"),
                                                                 "bit_bounce_fraction")[k] > 0.5)),
        "rop": lambda r, k: float(np.mean(_needs(r, ("bit.rate_of_penetration", "bit.rop"), "rop")[k])),
    }


METRICS = tuple(_metric_functions().keys()) + ("growth_rate",)


# --- the sweep description ---------------------------------------------------------------------------------
@dataclass
class Axis:
    name: str
    values: List[float]


@dataclass
class Sweep:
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


def _axis(d, where: str) -> Axis:
    if not isinstance(d, dict):
        raise ValueError(f"{where}: must be a table with name and values (or start, stop, num)")
    unknown = [k for k in d if k not in AXIS_KEYS]
    if unknown:
        raise ValueError(f"{where}: unknown key {unknown[0]!r} (allowed: {', '.join(AXIS_KEYS)})")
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


def sweep_from_dict(doc: dict, base_dir: Path = Path(".")) -> Sweep:
    if "sweep" not in doc or not isinstance(doc["sweep"], dict):
        raise ValueError("missing [sweep] table")
    other = [k for k in doc if k != "sweep"]
    if other:
        raise ValueError(f"unknown table [{other[0]}] (a sweep file has only [sweep]; the case is sweep.base)")
    sw = doc["sweep"]
    unknown = [k for k in sw if k not in SWEEP_KEYS]
    if unknown:
        raise ValueError(f"sweep.{unknown[0]}: unknown key (allowed: {', '.join(SWEEP_KEYS)})")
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
    import dataclasses

    if "t_end" in sw:
        t_end = float(sw["t_end"])
        window = case.window(t_end) if "analysis_window" not in sw else None
        case = dataclasses.replace(case, t_end=t_end, analysis_window=window)
    if "analysis_window" in sw:
        case = dataclasses.replace(case, analysis_window=tuple(float(x) for x in sw["analysis_window"]))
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
    try:
        with path.open("rb") as f:
            doc = tomllib.load(f)
    except FileNotFoundError:
        raise ValueError(f"{path}: no such sweep file") from None
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"{path}: not valid TOML ({e})") from None
    try:
        return sweep_from_dict(doc, path.parent)
    except ValueError as e:
        msg = str(e)
        raise ValueError(msg if msg.startswith(str(path.parent)) else f"{path}: {msg}") from None


# --- one point -----------------------------------------------------------------------------------------------
def _constant_input(case: Case, name: str) -> float:
    v = case.inputs.get(name, 0.0)
    if isinstance(v, dict):
        return float(v["values"][-1])
    return float(v)


def evaluate_point(base: Case, overrides: Dict[str, float], metrics: Sequence[str], start: str = "case",
                   perturbation: float = 0.05) -> dict:
    """Run one point; returns {"status": "ok", "metrics": {...}, "wall_time"} or {"status": "failed",
    "error": "..."}. Never raises for a failure of the point itself."""
    t0 = time.perf_counter()
    try:
        case = base.with_overrides(overrides)
        funcs = _metric_functions()
        if start == "case":
            res = case.run()
            from .metrics import window_mask

            k = window_mask(res.time, case.window())
            out = {m: float(funcs[m](res, k)) for m in metrics}
        else:
            from .analysis.stability import growth_of, perturbed_steady_state

            omega = _constant_input(case, "topdrive.speed_command")
            weight = _constant_input(case, "bit.weight_on_bit")
            sim, op = perturbed_steady_state(case.parameters, omega, weight, perturbation, case.sections)
            t_start = sim.time
            rec = sim._core.run(t_start + case.t_end, case.output_interval,
                                inputs={"topdrive.speed_command": omega, "bit.weight_on_bit": weight})
            tt = np.asarray(rec["time"]) - t_start
            window = case.window() or (0.0, case.t_end)
            k = (tt >= window[0] - 1e-12) & (tt <= window[1] + 1e-12)

            class _R:  # the minimal Result interface the metric functions use
                names = list(rec.keys())

                def __getitem__(self, n):
                    return np.asarray(rec[n])

            out = {}
            for m in metrics:
                out[m] = (growth_of(tt, np.asarray(rec["bit.speed"]) - op.bit_speed, kick=abs(perturbation))
                          if m == "growth_rate"
                          else float(funcs[m](_R(), k)))
        return {"status": "ok", "metrics": out, "wall_time": time.perf_counter() - t0}
    except Exception as e:  # recorded, not raised: one bad point must not lose the others
        return {"status": "failed", "error": f"{type(e).__name__}: {e}", "wall_time": time.perf_counter() - t0,
                "traceback": traceback.format_exc(limit=4)}


# --- storage -------------------------------------------------------------------------------------------------
def point_path(out: Path, index: Tuple[int, ...]) -> Path:
    return out / "points" / ("_".join(str(i) for i in index) + ".json")


def _write_json(path: Path, doc) -> None:
    tmp = path.with_suffix(path.suffix + f".tmp{os.getpid()}")
    tmp.write_text(json.dumps(doc, indent=1, allow_nan=True))
    os.replace(tmp, path)  # atomic: a point file is either complete or absent


def read_points(sweep: Sweep, out: Path) -> Dict[Tuple[int, ...], dict]:
    done = {}
    for idx in sweep.points():
        p = point_path(out, idx)
        if p.exists():
            try:
                done[idx] = json.loads(p.read_text())
            except (OSError, json.JSONDecodeError):
                pass  # unreadable → recomputed
    return done


def _prepare_out(sweep: Sweep, out: Path) -> None:
    (out / "points").mkdir(parents=True, exist_ok=True)
    meta = out / "sweep_meta.json"
    fp = sweep.fingerprint()
    if meta.exists():
        old = json.loads(meta.read_text()).get("fingerprint")
        if old != fp:
            raise ValueError(f"--out {out}: holds the points of a different sweep (fingerprint {old}, this sweep "
                             f"{fp}); use another directory or delete it")
    else:
        _write_json(meta, {"name": sweep.name, "fingerprint": fp,
                           "axes": [{"name": a.name, "values": a.values} for a in sweep.axes],
                           "metrics": sweep.metrics, "start": sweep.start})
    (out / "base_case.toml").write_text(sweep.base.to_toml())


# --- running -------------------------------------------------------------------------------------------------
@dataclass
class SweepOutcome:
    dataset: object  # xarray.Dataset
    computed: int
    reused: int
    failed: int
    wall_time: float
    files: Dict[str, str]


def require_sweep_dependencies() -> None:
    """Sweeps need the optional ``dask[distributed]`` and ``xarray`` (``pip install 'drillstring[sweep]'``)."""
    missing = []
    for mod in ("xarray", "dask.distributed"):
        try:
            __import__(mod)
        except ImportError:
            missing.append(mod)
    if missing:
        raise ValueError(f"sweeps need {' and '.join(missing)}: install them with pip install 'drillstring[sweep]' "
                         "(or pip install 'dask[distributed]' xarray)")


def _make_client(scheduler: Optional[str], workers: int):
    from dask.distributed import Client, LocalCluster

    if scheduler:
        return Client(scheduler), None
    cluster = LocalCluster(n_workers=int(workers), threads_per_worker=1, processes=True, dashboard_address=":0")
    return Client(cluster), cluster


def run_sweep(sweep: Sweep, out: Union[str, Path], *, scheduler: Optional[str] = None, workers: int = 2,
              serial: bool = False, client=None, progress: Union[bool, Callable[[int, int], None]] = False,
              retry_failed: bool = False, plot: bool = True, linear_resolution: int = 24) -> SweepOutcome:
    """Run the missing points of ``sweep`` into ``out`` and assemble the dataset.

    ``serial=True`` runs in this process; otherwise on Dask: ``client`` (an existing
    ``dask.distributed.Client``), else ``scheduler`` (an address such as ``tcp://host:8786``), else a
    ``LocalCluster`` of ``workers`` single-threaded processes. Points already in ``out/points`` are not
    recomputed (failed ones only with ``retry_failed``). ``progress``: True for a bar on stderr, or a
    callable ``(done, total)``.
    """
    t0 = time.perf_counter()
    require_sweep_dependencies()
    out = Path(out)
    if not serial and client is None and scheduler is None and not (isinstance(workers, int) and workers >= 1):
        raise ValueError(f"workers: must be an integer >= 1, got {workers!r}")
    _prepare_out(sweep, out)
    done = read_points(sweep, out)
    todo = [i for i in sweep.points() if i not in done or (retry_failed and done[i].get("status") != "ok")]
    reused = len(sweep.points()) - len(todo)
    total = len(todo)
    report = _progress(progress, total)
    finished = 0

    def store(idx, result):
        nonlocal finished
        doc = {"index": list(idx), "overrides": sweep.overrides(idx), **result}
        _write_json(point_path(out, idx), doc)
        finished += 1
        report(finished, total)

    if todo:
        if serial:
            for idx in todo:
                store(idx, evaluate_point(sweep.base, sweep.overrides(idx), sweep.metrics, sweep.start,
                                          sweep.perturbation))
        else:
            own = None
            if client is None:
                client, own = _make_client(scheduler, workers)
                owned_client = True
            else:
                owned_client = False
            try:
                from dask.distributed import as_completed

                base = client.scatter(sweep.base, broadcast=True) if len(todo) > 1 else sweep.base
                futures = {}
                for idx in todo:
                    fut = client.submit(evaluate_point, base, sweep.overrides(idx), list(sweep.metrics), sweep.start,
                                        sweep.perturbation, key=f"drillstring-point-{sweep.fingerprint()}-"
                                        + "_".join(map(str, idx)), pure=False)
                    futures[fut] = idx
                for fut in as_completed(list(futures)):
                    idx = futures[fut]
                    try:
                        result = fut.result()
                    except Exception as e:  # a worker died or the task could not run
                        result = {"status": "failed", "error": f"{type(e).__name__}: {e}"}
                    store(idx, result)
            finally:
                if owned_client:
                    client.close()
                    if own is not None:
                        own.close()
    closer = getattr(report, "close", None)
    if closer:
        closer()
    ds = assemble(sweep, out, linear_resolution=linear_resolution if sweep.linear_boundary != "none" else 0)
    files = save_dataset(ds, out)
    if plot and len(sweep.axes) == 2:
        files["map"] = str(plot_map(sweep, ds, out / "map.png", linear_resolution))
    failed = int(np.sum(ds["status"].values == "failed"))
    return SweepOutcome(ds, total, reused, failed, time.perf_counter() - t0, files)


def _progress(progress, total):
    if callable(progress):
        return progress
    if not progress or total == 0:
        return lambda done, total: None
    from .progress import ProgressBar

    bar = ProgressBar(stream=sys.stderr, force=True, label=f"sweep ({total} points)")

    def report(done, total_, bar=bar):
        bar(done / total_)

    report.close = bar.close
    return report


# --- the dataset ---------------------------------------------------------------------------------------------
def linear_growth(sweep: Sweep, overrides: Dict[str, float]) -> Tuple[float, int]:
    """(rightmost real part, unstable count) of the linearisation at one point; (NaN, -1) where there
    is no steady rotation to linearise about."""
    from .analysis.stability import velocity_weakening_stability

    try:
        case = sweep.base.with_overrides(overrides)
        st, _ = velocity_weakening_stability(case.parameters, _constant_input(case, "topdrive.speed_command"),
                                             _constant_input(case, "bit.weight_on_bit"), case.sections)
        return st.growth_rate, st.unstable_count
    except ValueError:
        return math.nan, -1


def assemble(sweep: Sweep, out: Path, linear_resolution: int = 0):
    """The xarray Dataset of the points on disk (missing points: status "missing", NaN metrics)."""
    import xarray as xr

    shape = sweep.shape
    dims = [a.name for a in sweep.axes]
    data = {m: np.full(shape, np.nan) for m in sweep.metrics}
    status = np.full(shape, "missing", dtype=object)
    error = np.full(shape, "", dtype=object)
    wall = np.full(shape, np.nan)
    for idx, doc in read_points(sweep, out).items():
        status[idx] = doc.get("status", "failed")
        wall[idx] = doc.get("wall_time", np.nan)
        if status[idx] == "ok":
            for m in sweep.metrics:
                v = doc["metrics"].get(m)
                data[m][idx] = np.nan if v is None else float(v)
        else:
            error[idx] = doc.get("error", "")
    ds = xr.Dataset({m: (dims, v) for m, v in data.items()},
                    coords={a.name: (a.name, np.asarray(a.values, dtype=float)) for a in sweep.axes})
    ds["status"] = (dims, status.astype(str))
    ds["error"] = (dims, error.astype(str))
    ds["wall_time"] = (dims, wall)
    if linear_resolution:
        g = np.full(shape, np.nan)
        n = np.full(shape, -1, dtype=int)
        for idx in sweep.points():
            g[idx], n[idx] = linear_growth(sweep, sweep.overrides(idx))
        ds["linear_growth_rate"] = (dims, g)
        ds["linear_unstable_count"] = (dims, n)
    ds.attrs.update({"sweep": sweep.name, "base_case": sweep.base.name, "start": sweep.start,
                     "fingerprint": sweep.fingerprint(), "metrics": ",".join(sweep.metrics),
                     "units": json.dumps({a.name: _unit(a.name) for a in sweep.axes})})
    return ds


def _unit(name: str) -> str:
    try:
        return variable(name).unit
    except ValueError:
        return ""


def save_dataset(ds, out: Path) -> Dict[str, str]:
    """``sweep.nc`` with a netCDF backend, else ``sweep.npz`` (arrays) + ``sweep.json`` (dims, coords,
    attrs, variable list): :func:`load_dataset` reads either back into the same Dataset."""
    out = Path(out)
    try:
        ds.to_netcdf(out / "sweep.nc")
        return {"dataset": str(out / "sweep.nc")}
    except (ValueError, ImportError, ModuleNotFoundError, OSError):
        if (out / "sweep.nc").exists():
            (out / "sweep.nc").unlink()
    arrays = {}
    meta = {"format": "drillstring-sweep-npz-1", "dims": list(ds.dims), "attrs": dict(ds.attrs), "coords": {},
            "data_vars": {}}
    for name, c in ds.coords.items():
        key = f"coord__{len(arrays)}"
        arrays[key] = np.asarray(c.values)
        meta["coords"][name] = {"key": key, "dims": list(c.dims)}
    for name, v in ds.data_vars.items():
        key = f"var__{len(arrays)}"
        arrays[key] = np.asarray(v.values)
        meta["data_vars"][name] = {"key": key, "dims": list(v.dims), "dtype": str(v.dtype)}
    np.savez(out / "sweep.npz", **arrays)
    (out / "sweep.json").write_text(json.dumps(meta, indent=1))
    return {"dataset": str(out / "sweep.npz"), "dataset_meta": str(out / "sweep.json")}


def load_dataset(out: Union[str, Path]):
    """The Dataset a sweep wrote into ``out`` (netCDF or npz + json)."""
    import xarray as xr

    out = Path(out)
    if (out / "sweep.nc").exists():
        return xr.load_dataset(out / "sweep.nc")
    meta = json.loads((out / "sweep.json").read_text())
    with np.load(out / "sweep.npz", allow_pickle=False) as z:
        coords = {n: (c["dims"], z[c["key"]]) for n, c in meta["coords"].items()}
        data = {n: (v["dims"], z[v["key"]]) for n, v in meta["data_vars"].items()}
    return xr.Dataset(data, coords=coords, attrs=meta["attrs"])


# --- the map ---------------------------------------------------------------------------------------------------
def linear_boundary_grid(sweep: Sweep, resolution: int = 24):
    """(x, y, growth[len(y), len(x)]) of the linearisation on a fine grid over the first two axes: the
    rightmost real part of the roots, NaN where there is no steady rotation."""
    ax_x, ax_y = sweep.axes[1], sweep.axes[0]
    xs = np.linspace(min(ax_x.values), max(ax_x.values), resolution)
    ys = np.linspace(min(ax_y.values), max(ax_y.values), resolution)
    growth = np.full((len(ys), len(xs)), np.nan)
    for i, y in enumerate(ys):
        for j, x in enumerate(xs):
            growth[i, j] = linear_growth(sweep, {ax_y.name: float(y), ax_x.name: float(x)})[0]
    return xs, ys, growth


def plot_map(sweep: Sweep, ds, path: Path, linear_resolution: int = 24) -> Path:
    """Heat map of ``sweep.plot_metric`` (first axis vertical, second horizontal); failed points hatched;
    the linear stability boundary (white) when ``linear_boundary`` is set."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ay, ax_ = sweep.axes[0], sweep.axes[1]
    vals = np.asarray(ds[sweep.plot_metric].transpose(ay.name, ax_.name).values, dtype=float)
    fig, ax = plt.subplots(figsize=(7.5, 6.2))
    norm = None
    if sweep.plot_metric == "growth_rate" and np.nanmin(vals) < 0.0 < np.nanmax(vals):
        from matplotlib.colors import TwoSlopeNorm

        cmap = matplotlib.colormaps["RdBu_r"].with_extremes(bad="lightgrey")  # red grows, blue decays
        norm = TwoSlopeNorm(0.0, np.nanmin(vals), min(np.nanmax(vals), 2.0 * abs(np.nanmin(vals))))  # outliers clip
    else:
        cmap = matplotlib.colormaps["magma"].with_extremes(bad="lightgrey")
    mesh = ax.pcolormesh(np.asarray(ax_.values), np.asarray(ay.values), np.ma.masked_invalid(vals),
                         shading="nearest", cmap=cmap, norm=norm)
    fig.colorbar(mesh, ax=ax, label=sweep.plot_metric.replace("_", " "))
    handles = []
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    if np.isnan(vals).any():
        handles.append(Patch(color="lightgrey", label="no value (e.g. bit never turns: mean speed <= 0)"))
    st = np.asarray(ds["status"].transpose(ay.name, ax_.name).values)
    fy, fx = np.nonzero(st == "failed")
    if len(fx):
        ax.plot(np.asarray(ax_.values)[fx], np.asarray(ay.values)[fy], "cx", ms=9)
        handles.append(Line2D([], [], color="c", marker="x", ls="", label="failed point"))
    if sweep.linear_boundary != "none" and linear_resolution:
        xs, ys, growth = linear_boundary_grid(sweep, linear_resolution)
        filled = np.where(np.isnan(growth), np.nanmax(np.abs(growth)) if np.isfinite(growth).any() else 1.0, growth)
        if (filled > 0).any() and (filled < 0).any():
            ax.contour(xs, ys, filled, levels=[0.0], colors="k" if norm is not None else "w", linewidths=2.0)
            handles.append(Line2D([], [], color="k" if norm is not None else "w", lw=2,
                                  label="linear stability boundary (rightmost root Re s = 0)"))
        ax.contourf(xs, ys, filled, levels=[0.0, np.inf], colors="none", hatches=["//"])
        handles.append(Patch(facecolor="none", hatch="//", label="linearly unstable / no steady rotation"))
    if handles:
        ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2, fontsize=8,
                  facecolor="0.5", framealpha=1.0)
    ax.set_xlabel(f"{ax_.name} [{_unit(ax_.name)}]")
    ax.set_ylabel(f"{ay.name} [{_unit(ay.name)}]")
    ax.set_title(f"{sweep.name}: {sweep.plot_metric.replace('_', ' ')} ({sweep.start} start)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return Path(path)
