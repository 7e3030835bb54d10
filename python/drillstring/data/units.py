"""Units of rig data through pint: what a file's header says, converted to the SI unit of the table.

Rig files write units the way rigs do (``rpm``, ``kN.m``, ``ft.lbf``, ``klbf``, ``m/h``, ``1000 lbf``);
the variable table writes them as ``N.m``, ``kg.m2``, ``rad/s``. Both spellings are turned into pint
expressions by :func:`pint_expression` (a dot between names multiplies, a number after a name is a power)
and all conversion factors come from pint's own definitions — there is no table of factors here.
A channel that maps onto a table variable is converted to that variable's unit; any other channel to
pint's SI base units.
"""

from __future__ import annotations

import re
from functools import lru_cache
from typing import List, Optional, Tuple

import numpy as np

# A dot (or a middle dot) between two unit names is a product: "kN.m" -> "kN*m".
_PRODUCT = re.compile(r"(?<=[A-Za-z\)])\s*[.\u00b7]\s*(?=[A-Za-z\(])")
# A power written as a trailing integer: "m2" -> "m**2", "s-1" -> "s**-1".
_POWER = re.compile(r"(?<=[A-Za-z])(-?\d+)\b")

# Spellings of "no unit" in headers and in the table ("1" dimensionless, "" integer switches).
DIMENSIONLESS = {"", "1", "-", "none", "unitless", "dimensionless"}


@lru_cache(maxsize=1)
def registry():
    """The one pint registry of the package (built on first use: it takes a moment)."""
    import pint

    return pint.UnitRegistry()


def pint_expression(unit: str) -> str:
    """The pint spelling of a unit as rigs and the variable table write it."""
    text = unit.strip()
    if text.lower() in DIMENSIONLESS:
        return "dimensionless"
    text = _PRODUCT.sub("*", text)
    return _POWER.sub(r"**\1", text)


def parse_unit(unit: str):
    """The pint unit (a ``Quantity`` of magnitude 1 or a scale such as ``1000 lbf``) or ``ValueError``."""
    import pint

    try:
        return registry().parse_expression(pint_expression(unit))
    except (pint.errors.UndefinedUnitError, pint.errors.DefinitionSyntaxError, AttributeError, TypeError,
            SyntaxError, ValueError) as e:
        raise ValueError(f"unknown unit {unit!r} ({e})") from None


def _as_quantity(q):
    reg = registry()
    if isinstance(q, reg.Quantity):
        return q
    if isinstance(q, (int, float)):  # a bare number such as "1000" parses to a plain number
        return reg.Quantity(float(q), "dimensionless")
    return reg.Quantity(1.0, q)


def to_si(values: np.ndarray, unit: str, target: Optional[str] = None) -> Tuple[np.ndarray, str]:
    """``values`` given in ``unit``, converted to ``target`` (a table unit) or to SI base units.

    Returns the converted array and the unit it is now in (``target`` as given, or pint's base unit
    written in the table's style). Upper-case spellings of LAS files (``KN.M``, ``RPM``, ``S``) are
    understood: when the unit as written is unknown or of the wrong dimension, the case variants of
    each name are tried (``KN`` -> ``kN``, ``S`` -> ``s``). A unit that cannot become ``target`` is a
    ``ValueError`` that says both dimensions, e.g. converting ``klb`` (a mass) to ``N``.
    """
    reg = registry()
    values = np.asarray(values, dtype=float)
    goal = None if target is None else _as_quantity(parse_unit(target))
    source = _source_quantity(unit, goal, target)
    # A scaled unit such as "1000 lbf" is a magnitude times a unit; offset units (degC) have magnitude 1.
    q = reg.Quantity(values * source.magnitude if source.magnitude != 1.0 else values, source.units)
    if goal is None:
        base = q.to_base_units()
        return np.asarray(base.magnitude, dtype=float), table_style(f"{base.units:~}")
    assert target is not None  # goal is None exactly when target is
    return np.asarray(q.to(goal.units).magnitude, dtype=float) / goal.magnitude, target


def _source_quantity(unit: str, goal, target: Optional[str]):
    first_error = None
    for spelling in _case_variants(unit):
        try:
            q = _as_quantity(parse_unit(spelling))
        except ValueError as e:
            first_error = first_error or e
            continue
        if goal is None or q.dimensionality == goal.dimensionality:
            return q
        first_error = first_error or ValueError(
            f"unit {unit!r} ({q.dimensionality}) cannot be converted to {target} ({goal.dimensionality})")
    raise first_error or ValueError(f"unit {unit!r} is not understood")


def _case_variants(unit: str) -> List[str]:
    """The unit as written, then each name lower-cased or with only its first letter (a prefix) lowered."""
    out = [unit]
    names = re.findall(r"[A-Za-z]+", unit)
    if not names:
        return out
    pieces = re.split(r"([A-Za-z]+)", unit)
    options = []
    for piece in pieces:
        if re.fullmatch(r"[A-Za-z]+", piece):
            options.append(list(dict.fromkeys([piece, piece.lower(), piece[:1].lower() + piece[1:],
                                               piece[:1] + piece[1:].lower(), piece[:1].lower() + piece[1:].lower()])))
        else:
            options.append([piece])
    combos = [""]
    for opt in options:
        combos = [c + o for c in combos for o in opt]
        if len(combos) > 256:  # a unit of many names: the plain variants above are enough
            return list(dict.fromkeys(out + [unit.lower()]))
    return list(dict.fromkeys(out + [unit.lower()] + combos))


def table_style(text: str) -> str:
    """pint's short unit text in the table's spelling: ``"N * m"`` -> ``"N.m"``, ``"m ** 2"`` -> ``"m2"``."""
    text = text.replace(" ** ", "").replace("**", "").replace(" * ", ".").replace(" / ", "/")
    return text or "1"
