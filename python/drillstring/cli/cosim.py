"""``drillstring cosim SYSTEM.toml``: runs a co-simulation system file (``drillstring.cosim.load_system``)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

DESCRIPTION = """\
Run FMUs (FMI 2.0 / 3.0 Co-Simulation, mixed) and drillstring controllers together with a fixed-step
master (Gauss-Seidel or Jacobi), connected by variable name, as described by a TOML system file
(see drillstring.cosim.load_system for the format). Writes the recorded variables as CSV (String and
Binary outputs are not written). An FMU that asks to end the run early ends it with a note and exit
status 0; a failure exits 1 and writes the points computed before it.

    drillstring cosim system.toml --output cosim.csv
"""


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("cosim", help="co-simulate FMUs and controllers from a system file",
                              description=DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("system", type=Path, help="system file (TOML)")
    p.add_argument("--output", "-o", type=Path, default=None,
                   help="CSV of the recorded variables (default: [simulation] output of the file, else none)")
    p.add_argument("--algorithm", choices=("gauss-seidel", "jacobi"), default=None,
                   help="override [simulation] algorithm")
    p.add_argument("--quiet", "-q", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..cosim import CosimError, load_system

    system, sim = load_system(args.system)
    output = args.output if args.output is not None else sim.pop("output", None)
    sim.pop("output", None)
    if args.algorithm:
        sim["algorithm"] = args.algorithm
    try:
        res = system.simulate(progress=not args.quiet, **sim)
    except CosimError as e:
        print(f"drillstring: co-simulation stopped: {e}", file=sys.stderr)
        if output and e.result is not None:
            e.result.to_csv(output)
            print(f"drillstring: wrote the {e.result.samples} points before the failure to {output}", file=sys.stderr)
        return 1
    if output:
        res.to_csv(output)
    if res.stopped_by:
        print(f"note: {res.stopped_by} asked to end the simulation ({res.stop_reason}); "
              f"the result ends at t = {res.time[-1]:.9g} s", file=sys.stderr)
    print(f"co-simulated {len(system.components)} components to t = {res.time[-1]:.6g} s in {res.wall_time:.3g} s "
          f"({res.algorithm}, step {res.step:g} s, {len(res.time)} points)" + (f"; wrote {output}" if output else ""))
    return 0
