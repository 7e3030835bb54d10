"""What the ``drillstring`` command does with an error the user can fix: one line on stderr, exit code 2;
and the default output directory of a named case or sweep."""

import re
from pathlib import Path

EXIT_USAGE = 2  # bad command line, case file, name, value or path (argparse uses 2 for usage errors too)


class UserError(Exception):
    """An error caused by the user's input: reported in one line, exit code 2."""


def default_out_dir(name: str) -> Path:
    """``out/<name>`` for a case or sweep name, the name made one plain directory name: every character but
    letters, digits, ``.``, ``-`` and ``_`` becomes ``_`` and leading dots are dropped, so that a name
    like ``../../x`` or ``/etc`` can never put the output outside ``out/``."""
    safe = re.sub(r"[^A-Za-z0-9._-]", "_", str(name)).lstrip(".")
    return Path("out") / (safe or "case")
