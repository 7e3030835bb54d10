"""The framing of a serialized FMU state (fmu/src/fmi/instance_base.hpp), read and rewritten by the
tests that corrupt states on purpose:

    magic (8) | format version (u32) | model identifier (str) | instantiation token (str) |
    mode (u32) | payload length (u64) | checksum (u64, FNV-1a 64 over every byte before it and the payload) |
    payload

A string is a u64 length and its bytes; everything is little-endian. ``reseal`` recomputes the checksum
so that a test can reach the checks behind it (a forged state, not a corrupted one)."""

from __future__ import annotations

import struct
from dataclasses import dataclass

FNV_OFFSET = 14695981039346656037
FNV_PRIME = 1099511628211
MODE_INSTANTIATED, MODE_INITIALIZATION, MODE_STEP, MODE_TERMINATED = 1, 2, 4, 8


def fnv1a64(data: bytes) -> int:
    h = FNV_OFFSET
    for b in data:
        h = ((h ^ b) * FNV_PRIME) & 0xFFFFFFFFFFFFFFFF
    return h


@dataclass
class Frame:
    mode_at: int  # offset of the mode u32
    length_at: int  # offset of the payload length u64
    checksum_at: int  # offset of the checksum u64
    payload_at: int  # offset of the payload


def frame(raw: bytes) -> Frame:
    at = 8 + 4
    for _ in range(2):  # model identifier, token
        (n,) = struct.unpack_from("<Q", raw, at)
        at += 8 + n
    return Frame(mode_at=at, length_at=at + 4, checksum_at=at + 12, payload_at=at + 20)


def reseal(raw: bytes) -> bytes:
    """The bytes with a checksum that fits them."""
    f = frame(raw)
    b = bytearray(raw)
    struct.pack_into("<Q", b, f.checksum_at, fnv1a64(bytes(b[:f.checksum_at]) + bytes(b[f.payload_at:])))
    return bytes(b)


def with_mode(raw: bytes, mode: int, seal: bool = True) -> bytes:
    b = bytearray(raw)
    struct.pack_into("<I", b, frame(raw).mode_at, mode)
    return reseal(bytes(b)) if seal else bytes(b)


def patch(raw: bytes, offset: int, fmt: str, value, seal: bool = True) -> bytes:
    """`value` packed with struct format `fmt` (e.g. "<q", "<d") at `offset`."""
    b = bytearray(raw)
    struct.pack_into(fmt, b, offset, value)
    return reseal(bytes(b)) if seal else bytes(b)
