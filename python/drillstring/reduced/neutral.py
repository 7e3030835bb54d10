"""The neutral-type time-delay model of a uniform string (seed 002), beside the distributed solver.

Neutral-type time-delay model (seed 002, Saldivar & Mondié, by d'Alembert's solution of the undamped
wave equation of a uniform string): with the invariants of ``docs/numerics.md`` (``α = τ + ζω`` down,
``β = τ − ζω`` up), the top coupling ``τ_top = c_a·(Ω − ω_top)`` returns the up-going wave with the
reflection coefficient ``r = (c_a − ζ)/(c_a + ζ)`` plus the drive ``k·Ω``, ``k = 2ζc_a/(c_a + ζ)``, so
the wave arriving at the bit is

    α_b(t) = r·β_b(t − 2T) + k·Ω(t − T),     β_b(t) = α_b(t) − 2ζ·ω(t),
    I_B·ω'(t) = α_b(t) − ζ·ω(t) − T_b(ω(t)),

``T = L/c`` the one-way travel time. Eliminating ``α_b`` gives the neutral equation of seed 002,
``I_B ω'(t) − r·I_B ω'(t − 2T) = −ζω(t) − rζω(t − 2T) − T_b(t) + r·T_b(t − 2T) + k·Ω`` (the delayed
terms multiplied by the reflection coefficient). :class:`NeutralModel` integrates it with a step
``h = 2T/m``: the delayed wave from a ring buffer of ``m`` samples, the bit inertia by the trapezoidal rule
with the bit law implicit and set-valued (the same node solve as the core's bit node,
:class:`drillstring.reduced.VelocityWeakeningBit`).
"""

from __future__ import annotations

import math
from typing import Dict, Mapping

import numpy as np

from ..geometry import sections_of
from ..table import check_parameters, defaults
from .bitlaws import VelocityWeakeningBit, check_range

__all__ = ["NeutralModel"]


class NeutralModel:
    """Seed 002's neutral-type delay model of a uniform string with viscous top coupling and a lumped bit.

    Built with :meth:`from_parameters` from the same parameters as the distributed solver
    (``topdrive.mode`` 2, a uniform string, ``bit.model`` 1), or directly from ``travel_time`` T [s],
    ``impedance`` ζ [N·m·s/rad], ``coupling`` c_a [N·m·s/rad], ``bit_inertia`` I_B [kg·m²] > 0 and a bit law.
    """

    def __init__(self, travel_time: float, impedance: float, coupling: float, bit_inertia: float,
                 bit: VelocityWeakeningBit):
        self.travel_time = check_range("travel_time", travel_time, lo_open=True)
        self.impedance = check_range("impedance", impedance, lo_open=True)
        self.coupling = check_range("topdrive.coupling_damping", coupling)
        self.bit_inertia = check_range("bit.inertia", bit_inertia, lo_open=True)
        self.bit = bit

    @property
    def reflection(self) -> float:
        """Reflection coefficient of the top coupling, ``(c_a − ζ)/(c_a + ζ)``."""
        return (self.coupling - self.impedance) / (self.coupling + self.impedance)

    @classmethod
    def from_parameters(cls, parameters: Mapping[str, float], sections=None) -> NeutralModel:
        p = {**defaults(), **check_parameters(dict(parameters))}
        secs = sections_of(p, sections)
        if len(secs) != 1:
            raise ValueError(f"sections: the neutral model needs a uniform string (one section), got {len(secs)}")
        if p["topdrive.mode"] != 2:
            raise ValueError("topdrive.mode: the neutral model has the viscous top coupling (mode 2), "
                             f"got {p['topdrive.mode']}")
        return cls(secs[0]["travel_time"], secs[0]["impedance"], p["topdrive.coupling_damping"], p["bit.inertia"],
                   VelocityWeakeningBit.from_parameters(p))

    def simulate(self, t_end: float, speed_command: float, weight_on_bit: float, steps_per_round_trip: int = 2000,
                 output_interval: float = 0.01, initial_speed: float = 0.0) -> Dict[str, np.ndarray]:
        """Integrate from a rigid rotation at ``initial_speed`` (zero torque) to ``t_end`` with constant inputs.

        Returns ``time``, ``bit.speed``, ``bit.torque`` sampled every ``output_interval`` (linear
        interpolation between steps).
        """
        t_end = check_range("t_end", t_end)
        m = int(steps_per_round_trip)
        if m < 2:
            raise ValueError(f"steps_per_round_trip: must be an integer >= 2, got {steps_per_round_trip!r}")
        W = check_range("bit.weight_on_bit", weight_on_bit)
        omega_cmd = check_range("topdrive.speed_command", speed_command, lo=-math.inf)
        z, ca, I = self.impedance, self.coupling, self.bit_inertia
        r, k = self.reflection, 2.0 * z * ca / (ca + z)
        h = 2.0 * self.travel_time / m
        # Ring of β_b over one round trip; a rigid rotation at Ω0 with zero torque has β = −ζΩ0, α = ζΩ0.
        w0 = float(initial_speed)
        ring = np.full(m, -z * w0)
        omega, tau_w = w0, 0.0  # bit speed and the wave torque α_b − ζω of the last step
        n_steps = int(math.ceil(t_end / h - 1e-9))
        speeds, torques = np.empty(n_steps + 1), np.empty(n_steps + 1)
        speeds[0], torques[0] = omega, 0.0
        M = I / h + 0.5 * z
        for n in range(1, n_steps + 1):
            slot = n % m
            # β_b(t − 2T) reflected at the top, plus the drive k·Ω(t − T) (the command starts at t = 0)
            alpha = r * ring[slot] + (k * omega_cmd if 2 * n >= m else k * w0)
            R = I * omega / h + 0.5 * (alpha + tau_w)
            omega, torque = self.bit.solve_node(M, R, W, abs(omega))
            tau_w = alpha - z * omega
            ring[slot] = alpha - 2.0 * z * omega
            speeds[n], torques[n] = omega, torque
        # Samples every output_interval, linearly interpolated between steps (as Core.run does).
        times = np.arange(int(math.floor(t_end / output_interval + 1e-9)) + 1) * output_interval
        steps = np.arange(n_steps + 1) * h
        return {"time": times, "bit.speed": np.interp(times, steps, speeds),
                "bit.torque": np.interp(times, steps, torques)}
