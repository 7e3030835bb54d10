"""The linear analysis of a sweep: the linearisation's growth rate at every point and on the fine grid of
the map's stability boundary.

The points of one sweep share their string, so their characteristic functions are evaluated together by
the batched root finder (:func:`drillstring.analysis.stability.velocity_weakening_stabilities`). The work
is split into chunks that run on the sweep's Dask cluster beside the simulations (or in the process for a
serial sweep), and the results are kept in ``OUT/linear.json``: a resumed sweep reads them and
recomputes nothing.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from ..case import Case
from .point import constant_input
from .spec import Sweep
from .store import write_json

__all__ = ["LINEAR_FILE", "boundary_axes", "linear_growths", "linear_results", "missing_linear", "read_linear",
           "submit_linear", "collect_linear"]

LINEAR_FILE = "linear.json"
_FORMAT = "drillstring-sweep-linear-1"
_CHUNKS_PER_WORKER = 2  # chunks per worker: enough to balance two processes, few enough to batch well


def linear_growths(base: Case, overrides: Sequence[Dict[str, float]]) -> List[Tuple[float, int]]:
    """(rightmost real part, unstable count) of the linearisation at each point of ``base`` with
    ``overrides[k]`` set; (NaN, -1) where there is no steady rotation to linearise about. All points in
    one batched root search."""
    from ..analysis.stability import velocity_weakening_stabilities

    points: List[Any] = []
    where: List[int] = []
    for k, ov in enumerate(overrides):
        try:
            case = base.with_overrides(ov)
            points.append((case.parameters, constant_input(case, "topdrive.speed_command"),
                           constant_input(case, "bit.weight_on_bit"), case.sections))
            where.append(k)
        except ValueError:
            pass
    out: List[Tuple[float, int]] = [(math.nan, -1)] * len(overrides)
    for k, res in zip(where, velocity_weakening_stabilities(points)):
        if res is not None:
            out[k] = (float(res[0].growth_rate), int(res[0].unstable_count))
    return out


def boundary_axes(sweep: Sweep, resolution: int) -> Tuple[np.ndarray, np.ndarray]:
    """(x, y) of the fine grid of the boundary: ``resolution`` values over the span of the second and of
    the first axis."""
    ax_x, ax_y = sweep.axes[1], sweep.axes[0]
    return (np.linspace(min(ax_x.values), max(ax_x.values), resolution),
            np.linspace(min(ax_y.values), max(ax_y.values), resolution))


def _grid_overrides(sweep: Sweep, resolution: int) -> List[Dict[str, float]]:
    xs, ys = boundary_axes(sweep, resolution)
    ax_x, ax_y = sweep.axes[1], sweep.axes[0]
    return [{ax_y.name: float(y), ax_x.name: float(x)} for y in ys for x in xs]


def _key(index: Sequence[int]) -> str:
    return "_".join(str(i) for i in index)


def read_linear(sweep: Sweep, out: Path) -> Dict[str, Any]:
    """What ``OUT/linear.json`` holds for this sweep: {"points": {"i_j": [growth, count]}, "grids":
    {"<resolution>": [[growth per x] per y]}} (empty when absent, unreadable or of another analysis)."""
    path = Path(out) / LINEAR_FILE
    empty: Dict[str, Any] = {"points": {}, "grids": {}}
    if not path.exists():
        return empty
    try:
        doc = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return empty
    if (doc.get("format") != _FORMAT or doc.get("fingerprint") != sweep.fingerprint()
            or doc.get("linear_boundary") != sweep.linear_boundary):
        return empty
    return {"points": doc.get("points", {}), "grids": doc.get("grids", {})}


def missing_linear(sweep: Sweep, stored: Dict[str, Any], resolution: int):
    """The overrides still to compute, as (label, overrides) with label ("point", key) or ("grid", k)."""
    todo: List[Tuple[Tuple[str, Any], Dict[str, float]]] = []
    for idx in sweep.points():
        if _key(idx) not in stored["points"]:
            todo.append((("point", _key(idx)), sweep.overrides(idx)))
    if resolution and len(sweep.axes) == 2 and str(resolution) not in stored["grids"]:
        todo.extend((("grid", k), ov) for k, ov in enumerate(_grid_overrides(sweep, resolution)))
    return todo


def _chunks(items: list, n: int) -> List[list]:
    n = max(1, min(n, len(items)))
    return [items[i::n] for i in range(n)]


def _linear_chunk(base: Case, overrides: List[Dict[str, float]]) -> List[Tuple[float, int]]:
    return linear_growths(base, overrides)


def submit_linear(client, sweep: Sweep, out: Path, resolution: int, base=None) -> Optional[Tuple[list, list]]:
    """Submits the missing linear results (every point; the boundary grid of ``resolution``, none for 0) to
    ``client`` in chunks; returns (futures, labels per chunk) for :func:`collect_linear`, or None when
    nothing is missing."""
    todo = missing_linear(sweep, read_linear(sweep, out), resolution)
    if not todo:
        return None
    workers = max(1, len(client.nthreads()))
    parts = _chunks(todo, _CHUNKS_PER_WORKER * workers)
    futures = [client.submit(_linear_chunk, sweep.base if base is None else base, [ov for _, ov in part],
                             key=f"drillstring-linear-{sweep.fingerprint()}-{resolution}-{i}", pure=False)
               for i, part in enumerate(parts)]
    return futures, [[label for label, _ in part] for part in parts]


def _store(sweep: Sweep, out: Path, resolution: int, labels: list, results: list) -> None:
    stored = read_linear(sweep, out)
    grid: Dict[int, float] = {}
    for (kind, key), (g, n) in zip(labels, results):
        if kind == "point":
            stored["points"][key] = [g, n]
        else:
            grid[key] = g
    if grid:
        r = resolution
        stored["grids"][str(r)] = [[grid[i * r + j] for j in range(r)] for i in range(r)]
    write_json(Path(out) / LINEAR_FILE, {"format": _FORMAT, "fingerprint": sweep.fingerprint(),
                                         "linear_boundary": sweep.linear_boundary, **stored})


def collect_linear(sweep: Sweep, out: Path, resolution: int, submitted: Optional[Tuple[list, list]]) -> None:
    """Waits for the chunks of :func:`submit_linear` and stores their results in ``OUT/linear.json``."""
    if submitted is None:
        return
    futures, labels = submitted
    results = [fut.result() for fut in futures]
    _store(sweep, out, resolution, [lab for part in labels for lab in part], [r for part in results for r in part])


def linear_results(sweep: Sweep, out: Path, resolution: int = 0) -> Dict[str, Any]:
    """The stored linear results (see :func:`read_linear`), computing in this process what is missing: every
    point, and the boundary grid of ``resolution`` (none for 0) of a two-axis sweep."""
    todo = missing_linear(sweep, read_linear(sweep, out), resolution)
    if todo:
        _store(sweep, out, resolution, [label for label, _ in todo],
               linear_growths(sweep.base, [ov for _, ov in todo]))
    return read_linear(sweep, out)
