"""Running a sweep: the missing points, serially or on Dask, then the dataset, its files and the map."""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Any, Callable, Dict, Optional, Tuple, Union

import numpy as np

from .dataset import assemble, save_dataset
from .linear import collect_linear, missing_linear, read_linear, submit_linear
from .outputs import current_outputs, outputs_key, record_outputs
from .plot import plot_map
from .point import evaluate_point
from .spec import Sweep
from .store import point_path, prepare_out, read_points, write_json

__all__ = ["SweepOutcome", "require_sweep_dependencies", "run_sweep"]


class SweepOutcome:
    """What :func:`run_sweep` did: the dataset, how many points it computed, found on disk and saw fail,
    its wall time, the files written (or found current) and the error of the first failed point ("" if
    none). A resume that found its dataset current reads ``dataset`` from ``out`` on first use."""

    def __init__(self, dataset: Any, computed: int, reused: int, failed: int, wall_time: float,
                 files: Dict[str, str], first_failure: str = "", out: Optional[Path] = None):
        self._dataset = dataset  # xarray.Dataset, or None: loaded from ``out`` when asked for
        self._out = out
        self.computed, self.reused, self.failed = computed, reused, failed
        self.wall_time, self.files, self.first_failure = wall_time, files, first_failure

    @property
    def dataset(self) -> Any:
        if self._dataset is None and self._out is not None:
            from .dataset import load_dataset

            self._dataset = load_dataset(self._out)
        return self._dataset

    def __repr__(self) -> str:
        return (f"SweepOutcome(computed={self.computed}, reused={self.reused}, failed={self.failed}, "
                f"wall_time={self.wall_time:.3g}, files={self.files!r})")


def require_sweep_dependencies() -> None:
    """Sweeps need the optional ``dask[distributed]`` and ``xarray`` (``pip install 'drillstring[sweep]'``)."""
    from importlib.util import find_spec

    missing = []
    # found, not imported: a resume with nothing to run needs no dask. Top-level names only, since
    # find_spec("dask.distributed") imports dask to look inside it (a third of such a resume's time);
    # dask.distributed is the distributed package.
    for mod, packages in (("xarray", ("xarray",)), ("dask.distributed", ("dask", "distributed"))):
        if any(find_spec(name) is None for name in packages):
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
    callable ``(done, total)``. With a ``linear_boundary``, the linear analysis of every point and of the
    ``linear_resolution``² grid of the boundary runs in batches on the same cluster (:mod:`.linear`) and is
    kept in ``out/linear.json``, so a resumed sweep recomputes none of it either. With nothing to compute, a
    dataset and map that ``out/outputs.json`` shows to be current are left as they are (:mod:`.outputs`).
    """
    t0 = time.perf_counter()
    require_sweep_dependencies()
    out = Path(out)
    if not serial and client is None and scheduler is None and not (isinstance(workers, int) and workers >= 1):
        raise ValueError(f"workers: must be an integer >= 1, got {workers!r}")
    prepare_out(sweep, out)
    with_linear = sweep.linear_boundary != "none" and bool(linear_resolution)
    drawn = plot and len(sweep.axes) == 2
    grid = linear_resolution if drawn else 0  # the boundary grid is drawn on the map only
    boundary = grid if with_linear else 0  # the boundary grid of the map, in OUT/linear.json
    done = read_points(sweep, out)
    todo = [i for i in sweep.points() if i not in done or (retry_failed and done[i].get("status") != "ok")]
    reused = len(sweep.points()) - len(todo)
    total = len(todo)
    report = _progress(progress, total)
    finished = 0

    def store(idx, result):
        nonlocal finished
        doc = {"index": list(idx), "overrides": sweep.overrides(idx), **result}
        write_json(point_path(out, idx), doc)
        finished += 1
        report(finished, total)

    if not todo:
        # nothing to simulate: when the dataset and the map on disk are those of these points and linear
        # results, they stay as they are (no xarray, no matplotlib, no cluster)
        stored = read_linear(sweep, out) if with_linear else None
        if stored is None or not missing_linear(sweep, stored, grid):
            files = current_outputs(out, outputs_key(sweep, done, stored, boundary, drawn))
            if files is not None:
                return SweepOutcome(None, 0, reused, _failed(done), time.perf_counter() - t0, files,
                                    _first_failure(sweep, done), out=out)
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
                # the linear analysis (points and boundary grid) in chunks on the same workers
                linear = submit_linear(client, sweep, out, grid, base) if with_linear else None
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
                try:
                    collect_linear(sweep, out, grid, linear)
                except Exception:  # noqa: BLE001
                    pass  # a chunk lost on the cluster: assemble computes it here (and raises if it fails again)
            finally:
                if owned_client:
                    client.close()
                    if own is not None:
                        own.close()
    closer = getattr(report, "close", None)
    if closer:
        closer()
    ds = assemble(sweep, out, linear_resolution=linear_resolution if with_linear else 0)
    files = save_dataset(ds, out)
    if drawn:
        files["map"] = str(plot_map(sweep, ds, out / "map.png", linear_resolution, out=out))
    # the key from the files as a resume reads them
    points = read_points(sweep, out)
    record_outputs(out, outputs_key(sweep, points, read_linear(sweep, out) if with_linear else None, boundary, drawn),
                   files)
    failed = int(np.sum(ds["status"].values == "failed"))
    return SweepOutcome(ds, total, reused, failed, time.perf_counter() - t0, files, _first_failure(sweep, points))


def _failed(done: Dict[Tuple[int, ...], dict]) -> int:
    """The points recorded as failed (a point file without a status counts as failed, as in assemble)."""
    return sum(1 for doc in done.values() if doc.get("status", "failed") == "failed")


def _first_failure(sweep: Sweep, done: Dict[Tuple[int, ...], dict]) -> str:
    """The error of the first failed point in grid order ("" if none)."""
    for idx in sweep.points():
        doc = done.get(idx)
        if doc is not None and doc.get("status", "failed") == "failed":
            return str(doc.get("error", ""))
    return ""


def _progress(progress, total):
    if callable(progress):
        return progress
    if not progress or total == 0:
        return lambda done, total: None
    from ..progress import ProgressBar

    bar = ProgressBar(stream=sys.stderr, force=True, label=f"sweep ({total} points)")

    def report(done, total_, bar=bar):
        bar(done / total_)

    report.close = bar.close
    return report
