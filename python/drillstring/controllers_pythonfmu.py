"""``drillstring.controllers_pythonfmu``: the 0.1.0 path of :mod:`drillstring.cosim.pythonfmu`, kept so
that scripts written for 0.1.0 keep working. It *is* that module (the same module object), so every name of it is here.
"""

import sys

from .cosim import pythonfmu as _module
from .cosim.pythonfmu import *  # noqa: F401,F403  (the public names, for readers and type checkers)

sys.modules[__name__] = _module
