"""The same simulation sweep on 1 and 2 local Dask workers (and serially): wall times and speed-up.

    python benchmarks/bench_sweep.py [--points 16] [--cell-length 2.0] [--t-end 60]

Sweep: seed-002 case (examples/saldivar_mondie.toml), W × Ω grid, stick-slip severity per point. Every run
writes into a fresh temporary directory, so nothing is reused from disk. The LocalCluster start-up is
reported separately from the sweep itself (a long-lived cluster pays it once).
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import tempfile
import time
from pathlib import Path

import numpy as np

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def make_sweep(points: int, cell_length: float, t_end: float):
    from drillstring.sweep import sweep_from_dict

    n_w = int(math.floor(math.sqrt(points)))
    n_o = int(math.ceil(points / n_w))
    doc = {"sweep": {"name": "bench", "base": str(EXAMPLES / "saldivar_mondie.toml"), "t_end": t_end,
                     "analysis_window": [t_end / 2, t_end], "metrics": ["stick_slip_severity", "bit_stuck_fraction"],
                     "set": {"solver.cell_length": cell_length},
                     "axes": [{"name": "bit.weight_on_bit", "start": 40e3, "stop": 110e3, "num": n_w},
                              {"name": "topdrive.speed_command", "start": 6.0, "stop": 20.0, "num": n_o}]}}
    return sweep_from_dict(doc)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--points", type=int, default=16)
    ap.add_argument("--cell-length", type=float, default=0.5, help="solver.cell_length [m] (smaller: costlier points)")
    ap.add_argument("--t-end", type=float, default=60.0)
    args = ap.parse_args()

    from dask.distributed import Client, LocalCluster

    from drillstring.sweep import run_sweep

    sweep = make_sweep(args.points, args.cell_length, args.t_end)
    n = len(sweep.points())
    print(f"load average before: {', '.join(f'{x:.2f}' for x in os.getloadavg())} on {os.cpu_count()} CPUs")
    print(f"sweep: {n} points, seed-002 case, cell {args.cell_length:g} m, t_end {args.t_end:g} s; "
          f"{platform.processor() or platform.machine()}, python {platform.python_version()}")
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        serial = run_sweep(sweep, Path(tmp) / "serial", serial=True, plot=False)
        results["serial"] = time.perf_counter() - t0
        per_point = float(np.nanmean(serial.dataset["wall_time"].values))
        print(f"serial (in process):  {results['serial']:7.2f} s   ({per_point * 1e3:.0f} ms per point)")
        for workers in (1, 2):
            t0 = time.perf_counter()
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0")
            client = Client(cluster)
            startup = time.perf_counter() - t0
            t1 = time.perf_counter()
            out = run_sweep(sweep, Path(tmp) / f"w{workers}", client=client, plot=False)
            results[workers] = time.perf_counter() - t1
            client.close()
            cluster.close()
            same = all(np.array_equal(out.dataset[m].values, serial.dataset[m].values, equal_nan=True)
                       for m in sweep.metrics)
            print(f"LocalCluster {workers} worker{'s' if workers > 1 else ' '}: {results[workers]:7.2f} s   "
                  f"(+{startup:.1f} s cluster start-up; results identical to serial: {same})")
    print(f"speed-up 2 vs 1 workers: {results[1] / results[2]:.2f}x; load average now "
          f"{', '.join(f'{x:.2f}' for x in os.getloadavg())} on {os.cpu_count()} CPUs (other load skews the figures)")


if __name__ == "__main__":
    main()
