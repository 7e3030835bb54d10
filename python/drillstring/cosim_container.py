"""``drillstring.cosim_container``: the 0.1.0 path of :mod:`drillstring.cosim.container`, kept so that scripts written
for 0.1.0 keep working. It *is* that module (the same module object), so every name of it is here.
"""

import sys

from .cosim import container as _module
from .cosim.container import *  # noqa: F401,F403  (the public names, for readers and type checkers)

sys.modules[__name__] = _module
