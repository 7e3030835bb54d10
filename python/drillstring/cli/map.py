"""``drillstring map SWEEP.toml --out DIR``: a stability map from many simulations, on Dask (docs/analysis.md)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .errors import default_out_dir

DESCRIPTION = """\
Run a sweep (a [sweep] table over a base case file; docs/analysis.md) and write into --out:
points/*.json (one file per finished point: metrics or the error), sweep.nc (or sweep.npz + sweep.json
without a netCDF backend; an xarray Dataset), map.png (heat map with the linear stability boundary),
linear.json (the linear results), outputs.json (what the dataset and map were made from), base_case.toml
and summary.json. Points already in --out are not recomputed, so an interrupted sweep resumes where it
stopped, and a rerun with nothing new to compute leaves the dataset and map as they are. By default the
points run on a local Dask cluster of --workers processes; --scheduler tcp://host:8786 sends them to an
existing cluster instead. Example:

    drillstring map examples/sweeps/saldivar_mondie_sweep.toml --out out/sm_map
"""


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("map", help="stability map from a sweep of simulations (Dask), with the linear boundary",
                              description=DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("sweep", type=Path, help="sweep file (TOML with a [sweep] table)")
    p.add_argument("--out", "-o", type=Path, default=None, help="output directory (default: out/<sweep name>)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="address of a running dask scheduler, e.g. tcp://host:8786 (default: a local cluster)")
    p.add_argument("--workers", type=int, default=2, help="processes of the local cluster (default: 2)")
    p.add_argument("--serial", action="store_true", help="run the points in this process, without Dask")
    p.add_argument("--retry-failed", action="store_true", help="recompute points recorded as failed")
    p.add_argument("--linear-resolution", type=int, default=24,
                   help="grid per axis for the linear stability boundary on the map (default: 24)")
    bar = p.add_mutually_exclusive_group()
    bar.add_argument("--progress", dest="progress", action="store_true", default=None, help="always draw the bar")
    bar.add_argument("--no-progress", dest="progress", action="store_false", help="never draw the bar")
    p.add_argument("--no-plot", action="store_true", help="do not write map.png")
    p.add_argument("-q", "--quiet", action="store_true", help="print nothing on success")
    p.set_defaults(func=run_map)


def run_map(args: argparse.Namespace) -> int:
    from ..sweep import load_sweep, run_sweep

    if args.workers < 1:
        raise ValueError(f"--workers: must be >= 1, got {args.workers}")
    if args.linear_resolution < 2:
        raise ValueError(f"--linear-resolution: must be >= 2, got {args.linear_resolution}")
    sweep = load_sweep(args.sweep)
    out = args.out if args.out is not None else default_out_dir(sweep.name)
    progress = sys.stderr.isatty() if args.progress is None else args.progress
    res = run_sweep(sweep, out, scheduler=args.scheduler, workers=args.workers, serial=args.serial,
                    progress=progress, retry_failed=args.retry_failed, plot=not args.no_plot,
                    linear_resolution=args.linear_resolution)
    summary = {"sweep": sweep.name, "points": len(sweep.points()), "computed": res.computed, "reused": res.reused,
               "failed": res.failed, "wall_time": res.wall_time, "files": res.files,
               "executor": ("nothing computed" if res.computed == 0 else "serial" if args.serial
                            else (args.scheduler or f"LocalCluster({args.workers})"))}
    (Path(out) / "summary.json").write_text(json.dumps(summary, indent=1))
    if not args.quiet:
        print(f"{sweep.name}: {summary['points']} points ({res.computed} computed, {res.reused} already on disk, "
              f"{res.failed} failed) in {res.wall_time:.1f} s"
              + ("" if res.computed == 0 else f" on {summary['executor']}"))
        for k, v in res.files.items():
            print(f"  {k}: {v}")
        if res.failed:
            print(f"  first failure: {res.first_failure}")
    return 0
