"""Atomic file writes: a reader sees the old file or the complete new one, never half a file.

Every file that other processes may read while it is being made (exported FMUs and SSPs, the point files
of a sweep that another run resumes from) is written through :func:`write_atomically`.
"""

from __future__ import annotations

import os
import secrets
from pathlib import Path
from typing import Callable, Union

PathLike = Union[str, "os.PathLike[str]"]


def write_atomically(target: PathLike, write: Callable[[str], object]) -> Path:
    """Make ``target`` by ``write(tmp)`` into a temporary file beside it, then rename it into place.

    ``write`` creates the file at the path it is given (so it gets the usual permissions of a new file).
    A failed write leaves nothing behind and the old ``target``, if any, untouched. Missing parent
    directories are created. The rename is atomic because the temporary file is in the same directory.
    """
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    # Unique per process and call, so concurrent writers of the same target never share a temporary file.
    tmp = target.parent / f".{target.name}.{os.getpid()}.{secrets.token_hex(4)}.part"
    try:
        write(str(tmp))
        os.replace(tmp, target)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    return target


def write_text_atomically(target: PathLike, text: str, encoding: str = "utf-8") -> Path:
    """:func:`write_atomically` for a text file."""
    return write_atomically(target, lambda tmp: Path(tmp).write_text(text, encoding=encoding))
