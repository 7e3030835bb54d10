"""The FMI variable types as the master sees them: which Python value each holds, how a value given by a
user (a start value, an external input, a TOML value) is checked, and which connections between two
types are allowed and how they convert.

Values: Float32/Float64/Real as ``float`` (Float32 ones rounded to float32), the integer types and
Enumeration as ``int``, Boolean as ``bool``, String as ``str``, Binary as ``bytes``; an array variable as a
numpy array of its shape (dtype of its type; ``object`` for String and Binary).

Conversions along a connection (source type → destination type), checked when it is made:

- the same type: copied;
- an integer type or Boolean → a float type: when every value of the source is exact in the destination
  (Int8/UInt8/Int16/UInt16/Boolean → Float32; every integer type up to 32 bits → Float64/Real);
- Float32 → Float64 (exact); Float64/Real → Float32: rounded to the nearest float32 (IEEE), as every FMI
  importer writes a float32; a finite value beyond float32's range is an error at that time;
- an integer type or Boolean → an integer type or Enumeration whose range holds every source value;
- a float type → an integer type only with ``convert="round"``: the nearest integer, ties to even
  (Python's ``round``); a non-finite or out-of-range value is an error at that time;
- anything else (String or Binary to or from another type, a float or integer to Boolean, a narrowing
  integer, different array shapes) is refused, naming both ends and their types.
"""

from __future__ import annotations

import math
from typing import Any, Callable, Dict, Optional, Tuple

import numpy as np

FLOAT_TYPES = ("Real", "Float32", "Float64")
INTEGER_RANGES: Dict[str, Tuple[int, int]] = {
    "Integer": (-2**31, 2**31 - 1),
    "Int8": (-2**7, 2**7 - 1), "UInt8": (0, 2**8 - 1),
    "Int16": (-2**15, 2**15 - 1), "UInt16": (0, 2**16 - 1),
    "Int32": (-2**31, 2**31 - 1), "UInt32": (0, 2**32 - 1),
    "Int64": (-2**63, 2**63 - 1), "UInt64": (0, 2**64 - 1),
}
BOOLEAN, STRING, BINARY, ENUMERATION, CLOCK = "Boolean", "String", "Binary", "Enumeration", "Clock"
DTYPES: Dict[str, Any] = {"Real": np.float64, "Float64": np.float64, "Float32": np.float32,
                          "Integer": np.int32, "Int8": np.int8, "UInt8": np.uint8, "Int16": np.int16,
                          "UInt16": np.uint16, "Int32": np.int32, "UInt32": np.uint32, "Int64": np.int64,
                          "UInt64": np.uint64, "Boolean": np.bool_, "String": object, "Binary": object}
# the largest integer magnitude every float type holds exactly
EXACT_INTEGERS = {"Float32": 2**24, "Float64": 2**53, "Real": 2**53}
FLOAT32_MAX = float(np.finfo(np.float32).max)
CONVERSIONS = ("round",)

Shape = Tuple[int, ...]


def integer_range(type_: str, fmi_version: int) -> Tuple[int, int]:
    """The values an integer type (or Enumeration: Int32 in FMI 2, Int64 in FMI 3) can hold."""
    if type_ == ENUMERATION:
        return INTEGER_RANGES["Integer" if fmi_version == 2 else "Int64"]
    return INTEGER_RANGES[type_]


def is_numeric(type_: str) -> bool:
    """Recorded into numeric columns (every type but String, Binary and Clock)."""
    return type_ in FLOAT_TYPES or type_ in INTEGER_RANGES or type_ in (BOOLEAN, ENUMERATION)


def _describe(type_: str, shape: Shape) -> str:
    return type_ + ("[" + ",".join(map(str, shape)) + "]" if shape else "")


def _scalar(value: Any, type_: str, version: int, where: str) -> Any:
    """One user-given value as the Python value of ``type_``; ValueError naming ``where`` otherwise."""
    if type_ in FLOAT_TYPES:
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
            raise ValueError(f"{where}: {type_} needs a number, got {value!r}")
        x = float(value)
        if type_ == "Float32":
            if math.isfinite(x) and abs(x) > FLOAT32_MAX:
                raise ValueError(f"{where}: {x!r} is beyond the range of Float32 (±{FLOAT32_MAX:.9g})")
            x = float(np.float32(x))
        return x
    if type_ in INTEGER_RANGES or type_ == ENUMERATION:
        if isinstance(value, (bool, np.bool_)):
            value = int(value)
        if isinstance(value, (float, np.floating)):
            if not (math.isfinite(value) and float(value).is_integer()):
                raise ValueError(f"{where}: {type_} needs an integer, got {value!r} (no silent truncation)")
            value = int(value)
        if not isinstance(value, (int, np.integer)):
            raise ValueError(f"{where}: {type_} needs an integer, got {value!r}")
        lo, hi = integer_range(type_, version)
        if not lo <= int(value) <= hi:
            raise ValueError(f"{where}: {value} is outside the range of {type_} [{lo}, {hi}]")
        return int(value)
    if type_ == BOOLEAN:
        if isinstance(value, (bool, np.bool_)):
            return bool(value)
        if isinstance(value, (int, float, np.integer, np.floating)) and value in (0, 1):
            return bool(value)
        raise ValueError(f"{where}: Boolean needs true/false or 0/1, got {value!r}")
    if type_ == STRING:
        if not isinstance(value, str):
            raise ValueError(f"{where}: String needs a str, got {value!r}")
        return value
    if type_ == BINARY:
        if isinstance(value, str):  # hexadecimal, as in a model description (and TOML has no bytes)
            try:
                return bytes.fromhex(value)
            except ValueError:
                raise ValueError(f"{where}: Binary needs bytes or a hexadecimal string, got {value!r}") from None
        if not isinstance(value, (bytes, bytearray)):
            raise ValueError(f"{where}: Binary needs bytes or a hexadecimal string, got {value!r}")
        return bytes(value)
    raise ValueError(f"{where}: variables of type {type_} cannot be set by this master")


def coerce(value: Any, type_: str, shape: Shape, version: int, where: str) -> Any:
    """A user-given value (Python, numpy or TOML) as a value of ``type_`` and ``shape`` (a scalar, or an
    array of exactly that shape)."""
    if not shape:
        if isinstance(value, (list, tuple, np.ndarray)):
            raise ValueError(f"{where}: is a scalar {type_}, got an array {value!r}")
        return _scalar(value, type_, version, where)
    arr = np.asarray(value, dtype=object)
    if arr.shape != tuple(shape):
        raise ValueError(f"{where}: is {_describe(type_, shape)}, got a value of shape {arr.shape}")
    dtype = DTYPES.get(type_, np.int64)
    out = np.empty(shape, dtype=dtype)
    for index in np.ndindex(*shape):
        out[index] = _scalar(arr[index], type_, version, f"{where}[{','.join(map(str, index))}]")
    return out


def converter(src: Tuple[str, Shape], dst: Tuple[str, Shape], version: Tuple[int, int], ends: str,
              convert: Optional[str] = None) -> Callable[[Any], Any]:
    """The function a connection applies to each source value, or ValueError naming ``ends`` (both
    variables) and their types when the conversion is not exact, documented or asked for."""
    (st, ss), (dt, ds) = src, dst
    what = f"{ends}: cannot connect {_describe(st, ss)} to {_describe(dt, ds)}"
    if convert is not None and convert not in CONVERSIONS:
        raise ValueError(f"{ends}: convert must be one of {', '.join(CONVERSIONS)}, got {convert!r}")
    if tuple(ss) != tuple(ds):
        raise ValueError(f"{what}: the shapes differ")
    if CLOCK in (st, dt):
        raise ValueError(f"{what}: clocks (FMI 3 Scheduled Execution) are not supported by this master")
    dv = version[1]

    def each(f: Callable[[Any], Any]) -> Callable[[Any], Any]:
        if not ds:
            return f
        dtype = DTYPES.get(dt, np.int64)
        return lambda a: np.vectorize(f, otypes=[dtype])(a) if np.size(a) else np.asarray(a, dtype=dtype)

    if st == dt and convert is None:
        return lambda x: x
    src_int = st in INTEGER_RANGES or st in (ENUMERATION, BOOLEAN)
    if src_int:
        lo, hi = (0, 1) if st == BOOLEAN else integer_range(st, version[0])
    if dt in FLOAT_TYPES and convert is None:
        if st in FLOAT_TYPES:
            if dt == "Float32":
                return each(lambda x: _scalar(float(x), "Float32", dv, ends))
            return each(float)
        if src_int:
            if max(abs(lo), abs(hi)) <= EXACT_INTEGERS[dt]:
                return each(float)
            raise ValueError(f"{what}: not every {st} value is exact in {dt}")
    if (dt in INTEGER_RANGES or dt == ENUMERATION) and convert is None and src_int:
        dlo, dhi = integer_range(dt, dv)
        if dlo <= lo and hi <= dhi:
            return each(int)
        raise ValueError(f"{what}: {st} values may be outside the range of {dt} [{dlo}, {dhi}]")
    if (dt in INTEGER_RANGES or dt == ENUMERATION) and convert == "round" and st in FLOAT_TYPES:
        def rounded(x: Any) -> int:
            x = float(x)
            if not math.isfinite(x):
                raise ValueError(f"{ends}: cannot round {x} to {dt}")
            return _scalar(round(x), dt, dv, ends)
        return each(rounded)
    if convert == "round":
        raise ValueError(f"{what}: convert = \"round\" is for a float source and an integer destination")
    hint = " (give convert = \"round\" to round to the nearest integer)" if (
        st in FLOAT_TYPES and (dt in INTEGER_RANGES or dt == ENUMERATION)) else ""
    raise ValueError(f"{what}: the conversion is not exact{hint}")
