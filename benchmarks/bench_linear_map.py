"""The frequency-domain analysis of a stability map: the linear boundary and a resumed sweep. Not a timed test.

For ``examples/sweeps/saldivar_mondie_linear_sweep.toml`` (seed 002, 9 × 11 points, velocity-weakening bit)
this prints, each as the minimum over ``--repeats`` (wall time and CPU time; the machine may be shared, and
the minimum is the least disturbed figure):

  * the linear boundary of the map: the growth rate of the linearisation on the 24 × 24 grid, all points in
    one batched root search in this process (the CLI splits it into chunks on the sweep's Dask workers);
  * the linear analysis of the 99 sweep points;
  * ``drillstring map`` resumed with every point and the linear results already on disk (a new process,
    interpreter start-up and imports included; CPU time of the child): the dataset and the map on disk are
    current (``outputs.json``), so they are left as they are;
  * the same resume with the dataset and the map made again (``outputs.json`` removed first);
  * the import of the modules a resume may need, each in a fresh interpreter (CPU time above that of an
    empty one): what a resume that made the dataset and the map again would spend on imports alone.

Targets reported against (not asserted): linear boundary <= 2 s, resumed sweep <= 3 s. The one-at-a-time
analysis this replaced took 59 of 65 s of the map (the Δ evaluated 162,715 times from Python).

    python benchmarks/bench_linear_map.py [--repeats 3] [--resolution 24] [--skip-resume]
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SWEEP = ROOT / "examples" / "sweeps" / "saldivar_mondie_linear_sweep.toml"
TARGET_BOUNDARY_S = 2.0
TARGET_RESUME_S = 3.0


def _best(fn, repeats):
    wall = cpu = float("inf")
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall, cpu = min(wall, time.perf_counter() - t0), min(cpu, time.process_time() - c0)
    return wall, cpu


def _child(cmd):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--resolution", type=int, default=24)
    ap.add_argument("--skip-resume", action="store_true", help="do not run the (long) first sweep for the resume")
    args = ap.parse_args(argv)

    from drillstring.sweep import load_sweep
    from drillstring.sweep.linear import linear_growths
    from drillstring.sweep.plot import linear_boundary_grid

    sweep = load_sweep(SWEEP)
    print(f"load avg : {' '.join(f'{x:.2f}' for x in os.getloadavg())} on {os.cpu_count()} CPUs")
    print(f"sweep    : {SWEEP.relative_to(ROOT)} ({len(sweep.points())} points)")
    r = args.resolution
    wall, cpu = _best(lambda: linear_boundary_grid(sweep, r), args.repeats)
    verdict = "met" if min(wall, cpu) <= TARGET_BOUNDARY_S else "MISSED"
    print(f"linear boundary ({r} x {r} = {r * r} points, one batch): wall {wall:6.2f} s, CPU {cpu:6.2f} s"
          f"   target <= {TARGET_BOUNDARY_S:g} s -> {verdict} (CPU; wall on a quiet machine)")
    wall, cpu = _best(lambda: linear_growths(sweep.base, [sweep.overrides(i) for i in sweep.points()]), args.repeats)
    print(f"linear analysis of the {len(sweep.points())} sweep points:       wall {wall:6.2f} s, CPU {cpu:6.2f} s")
    if args.skip_resume:
        return
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "drillstring", "map", str(SWEEP), "--out", str(Path(tmp) / "map"), "--no-progress",
               "-q"]
        wall, cpu = _child(cmd)
        print(f"drillstring map, first run (simulations + linear, 2 workers): wall {wall:6.1f} s")
        runs = [_child(cmd) for _ in range(args.repeats)]
        wall, cpu = min(w for w, _ in runs), min(c for _, c in runs)
        verdict = "met" if min(wall, cpu) <= TARGET_RESUME_S else "MISSED"
        print(f"drillstring map, resumed (nothing to compute): wall {wall:6.2f} s, CPU {cpu:6.2f} s"
              f"   target <= {TARGET_RESUME_S:g} s -> {verdict} (CPU; wall on a quiet machine)")
        stamp = Path(tmp) / "map" / "outputs.json"
        runs = []
        for _ in range(args.repeats):
            if stamp.exists():
                stamp.unlink()
            runs.append(_child(cmd))
        wall, cpu = min(w for w, _ in runs), min(c for _, c in runs)
        print(f"drillstring map, resumed, dataset and map made again: wall {wall:6.2f} s, CPU {cpu:6.2f} s")
    empty = min(_child([sys.executable, "-c", "pass"])[1] for _ in range(args.repeats))
    for mod in ("drillstring.sweep", "xarray", "dask.distributed", "matplotlib.pyplot"):
        cpu = min(_child([sys.executable, "-c", f"import {mod}"])[1] for _ in range(args.repeats)) - empty
        print(f"import {mod:<18}: CPU {cpu:5.2f} s")
    print(f"load avg : {' '.join(f'{x:.2f}' for x in os.getloadavg())} (after)")


if __name__ == "__main__":
    main()
