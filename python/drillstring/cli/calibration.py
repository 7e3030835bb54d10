"""``drillstring replay`` and ``drillstring calibrate``: rig records against the model (docs/estimation.md).

``add_parser(subparsers)`` adds both commands; each sets ``func(args) -> int``. Errors the user can fix
print one line ``drillstring: error: ...`` and return 2.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Dict, List, Optional, Tuple

from .errors import EXIT_USAGE, UserError


def _fail(message: str) -> int:
    print(f"drillstring: error: {message}", file=sys.stderr)
    return EXIT_USAGE


def _mapping(items: List[str], option: str) -> Dict[str, str]:
    out = {}
    for text in items:
        for part in text.split(","):
            key, sep, value = part.partition("=")
            if not sep or not key.strip() or not value.strip():
                raise UserError(f"{option} expects NAME=VALUE[,NAME=VALUE...], got {text!r}")
            out[key.strip()] = value.strip()
    return out


def _add_data_options(p) -> None:
    p.add_argument("case", type=Path, help="case file (TOML) with the string and the parameters")
    p.add_argument("data", type=Path, help="rig record: CSV (header 'NAME [unit]') or LAS 2.0 (.las)")
    p.add_argument("--map", action="append", default=[], metavar="MNEMONIC=NAME",
                   help="map a column of the file to a variable name, "
                        "e.g. --map SRPM=topdrive.speed,STOR=topdrive.torque")
    p.add_argument("--unit", action="append", default=[], metavar="COLUMN=UNIT",
                   help="give or override a column's unit, e.g. --unit STOR=kft.lbf")
    p.add_argument("--delay", action="append", default=[], metavar="NAME=SECONDS",
                   help="a channel's known delay, removed before use, e.g. --delay topdrive.torque=0.2")
    p.add_argument("--drive", default="topdrive.speed", metavar="NAME[,NAME...]",
                   help="channels that drive the model (default topdrive.speed: prescribed top speed)")
    p.add_argument("--out", type=Path, required=True, help="output directory")
    p.add_argument("--no-plot", action="store_true", help="skip the figures")
    p.add_argument("--quiet", "-q", action="store_true", help="print nothing on success")


def _window(text: Optional[str]) -> Optional[Tuple[float, float]]:
    if text is None:
        return None
    parts = text.split(",")
    try:
        a, b = (float(x) for x in parts)
    except ValueError:
        raise UserError(f"--window expects T0,T1 in seconds, got {text!r}") from None
    return a, b


def _load(args):
    from .. import load_case
    from ..data import load

    case = load_case(args.case)
    data = load(args.data, columns=_mapping(args.map, "--map") or None, units=_mapping(args.unit, "--unit") or None)
    delays = {}
    for name, value in _mapping(args.delay, "--delay").items():
        try:
            delays[name] = float(value)
        except ValueError:
            raise UserError(f"--delay {name}: {value!r} is not a number of seconds") from None
    if delays:
        try:
            data = data.shifted(delays)
        except KeyError as e:
            raise UserError(f"--delay: {e.args[0]}") from None
    return case, data


def _guard(run, args) -> int:
    try:
        return run(args)
    except UserError as e:
        return _fail(str(e))
    except KeyError as e:
        return _fail(str(e.args[0]) if e.args else str(e))
    except ValueError as e:  # CaseError, DataError, UnknownNameError and range errors are ValueErrors
        return _fail(str(e))
    except OSError as e:
        return _fail(f"{getattr(e, 'filename', '') or ''}: {e.strerror or e}")


def add_parser(subparsers) -> None:
    add_replay_parser(subparsers)
    add_calibrate_parser(subparsers)


# --- replay ---------------------------------------------------------------------------------------
def add_replay_parser(subparsers) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "replay", help="drive the model with measured signals and compare (replay.csv, replay.png, replay.json)",
        description="Drive CASE with the measured channels of DATA (--drive) and compare the model's outputs with "
                    "the measured ones (--compare). Writes into --out: replay.csv (channel, time, measured, "
                    "simulated, unit), replay.json (RMS misfit, noise level, stick-slip severity and the "
                    "start-up/plateau features of both) and replay.png (the overlay). See docs/estimation.md.")
    _add_data_options(p)
    p.add_argument("--compare", default="topdrive.torque", metavar="NAME[,NAME...]",
                   help="outputs to compare with the measurement (default topdrive.torque)")
    p.add_argument("--window", default=None, metavar="T0,T1", help="compare only inside [T0, T1] s")
    p.set_defaults(func=lambda args: _guard(run_replay, args))
    return p


def run_replay(args) -> int:
    from ..calibration.replay import replay

    case, data = _load(args)
    rep = replay(case, data, drive=args.drive, compare=args.compare, window=_window(args.window))
    files = rep.write(args.out, plot=not args.no_plot)
    if not args.quiet:
        for n, c in rep.comparisons.items():
            print(f"{n}: rms misfit {c.rms:.6g} ({c.rms_relative * 100:.3g} %), measurement noise {c.noise_rms:.6g}")
        print("wrote " + ", ".join(files.values()))
    return 0


# --- calibrate ------------------------------------------------------------------------------------
def add_calibrate_parser(subparsers) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "calibrate", help="fit parameters to a rig record (calibration.json, fitted_case.toml, figures)",
        description="Fit parameters of CASE (--fit, any real parameter of `drillstring variables`) to the measured "
                    "--target channels of DATA while the --drive channels drive the model. The default objective "
                    "compares phase-free features (start-up peaks, plateau mean torque, oscillation amplitude and "
                    "period, stuck fraction; on a stick-slip stretch the break-away torque, the slip trough and "
                    "the cycle mean) that stay well posed for chaotic stick-slip; --objective trace "
                    "compares point by point (short deterministic windows only). Writes calibration.json (values, "
                    "standard deviations, identified or not, misfit, evaluations), fitted_case.toml, fit.png and "
                    "misfit.png into --out. See docs/estimation.md.")
    _add_data_options(p)
    p.add_argument("--fit", required=True, metavar="NAME[=LO:HI][,...]",
                   help="parameters to fit, optionally with bounds, e.g. "
                        "side_friction.dynamic_coefficient=0.1:0.5,damping.viscous")
    p.add_argument("--window", default=None, metavar="T0,T1", help="part of the record to fit [s] (default: all)")
    p.add_argument("--target", default="topdrive.torque", metavar="NAME[,NAME...]",
                   help="measured outputs to fit (default topdrive.torque; add bit.speed for a downhole channel)")
    p.add_argument("--objective", choices=("features", "trace"), default="features")
    p.add_argument("--method", choices=("auto", "least_squares", "global", "staged"), default="auto",
                   help="staged (plateaus, then a scan of each parameter, then Gauss-Newton on a central design: "
                        "for a record with stick-slip), bounded least squares, or differential evolution then "
                        "least squares; auto (default): staged when the record sticks and slips, else least "
                        "squares")
    p.add_argument("--realisations", type=int, default=None, metavar="N",
                   help="runs per candidate on drives dithered within their resolution, pooled (default 3 when "
                        "the record sticks and slips, else 1)")
    p.add_argument("--max-evaluations", type=int, default=200, metavar="N", help="simulation budget (default 200)")
    p.add_argument("--profile-points", type=int, default=7, metavar="N",
                   help="points of the misfit profile along each parameter for misfit.png (default 7; 0: none)")
    p.add_argument("--scheduler", default=None, metavar="ADDR", help="Dask scheduler address (default: a LocalCluster)")
    p.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    p.add_argument("--serial", action="store_true", help="run the candidates in this process (no Dask)")
    p.set_defaults(func=lambda args: _guard(run_calibrate, args))
    return p


def _fit_option(text: str) -> Tuple[List[str], Dict[str, Tuple[float, float]]]:
    names, bounds = [], {}
    for part in (s.strip() for s in text.split(",")):
        if not part:
            continue
        name, sep, rng = part.partition("=")
        names.append(name.strip())
        if sep:
            lo, colon, hi = rng.partition(":")
            try:
                bounds[name.strip()] = (float(lo), float(hi))
            except ValueError:
                raise UserError(f"--fit {name}: bounds are LO:HI, got {rng!r}") from None
            if not colon:
                raise UserError(f"--fit {name}: bounds are LO:HI, got {rng!r}")
    if not names:
        raise UserError("--fit: give at least one parameter name")
    return names, bounds


def run_calibrate(args) -> int:
    from ..table import variable
    from ..calibration.calibrate import calibrate

    names, bounds = _fit_option(args.fit)
    if args.max_evaluations < 1:
        raise UserError(f"--max-evaluations: must be >= 1, got {args.max_evaluations}")
    if args.realisations is not None and args.realisations < 1:
        raise UserError(f"--realisations: must be >= 1, got {args.realisations}")
    case, data = _load(args)
    res = calibrate(case, data, names, window=_window(args.window), drive=args.drive, target=args.target,
                    objective=args.objective, method=args.method, bounds=bounds or None,
                    max_evaluations=args.max_evaluations, profile_points=max(args.profile_points, 0),
                    realisations=args.realisations,
                    serial=args.serial, scheduler=args.scheduler, workers=args.workers, progress=not args.quiet)
    files = res.write(args.out, plot=not args.no_plot)
    if not args.quiet:
        for p in res.parameters:
            tag = "" if res.identified(p.name) else "  NOT IDENTIFIED by this record"
            unit = "" if variable(p.name).unit in ("1", "") else " " + variable(p.name).unit
            print(f"{p.name} = {res.values[p.name]:.6g} ± {res.sigma[p.name]:.3g}{unit} (start {p.initial:.6g}){tag}")
        print(f"misfit {res.cost:.6g} (start {res.initial_cost:.6g}), {res.evaluations} simulations, "
              f"{res.wall_time:.1f} s")
        print("wrote " + ", ".join(files.values()))
    return 0
