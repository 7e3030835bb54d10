"""Simulation sweeps (stability maps from many runs), serial or on Dask (``dask.distributed``).

Modules: :mod:`.spec` (the sweep file: ``Sweep``, ``Axis``, ``load_sweep``), :mod:`.point` (one point:
``evaluate_point`` and the metrics), :mod:`.store` (the point files), :mod:`.runner` (``run_sweep``),
:mod:`.dataset` (the xarray Dataset: ``assemble``, ``save_dataset``, ``load_dataset``), :mod:`.plot`
(``plot_map``), :mod:`.linear` (the linear analysis of the points and the boundary, ``OUT/linear.json``) and
:mod:`.outputs` (whether the dataset and map in ``OUT`` are current, ``OUT/outputs.json``).

A sweep is a base case (a case file, docs/cases.md) and a grid over any number of axes, each a
parameter or a constant input of the variable table. Every point is one simulation; its metrics are
written to ``OUT/points/<i>_<j>....json`` as soon as it finishes, so an interrupted sweep resumes with
only the missing points, and a point that raises is recorded with its error (``status = "failed"``)
without affecting the others. The assembled results are an ``xarray.Dataset`` (one dimension per axis,
one variable per metric, plus ``status``, ``error`` and, when asked, the linear growth rate), written to
``OUT/sweep.nc`` when xarray has a netCDF backend, else to ``OUT/sweep.npz`` + ``OUT/sweep.json``
(see :func:`save_dataset` / :func:`load_dataset`). ``OUT/map.png`` is a heat map of one metric with the
linear stability boundary drawn on it.

The sweep file format is in :mod:`.spec` and docs/analysis.md.
"""

from .dataset import assemble, linear_growth, load_dataset, save_dataset
from .plot import linear_boundary_grid, plot_map
from .point import METRICS, constant_input, evaluate_point
from .point import _metric_functions  # noqa: F401  (importable here as in 0.1.0; tests use it)
from .runner import SweepOutcome, require_sweep_dependencies, run_sweep
from .spec import AXIS_KEYS, LINEAR, STARTS, SWEEP_KEYS, Axis, Sweep, load_sweep, sweep_from_dict
from .store import point_path, read_points

__all__ = ["AXIS_KEYS", "Axis", "LINEAR", "METRICS", "STARTS", "SWEEP_KEYS", "Sweep", "SweepOutcome", "assemble",
           "constant_input", "evaluate_point", "linear_boundary_grid", "linear_growth", "load_dataset",
           "load_sweep", "plot_map", "point_path", "read_points", "require_sweep_dependencies", "run_sweep",
           "save_dataset", "sweep_from_dict"]
