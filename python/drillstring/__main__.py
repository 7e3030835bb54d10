"""``python -m drillstring ...`` is the ``drillstring`` command (for environments without the script)."""

import sys

from .cli import main

sys.exit(main())
