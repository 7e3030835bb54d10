"""Reading rig time series: CSV files and LAS 2.0 logs into a :class:`RigData` in SI units.

CSV layout
----------
One header line of column names (lines starting with ``#`` before it are comments), then one row per
time stamp. The first column is the index (time, or whatever ``index_column`` names). A column name
may carry its unit in brackets or parentheses, ``SRPM [rpm]`` or ``STOR (kN.m)``; ``units=`` gives
or overrides units per column. A column without a unit is accepted only when its (mapped) name is a
variable of the table, and is then taken in that variable's SI unit (the project's own CSV convention,
so ``Result.to_csv`` files load as they are). An empty cell means "not sampled at this stamp", which
is how asynchronous channels share one file; ``nan`` (or a ``null`` value such as ``-999.25``) is a
sample that exists but is invalid: it is dropped and reported. The time column may hold seconds
(``time [s]``, ``[ms]``, ``[min]``...) or ISO date-times (``2021-11-16T10:00:00.2``), which become
seconds after the first stamp.

``columns=`` maps the rig's mnemonics to our names, e.g. ``{"SRPM": "topdrive.speed", "STOR":
"topdrive.torque"}``; unmapped columns keep their own name and go to SI base units.

Errors name the file, the line and the column: ``rig.csv:17:3 (column 'STOR'): cannot read 'x' as a
number``.
"""

from __future__ import annotations

import csv
import re
from pathlib import Path
from typing import List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from ..table import UnknownNameError, variable
from .rigdata import Channel, RigData, channel_from_samples
from .units import to_si

PathLike = Union[str, Path]
_HEADER_UNIT = re.compile(r"^\s*(?P<name>.*?)\s*(?:\[(?P<b>[^\]]*)\]|\((?P<p>[^)]*)\))\s*$")
NAN_TEXT = {"nan", "NaN", "NAN", "-nan"}


class DataError(ValueError):
    """A rig-data file that cannot be read; the message names the file, line and column."""


def load(path: PathLike, **options) -> RigData:
    """:func:`load_las` for ``.las`` files, :func:`load_csv` otherwise."""
    if Path(path).suffix.lower() == ".las":
        return load_las(path, **options)
    return load_csv(path, **options)


def split_header(text: str) -> Tuple[str, Optional[str]]:
    """``"SRPM [rpm]"`` -> ``("SRPM", "rpm")``; ``"SRPM"`` -> ``("SRPM", None)``."""
    m = _HEADER_UNIT.match(text)
    if m:
        unit = m.group("b") if m.group("b") is not None else m.group("p")
        return m.group("name").strip(), unit.strip()
    return text.strip(), None


def _table_unit(name: str) -> Optional[str]:
    try:
        return variable(name).unit
    except UnknownNameError:
        return None


def load_csv(path: PathLike, *, columns: Optional[Mapping[str, str]] = None,
             units: Optional[Mapping[str, str]] = None, index_column: Optional[str] = None,
             delimiter: str = ",", null: Sequence[float] = (), only_mapped: bool = False) -> RigData:
    """Read a CSV of rig channels (module docstring); ``only_mapped`` drops columns not in ``columns``."""
    path = Path(path)
    columns = dict(columns or {})
    units = dict(units or {})
    try:
        text = path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise DataError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as e:
        raise DataError(f"{path}: cannot read ({e})") from None
    lines = text.splitlines()
    head_line = next((i for i, line in enumerate(lines) if line.strip() and not line.lstrip().startswith("#")), None)
    if head_line is None:
        raise DataError(f"{path}: no header line (the first line must name the columns)")
    header = next(csv.reader([lines[head_line]], delimiter=delimiter))
    parsed = [split_header(h) for h in header]
    raw_names = [p[0] for p in parsed]
    if len(header) < 2:
        raise DataError(f"{path}:{head_line + 1}: needs an index column and at least one channel, "
                        f"got {len(header)} column(s) (is the delimiter {delimiter!r} right?)")
    seen = set()
    for col, name in enumerate(raw_names, start=1):
        if not name:
            raise DataError(f"{path}:{head_line + 1}:{col}: empty column name")
        if name in seen:
            raise DataError(f"{path}:{head_line + 1}:{col}: column {name!r} appears twice")
        seen.add(name)
    for key in list(columns) + list(units):
        if key not in seen:
            raise DataError(f"{path}: no column {key!r} in the header (columns: {', '.join(raw_names)})")
    index_col = 0 if index_column is None else raw_names.index(index_column) if index_column in seen else None
    if index_col is None:
        raise DataError(f"{path}: no index column {index_column!r} (columns: {', '.join(raw_names)})")
    nulls = {float(x) for x in null}

    n = len(header)
    cells: List[List[str]] = [[] for _ in range(n)]
    line_of_row: List[int] = []
    for i in range(head_line + 1, len(lines)):
        line = lines[i]
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        row = next(csv.reader([line], delimiter=delimiter))
        if len(row) != n:
            raise DataError(f"{path}:{i + 1}: {len(row)} cells, but the header has {n} columns")
        for j, cell in enumerate(row):
            cells[j].append(cell.strip())
        line_of_row.append(i + 1)
    if not line_of_row:
        raise DataError(f"{path}: no data rows after the header")

    where = lambda r, j: f"{path}:{line_of_row[r]}:{j + 1} (column {raw_names[j]!r})"  # noqa: E731
    index_name, index_unit = parsed[index_col]
    stamps = _index_values(cells[index_col], index_unit, units.get(index_name), where, index_col)
    issues: List[str] = []
    channels: List[Channel] = []
    for j, (raw, head_unit) in enumerate(parsed):
        if j == index_col or (only_mapped and raw not in columns):
            continue
        name = columns.get(raw, raw)
        unit = units.get(raw, head_unit)
        target = _table_unit(name)
        if unit is None:
            if target is None:
                raise DataError(f"{path}:{head_line + 1}:{j + 1}: column {raw!r} has no unit: write it in the "
                                f"header ('{raw} [unit]') or give units={{{raw!r}: ...}}")
            unit = target
        values, present = _numbers(cells[j], nulls, where, j)
        try:
            si, si_unit = to_si(values, unit, target)
        except ValueError as e:
            raise DataError(f"{path}:{head_line + 1}:{j + 1} (column {raw!r}): {e}") from None
        ch, found = channel_from_samples(name, stamps[present], si[present], unit=si_unit,
                                         source=f"{path.name}:{raw}", source_unit=unit)
        if name in {c.name for c in channels}:
            raise DataError(f"{path}: two columns map onto {name!r}")
        channels.append(ch)
        issues += found
    return RigData(channels, source=str(path), issues=issues, index=_index_kind(index_name, index_unit))


def _index_kind(name: str, unit: Optional[str]) -> str:
    if unit is not None:
        try:
            to_si(np.zeros(1), unit, "m")
            return "depth"
        except ValueError:
            pass
    return "depth" if name.strip().lower() in ("depth", "dept", "md", "bpos") and unit is None else "time"


def _index_values(cells: List[str], head_unit: Optional[str], unit_option: Optional[str], where,
                  col: int) -> np.ndarray:
    unit = unit_option or head_unit
    out = np.empty(len(cells))
    first_number = _is_number(cells[0]) if cells else True
    if not first_number:  # ISO date-times: seconds after the first stamp
        try:
            stamps = np.array(cells, dtype="datetime64[us]")
        except ValueError:
            for r, c in enumerate(cells):
                try:
                    np.datetime64(c)
                except ValueError:
                    raise DataError(f"{where(r, col)}: cannot read {c!r} as a time (a number or an ISO "
                                    "date-time)") from None
            raise
        return (stamps - stamps[0]).astype("timedelta64[us]").astype(float) * 1e-6
    for r, c in enumerate(cells):
        if not c:
            raise DataError(f"{where(r, col)}: empty time stamp")
        try:
            out[r] = float(c)
        except ValueError:
            raise DataError(f"{where(r, col)}: cannot read {c!r} as a number") from None
    if unit is None:
        return out
    try:
        return to_si(out, unit, "s")[0]
    except ValueError:
        try:
            return to_si(out, unit, "m")[0]  # a depth index
        except ValueError as e:
            raise DataError(f"{where(0, col).split(':')[0]}: index column: {e}") from None


def _is_number(text: str) -> bool:
    try:
        float(text)
        return True
    except ValueError:
        return False


def _numbers(cells: List[str], nulls, where, col: int) -> Tuple[np.ndarray, np.ndarray]:
    """Values (NaN for NaN/null cells) and the mask of cells that hold a sample (non-empty)."""
    values = np.full(len(cells), np.nan)
    present = np.zeros(len(cells), dtype=bool)
    for r, c in enumerate(cells):
        if not c:
            continue
        present[r] = True
        if c in NAN_TEXT:
            continue
        try:
            x = float(c)
        except ValueError:
            raise DataError(f"{where(r, col)}: cannot read {c!r} as a number") from None
        values[r] = np.nan if x in nulls else x
    return values, present


# --- LAS 2.0 ---------------------------------------------------------------------------------------
def load_las(path: PathLike, *, columns: Optional[Mapping[str, str]] = None,
             units: Optional[Mapping[str, str]] = None, only_mapped: bool = False) -> RigData:
    """Read a LAS 2.0 log (time- or depth-indexed) with lasio.

    The first curve is the index: a time index (unit s, ms, min, ...) gives channels on time stamps, a
    depth index (m, ft) gives ``RigData.index == "depth"`` with depths in metres. The ``NULL`` value of
    the well section marks invalid samples (dropped and reported). ``columns`` and ``units`` work as in
    :func:`load_csv` with curve mnemonics. A data line that does not hold the right count of numbers is
    an error naming its line and column (checked here before lasio parses the file).
    """
    import lasio

    path = Path(path)
    columns = dict(columns or {})
    units = dict(units or {})
    try:
        text = path.read_text(encoding="utf-8", errors="replace")
    except FileNotFoundError:
        raise DataError(f"{path}: no such file") from None
    except OSError as e:
        raise DataError(f"{path}: cannot read ({e})") from None
    _check_las_data(path, text)
    try:
        las = lasio.read(text, ignore_header_errors=False)
    except Exception as e:  # lasio raises many kinds for malformed headers
        raise DataError(f"{path}: not a readable LAS file ({type(e).__name__}: {e})") from None
    curves = list(las.curves)
    if len(curves) < 2:
        raise DataError(f"{path}: needs an index curve and at least one channel, got {len(curves)} curve(s)")
    mnemonics = [c.mnemonic for c in curves]
    for key in list(columns) + list(units):
        if key not in mnemonics:
            raise DataError(f"{path}: no curve {key!r} (curves: {', '.join(mnemonics)})")
    index = curves[0]
    index_unit = units.get(index.mnemonic, index.unit or "")
    kind = "depth"
    try:
        stamps = to_si(np.asarray(index.data, dtype=float), index_unit, "s")[0]
        kind = "time"
    except ValueError:
        try:
            stamps = to_si(np.asarray(index.data, dtype=float), index_unit or "m", "m")[0]
        except ValueError as e:
            raise DataError(f"{path}: index curve {index.mnemonic!r}: {e} (a time or depth unit is needed)") from None
    issues: List[str] = []
    channels: List[Channel] = []
    for c in curves[1:]:
        if only_mapped and c.mnemonic not in columns:
            continue
        name = columns.get(c.mnemonic, c.mnemonic)
        target = _table_unit(name)
        unit = units.get(c.mnemonic, c.unit or "")
        if not unit and target is not None:
            unit = target
        try:
            si, si_unit = to_si(np.asarray(c.data, dtype=float), unit, target)
        except ValueError as e:
            raise DataError(f"{path}: curve {c.mnemonic!r}: {e}") from None
        ch, found = channel_from_samples(name, stamps, si, unit=si_unit, source=f"{path.name}:{c.mnemonic}",
                                         source_unit=unit)
        channels.append(ch)
        issues += found
    return RigData(channels, source=str(path), issues=issues, index=kind)


def _check_las_data(path: Path, text: str) -> None:
    """Every line of the ``~A`` section holds as many numbers as there are curves (unwrapped files)."""
    lines = text.splitlines()
    section, curves, wrapped = None, 0, False
    for i, line in enumerate(lines):
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        if s.startswith("~"):
            section = s[1:2].upper()
            continue
        if section == "V" and s.upper().startswith("WRAP"):
            wrapped = "YES" in s.upper().split(":")[0]
        elif section == "C":
            curves += 1
        elif section == "A":
            if wrapped:
                return
            tokens = s.split()
            if len(tokens) != curves:
                raise DataError(f"{path}:{i + 1}: {len(tokens)} values, but the ~C section defines {curves} curves")
            for j, tok in enumerate(tokens):
                if not _is_number(tok):
                    raise DataError(f"{path}:{i + 1}:{j + 1}: cannot read {tok!r} as a number")
