"""``drillstring fmu ...``: the FMU commands.

    drillstring fmu export --fmi-version {2,3} --output PATH [--model MODEL] [--platforms LIST]
        (MODEL: one of drillstring.fmu.MODELS)
    drillstring fmu compat --out DIR
"""

from __future__ import annotations

import argparse
from pathlib import Path

from .. import fmu

EXPORT_DESCRIPTION = """\
Write the DrillString FMU (FMI Co-Simulation) to PATH, for use in fmpy, the Open Simulation Platform
(libcosim) or any FMI importer. It holds self-contained binaries for every platform this installation
was built with (x86-64 Linux; x86-64 Windows and ARM Linux when their cross compilers were installed at
`pip install` time) and the C++ sources for any other; --platforms x86_64-linux writes a host-only FMU.
Its variables are the names of `drillstring variables`; FMI 2 and FMI 3 share them. Example:

    drillstring fmu export --fmi-version 2 --output DrillString.fmu
    python -c "import fmpy; print(fmpy.simulate_fmu('DrillString.fmu', stop_time=10.0,
        start_values={'topdrive.mode': 1, 'topdrive.speed_command': 10.0})[-1])"

--model TopDriveController writes the top-drive controllers (docs/controllers.md), --model WobController
the WOB law of seed 002, bit.weight_on_bit = wob.gain*|measured.bit_speed| + wob.floor (connect
DrillString bit.speed -> measured.bit_speed and bit.weight_on_bit -> bit.weight_on_bit), --model
AutoDriller the autodriller, hoist.velocity holding setpoint.weight_on_bit or setpoint.rate_of_penetration
with a surface-torque limit (connect DrillString hook.load, topdrive.torque, bit.depth to measured.* and
hoist.velocity -> hoist.velocity; docs/controllers.md).
"""


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """Registers ``fmu`` (with its ``export`` action) on the ``drillstring`` command's subparsers."""
    p = subparsers.add_parser(
        "fmu", help="export an FMU of drillstring (" + ", ".join(fmu.MODELS) + "; FMI 2.0 / 3.0 Co-Simulation)",
        description="The DrillString FMU: the same solver as `drillstring simulate`, as an FMI "
                    "Co-Simulation FMU (FMI 2.0 or 3.0).")
    actions = p.add_subparsers(dest="fmu_command", metavar="ACTION")
    e = actions.add_parser("export", help="write the FMU to a file",
                           description=EXPORT_DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter)
    e.add_argument("--fmi-version", type=int, choices=fmu.FMI_VERSIONS, default=2,
                   help="FMI version of the FMU (default: 2)")
    e.add_argument("--output", "-o", type=Path, required=True, metavar="PATH",
                   help="file to write (e.g. DrillString.fmu), or an existing directory")
    e.add_argument("--model", choices=fmu.MODELS, default="DrillString", help="model to export (default: DrillString)")
    e.add_argument("--platforms", metavar="LIST", default=None,
                   help="comma-separated platforms to put in: " + ", ".join(fmu.PLATFORMS) +
                        " (also linux64, win64); default: every one this installation has")
    e.set_defaults(func=run_export)
    c = actions.add_parser("compat", help="write the compatibility information of every FMU to a folder",
                           description="Writes, for every model and FMI version, a folder in the layout of the "
                                       "FMI cross-check: <fmi version>/cs/<platform>/drillstring/<version>/<Model>/ "
                                       "with <Model>.fmu, <Model>_ref.csv (a damped start-up, at most 10 "
                                       "variables), <Model>_in.csv (models with inputs), <Model>_ref.opt and "
                                       "ReadMe.md (docs/fmu.md).")
    c.add_argument("--out", type=Path, required=True, metavar="DIR", help="folder to write (created)")
    c.set_defaults(func=run_compat)

    def _help(args: argparse.Namespace, parser: argparse.ArgumentParser = p) -> int:
        parser.print_help()
        return 2

    p.set_defaults(func=_help)


def run_export(args: argparse.Namespace) -> int:
    path = fmu.export(args.output, fmi_version=args.fmi_version, model=args.model, platforms=args.platforms)
    size = path.stat().st_size
    inside = ", ".join(fmu.platforms_in(path))
    print(f"wrote {path} ({args.model}, FMI {args.fmi_version}.0 Co-Simulation, {size / 1e6:.1f} MB; {inside})")
    return 0


def run_compat(args: argparse.Namespace) -> int:
    from .. import fmu_compat

    for folder in fmu_compat.write_compatibility_information(args.out):
        print(f"wrote {folder}")
    return 0
