"""Reduced models beside the distributed solver, built from the same string description.

- :mod:`.neutral`: :class:`NeutralModel`, the neutral-type time-delay model of a uniform string (seed 002);
- :mod:`.lumped`: :class:`LumpedChain`, :func:`lumped_chain`, :func:`one_dof`, :func:`two_dof`;
- :mod:`.bitlaws`: :class:`VelocityWeakeningBit` (the core's ``bit.model`` 1 node solve, shared with the
  reduced models), :class:`WOBLaw` and :func:`wob_closed_loop` (the WOB law of seed 002).
"""

from .bitlaws import VelocityWeakeningBit, WOBLaw, wob_closed_loop
from .lumped import LumpedChain, lumped_chain, one_dof, two_dof
from .neutral import NeutralModel

__all__ = ["LumpedChain", "NeutralModel", "VelocityWeakeningBit", "WOBLaw", "lumped_chain", "one_dof", "two_dof",
           "wob_closed_loop"]
