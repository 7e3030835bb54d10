"""``python -m drillstring.cli ...`` is the ``drillstring`` command."""

import sys

from .app import main

sys.exit(main())
