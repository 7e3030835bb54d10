"""The ``drillstring`` command line (``drillstring COMMAND ...`` or ``python -m drillstring.cli``).

:mod:`.app` holds the parser and :func:`main`; one module per command group adds its commands:
:mod:`.simulate`, :mod:`.variables`, :mod:`.fmu` (``fmu export``), :mod:`.cosim` and :mod:`.map`.
"""

from .app import COMMANDS, EXIT_USAGE, UserError, build_parser, main

__all__ = ["COMMANDS", "EXIT_USAGE", "UserError", "build_parser", "main"]
