"""``drillstring variables``: print the variable table (names, units, defaults, ranges)."""

from __future__ import annotations

import argparse
import dataclasses
import json
import math


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("variables", help="print the variable table (names, units, defaults, ranges)",
                              description="Print every input, output and parameter with its unit, default "
                                          "(start value) and allowed range. These names are the same in "
                                          "Python, in case files and in the FMU.")
    p.add_argument("--causality", choices=["input", "output", "parameter"], default=None,
                   help="only this kind of variable")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..table import variables

    rows = variables(args.causality)
    if args.json:
        def clean(x: object) -> object:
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
