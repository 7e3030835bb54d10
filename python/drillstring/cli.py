"""The ``drillstring`` command line.

Subcommands register themselves through ``add_subparser(subparsers)``: each adds its parser and sets
``func`` (``func(args) -> int | None``, the exit code) with ``parser.set_defaults(func=...)``. Modules of
other parts of the package (``drillstring.fmu_cli`` provides ``fmu export``) plug in the same way when
they are importable. Errors the user can fix (bad case file, unknown name, out-of-range value, bad
path) print one line ``drillstring: error: ...`` and exit with code 2, never a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import sys
import time
from pathlib import Path
from typing import List, Optional

EXIT_USAGE = 2

# Modules of other owners that may add subcommands; absent modules are skipped.
PLUGIN_MODULES = ("drillstring.fmu_cli", "drillstring.cosim_cli", "drillstring.map_cli")

DESCRIPTION = """\
Drill-string torsional dynamics: an exact wave solver (C++) for stick-slip studies.

Run a case file and get its time series, an overview figure and a summary:
    drillstring simulate examples/saldivar_mondie.toml --out out/sm

List the variables (inputs, outputs, parameters) with units, defaults and ranges:
    drillstring variables

Every value is SI (rad/s, N.m, m, kg, s); figures show RPM and kN.m. Case files: docs/cases.md.
Each COMMAND explains its options with `drillstring COMMAND --help`.
"""


class UserError(Exception):
    """An error caused by the user's input: reported in one line, exit code 2."""


def _parse_assignment(text: str):
    name, sep, value = text.partition("=")
    name, value = name.strip(), value.strip()
    if not sep or not name or not value:
        raise UserError(f"--set expects NAME=VALUE, got {text!r}")
    try:
        return name, float(value)
    except ValueError:
        raise UserError(f"--set {name}: {value!r} is not a number") from None


# --- simulate -------------------------------------------------------------------------------------
def add_simulate(subparsers) -> None:
    p = subparsers.add_parser(
        "simulate", help="run a case file; write timeseries.csv, overview.png and summary.json",
        description="Run a TOML case (see docs/cases.md) and write into --out: timeseries.csv (time and "
                    "every input and output, SI units, header = variable names), overview.png (top and "
                    "bit speed in RPM, surface and bit torque, stick-slip severity), summary.json "
                    "(severity, stuck fraction, dt, cells, wall time, ...), case.toml (the case as run, "
                    "overrides applied) and, when the case asks for profiles, profiles.png/.npz.")
    p.add_argument("case", type=Path, help="case file (TOML), e.g. examples/saldivar_mondie.toml")
    p.add_argument("--out", type=Path, default=None, help="output directory (default: out/<case name>)")
    p.add_argument("--t-end", type=float, default=None, metavar="S", help="override the case's end time [s]")
    p.add_argument("--output-interval", type=float, default=None, metavar="S",
                   help="override the sample interval [s]")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="set a parameter or a constant input (SI units), e.g. --set bit.weight_on_bit=50e3; "
                        "repeatable")
    bar = p.add_mutually_exclusive_group()
    bar.add_argument("--progress", dest="progress", action="store_true", default=None,
                     help="always show the progress bar on stderr (default: only on a terminal)")
    bar.add_argument("--no-progress", dest="progress", action="store_false", help="never show it")
    p.add_argument("--no-plot", action="store_true", help="skip the figures")
    p.add_argument("--quiet", "-q", action="store_true", help="do not print the summary")
    p.set_defaults(func=run_simulate)


def run_simulate(args) -> int:
    import dataclasses

    from .case import load_case
    from .progress import ProgressBar

    case = load_case(args.case)
    overrides = dict(_parse_assignment(a) for a in args.set)
    if overrides:
        case = case.with_overrides(overrides)
    changes = {}
    if args.t_end is not None:
        changes["t_end"] = args.t_end
    if args.output_interval is not None:
        changes["output_interval"] = args.output_interval
    if changes:
        case = dataclasses.replace(case, **changes)
        # A shorter run keeps the part of the analysis window that it still covers.
        case = dataclasses.replace(case, analysis_window=case.window(),
                                   profile_times=[t for t in case.profile_times if t <= case.t_end]
                                   if case.profile_times is not None else None).validate()

    out = args.out if args.out is not None else Path("out") / case.name
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise UserError(f"cannot create output directory {out}: {e.strerror or e}") from None

    # --progress forces the bar, --no-progress hides it, neither: on a terminal only.
    bar = ProgressBar(case.t_end, enabled=args.progress)
    start = time.perf_counter()
    try:
        result = case.run(progress=bar)
    finally:
        bar.close()
    wall = time.perf_counter() - start

    window = case.window()
    summary = result.summary(window)
    record = {"case": case.name, "source": case.source, "case_file": str(args.case), "t_end": case.t_end,
              "output_interval": case.output_interval, **summary, "wall_time": wall,
              "real_time_factor": case.t_end / wall if wall > 0 else None,
              "overrides": overrides, "units": {"speed": "rad/s (and _rpm: RPM)", "torque": "N.m", "time": "s"}}
    result.to_csv(out / "timeseries.csv")
    (out / "summary.json").write_text(json.dumps(record, indent=2) + "\n", encoding="utf-8")
    case.save(out / "case.toml")
    written = ["timeseries.csv", "summary.json", "case.toml"]
    if not args.no_plot:
        from . import plots

        plots.overview(result, out / "overview.png", title=case.name, window=window, summary=summary)
        written.append("overview.png")
        if result.profiles is not None and len(result.profiles.times):
            plots.profiles(result, out / "profiles.png", title=f"{case.name}: profiles along the string")
            written.append("profiles.png")
    if result.profiles is not None:
        import numpy as np

        p = result.profiles
        np.savez(out / "profiles.npz", times=p.times, depth=p.depth, speed=p.speed, torque=p.torque)
        written.append("profiles.npz")
    if not args.quiet:
        sev = summary.get("stick_slip_severity")
        sev_text = f"{sev:.3f}" if sev is not None else "n/a"
        print(f"{case.name}: stick-slip severity {sev_text}, bit stuck {100 * summary['bit_stuck_fraction']:.1f} %, "
              f"mean bit speed {summary['bit_speed_mean_rpm']:.1f} RPM over {summary['window'][0]:g}-"
              f"{summary['window'][1]:g} s")
        print(f"  {summary['cells']} cells, dt = {summary['dt'] * 1e3:.3f} ms, {case.t_end:g} s simulated in "
              f"{wall:.2f} s; wrote {', '.join(written)} to {out}")
    return 0


# --- variables ------------------------------------------------------------------------------------
def add_variables(subparsers) -> None:
    p = subparsers.add_parser("variables", help="print the variable table (names, units, defaults, ranges)",
                              description="Print every input, output and parameter with its unit, default "
                                          "(start value) and allowed range. These names are the same in "
                                          "Python, in case files and in the FMU.")
    p.add_argument("--causality", choices=["input", "output", "parameter"], default=None,
                   help="only this kind of variable")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run_variables)


def run_variables(args) -> int:
    import dataclasses
    import math

    from .table import variables

    rows = variables(args.causality)
    if args.json:
        def clean(x):
            return None if isinstance(x, float) and not math.isfinite(x) else x
        print(json.dumps([{k: clean(v) for k, v in dataclasses.asdict(r).items()} for r in rows], indent=2))
        return 0
    name_w = max(len(r.name) for r in rows)
    unit_w = max([4] + [len(r.unit) for r in rows])
    for kind in ("input", "output", "parameter"):
        group = [r for r in rows if r.causality == kind]
        if not group:
            continue
        print(f"{kind}s:")
        if kind == "parameter":
            print(f"  {'name':<{name_w}}  {'unit':<{unit_w}}  {'default':>9}  {'range':<16}  description")
        for r in group:
            if r.causality == "parameter":
                default = f"{int(r.start)}" if r.type == "Integer" else f"{r.start:g}"
                print(f"  {r.name:<{name_w}}  {r.unit or '-':<{unit_w}}  {default:>9}  {r.range_text:<16}  "
                      f"{r.description}")
            else:
                print(f"  {r.name:<{name_w}}  {r.unit or '-':<{unit_w}}  {r.description}")
        print()
    return 0


# --- entry point ----------------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    from . import __version__

    parser = argparse.ArgumentParser(prog="drillstring", description=DESCRIPTION,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"drillstring {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    add_simulate(subparsers)
    add_variables(subparsers)
    for module in PLUGIN_MODULES:
        try:
            plugin = importlib.import_module(module)
        except ModuleNotFoundError as e:
            if e.name != module:  # the plugin exists but is broken: that is a bug to see, not to hide
                raise
            continue
        plugin.add_subparser(subparsers)
    return parser


def main(argv: Optional[List[str]] = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "func", None) is None:
        parser.print_help()
        return EXIT_USAGE
    try:
        code = args.func(args)
    except BrokenPipeError:
        # stdout closed early (e.g. piped into `head`): the results are written; stay quiet.
        sys.stdout = open(os.devnull, "w")
        return 1
    except (UserError, ValueError, OSError) as e:
        # ValueError covers CaseError, UnknownNameError and the core's parameter errors, which all name
        # what is wrong; OSError covers unwritable outputs.
        message = str(e) or type(e).__name__
        print(f"drillstring: error: {message}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("drillstring: interrupted", file=sys.stderr)
        return 130
    return int(code or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
