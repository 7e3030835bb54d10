"""Reading the package's TOML files (case, sweep and co-simulation system files) the same way.

:func:`read_toml` parses a file and turns every failure into one error that names the file (and, for a
syntax error, the line and column the parser reports); :func:`check_keys` rejects a key or table the
format does not have, naming it with its full dotted path, the allowed keys and the closest match.
"""

from __future__ import annotations

import difflib
import sys
from pathlib import Path
from typing import Any, Dict, Iterable, Mapping, Type, Union

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python < 3.11 only
    import tomli as tomllib


def read_toml(path: Union[str, Path], what: str = "file", error: Type[ValueError] = ValueError) -> Dict[str, Any]:
    """The parsed document of the TOML file ``path``.

    Errors are ``error`` (a ValueError subclass) starting with the path: ``no such <what>``, ``cannot
    read (...)`` or ``not valid TOML (<message> (at line L, column C))``.
    """
    path = Path(path)
    try:
        with path.open("rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        raise error(f"{path}: no such {what}") from None
    except IsADirectoryError:
        raise error(f"{path}: is a directory, not a {what}") from None
    except OSError as e:
        raise error(f"{path}: cannot read ({e.strerror or e})") from None
    except tomllib.TOMLDecodeError as e:
        raise error(f"{path}: not valid TOML ({e})") from None
    except UnicodeDecodeError as e:
        raise error(f"{path}: not valid TOML (not UTF-8 text: {e.reason} at byte {e.start})") from None
    except RecursionError:  # arrays or inline tables nested deeper than the parser can follow
        raise error(f"{path}: not valid TOML (nested too deeply for the parser)") from None


def suggestion(name: str, known: Iterable[str]) -> str:
    """``"; did you mean 'x'?"`` for the closest of ``known`` to ``name``, or ``""``."""
    close = difflib.get_close_matches(name, list(known), n=1, cutoff=0.6)
    return f"; did you mean {close[0]!r}?" if close else ""


def check_keys(table: object, allowed: Iterable[str], prefix: str = "", what: str = "key") -> Mapping[str, Any]:
    """``table`` if it is a mapping whose keys are all in ``allowed``; otherwise a ValueError.

    ``prefix`` is the dotted path of the table (``"case."``, ``"sweep.axes[0]."``; ``""`` for the top
    level), ``what`` the word for its entries (``"key"`` or ``"table"``). The message reads
    ``unknown key 'case.colour' (allowed: name, source, ...; did you mean 'color'?)``.
    """
    allowed = list(allowed)
    if not isinstance(table, Mapping):
        raise ValueError(f"{prefix.rstrip('.') or 'document'}: must be a table")
    for key in table:
        if key not in allowed:
            raise ValueError(f"unknown {what} '{prefix}{key}' (allowed: {', '.join(allowed)}"
                             f"{suggestion(str(key), allowed)})")
    return table
