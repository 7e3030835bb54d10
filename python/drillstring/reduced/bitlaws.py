"""Bit laws for the reduced models and the WOB law of seed 002 as a closed-loop controller.

- :class:`VelocityWeakeningBit`: the bit torque of seed 002 (Navarro-López & Cortés 2007),
  ``T = c_b·ω + W·R_b·μ_b(ω)·sgn ω``, ``μ_b(u) = μ_c + (μ_s − μ_c)·exp(−γ·u)``, set-valued at ``ω = 0``
  (stuck while ``|T| ≤ W·R_b·μ_s``): ``bit.model`` 1 of the core, with the same parameter names; its
  node solve (:meth:`VelocityWeakeningBit.solve_node`) is the core's, so the reduced models
  (:mod:`drillstring.reduced.neutral`, :mod:`drillstring.reduced.lumped`) and the distributed solver share one law.
- :class:`WOBLaw`: ``W(ω) = K_w·|ω| + W_0`` (seed 002, after Navarro & Suárez 2004): less weight on bit
  as the bit slows down, never below the floor ``W_0``. :func:`wob_closed_loop` runs it against a
  :class:`drillstring.Simulator` (torsional-only mode, driving the input ``bit.weight_on_bit`` from the
  measured ``bit.speed`` once per control period).

Errors are ``ValueError`` naming the parameter and its allowed range.
"""

from __future__ import annotations

import math
from typing import Dict, Mapping, Optional

import numpy as np

from .. import _core
from ..table import check_parameters, defaults

__all__ = ["VelocityWeakeningBit", "WOBLaw", "wob_closed_loop"]


def check_range(name: str, value: float, lo: float = 0.0, hi: float = math.inf, lo_open: bool = False) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be a number, got {value!r}") from None
    ok = math.isfinite(x) and (x > lo if lo_open else x >= lo) and x <= hi
    if not ok:
        raise ValueError(f"{name}: must be finite and in {'(' if lo_open else '['}{lo}, {hi}], got {value!r}")
    return x


class VelocityWeakeningBit:
    """The seed-002 bit torque with its set-valued stick (``bit.model`` 1)."""

    def __init__(self, radius: float, mu_static: float, mu_coulomb: float, decay: float, viscous: float):
        self.radius = check_range("bit.radius", radius, lo_open=True)
        self.mu_static = check_range("bit.static_friction_coefficient", mu_static)
        self.mu_coulomb = check_range("bit.coulomb_friction_coefficient", mu_coulomb)
        self.decay = check_range("bit.friction_decay", decay)
        self.viscous = check_range("bit.viscous_damping", viscous)
        self._parameters = {"bit.model": 1, "bit.radius": self.radius,
                            "bit.static_friction_coefficient": self.mu_static,
                            "bit.coulomb_friction_coefficient": self.mu_coulomb, "bit.friction_decay": self.decay,
                            "bit.viscous_damping": self.viscous}

    @classmethod
    def from_parameters(cls, parameters: Optional[Mapping[str, float]] = None) -> VelocityWeakeningBit:
        p = {**defaults(), **check_parameters(dict(parameters or {}))}
        return cls(p["bit.radius"], p["bit.static_friction_coefficient"], p["bit.coulomb_friction_coefficient"],
                   p["bit.friction_decay"], p["bit.viscous_damping"])

    def solve_node(self, M: float, R: float, weight: float, guess: float = -1.0):
        """Solve ``(M + c_b)·ω + Q = R`` with ``Q`` the set-valued bit friction; returns ``(ω, bit torque)``.

        The core's own bit node (``_core.bit_law_node``): the static capacity equals the sliding torque at
        ``0+`` (``μ_b(0) = μ_s``), so the node is stuck exactly when ``|R| ≤ W·R_b·μ_s``.
        """
        return _core.bit_law_node(self._parameters, M, R, weight, guess)


class WOBLaw:
    """``W(ω) = K_w·|ω| + W_0`` [N] (seed 002): the weight on bit follows the bit speed, floored at ``W_0``.

    Parameters: ``gain`` K_w [N·s/rad] ≥ 0, ``floor`` W_0 [N] > 0, ``period`` the control period [s]
    (0: every solver step).
    """

    def __init__(self, gain: float, floor: float, period: float = 0.0):
        self.gain = check_range("gain", gain)
        self.floor = check_range("floor", floor, lo_open=True)
        self.period = check_range("period", period)

    def __call__(self, omega: float) -> float:
        return self.gain * abs(float(omega)) + self.floor

    def step(self, t: float, measurements: Mapping[str, float]) -> float:
        """Controller interface: ``measurements["measured.bit_speed"]`` → weight on bit."""
        return self(measurements["measured.bit_speed"])


def wob_closed_loop(simulator, law: WOBLaw, t_end: float, output_interval: float = 0.01,
                    inputs: Optional[Mapping[str, float]] = None) -> Dict[str, np.ndarray]:
    """Run ``simulator`` (a :class:`drillstring.Simulator` with ``bit.model`` 1, torsional only) to
    ``t_end`` with ``bit.weight_on_bit = law(bit.speed)`` updated every ``law.period`` (at least every
    step); other inputs held at ``inputs``. Returns arrays ``time``, ``bit.speed``, ``bit.torque``,
    ``topdrive.speed``, ``topdrive.torque`` and ``bit.weight_on_bit`` sampled every ``output_interval``.
    """
    t_end = check_range("t_end", t_end)
    output_interval = check_range("output_interval", output_interval, lo_open=True)
    if inputs:
        simulator.set_inputs(dict(inputs))
    core = simulator._core
    dt = simulator.dt
    every = max(1, int(round(law.period / dt))) if law.period > 0 else 1
    names = ("bit.speed", "bit.torque", "topdrive.speed", "topdrive.torque")
    out: Dict[str, list] = {k: [] for k in ("time", *names, "bit.weight_on_bit")}
    n_steps = int(math.floor((t_end - simulator.time) / dt + 1e-9))
    sample_every = max(1, int(round(output_interval / dt)))

    def record():
        out["time"].append(core.time)
        for k in names:
            out[k].append(core.get(k))
        out["bit.weight_on_bit"].append(core.get("bit.weight_on_bit"))

    core.set_input("bit.weight_on_bit", law(core.get("bit.speed")))
    record()
    for k in range(1, n_steps + 1):
        core.step(1)
        if k % every == 0:
            core.set_input("bit.weight_on_bit", law(core.get("bit.speed")))
        if k % sample_every == 0:
            record()
    return {k: np.asarray(v) for k, v in out.items()}
