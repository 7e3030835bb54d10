"""Reduced models beside the distributed solver, built from the same string description.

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
:class:`drillstring.reduced_bitlaws.VelocityWeakeningBit`).

Lumped chains (:func:`lumped_chain`): ``n`` torsional elements of equal length per unit travel time,
element stiffness ``GJ/Δx``, element inertia ``ρJΔx`` split between its two nodes, plus the top and bit
inertias; top clamped (an infinitely stiff speed control) or a free top inertia. :func:`one_dof` and
:func:`two_dof` are the classical 1- and 2-DOF models (``n = 1`` and ``n = 2``).
"""

from __future__ import annotations

import math
from typing import Dict, Mapping, Optional, Sequence

import numpy as np

from .geometry import sections_of
from .reduced_bitlaws import VelocityWeakeningBit, _check
from .table import check_parameters, defaults

__all__ = ["NeutralModel", "LumpedChain", "lumped_chain", "one_dof", "two_dof"]


class NeutralModel:
    """Seed 002's neutral-type delay model of a uniform string with viscous top coupling and a lumped bit.

    Built with :meth:`from_parameters` from the same parameters as the distributed solver
    (``topdrive.mode`` 2, a uniform string, ``bit.model`` 1), or directly from ``travel_time`` T [s],
    ``impedance`` ζ [N·m·s/rad], ``coupling`` c_a [N·m·s/rad], ``bit_inertia`` I_B [kg·m²] > 0 and a bit law.
    """

    def __init__(self, travel_time: float, impedance: float, coupling: float, bit_inertia: float,
                 bit: VelocityWeakeningBit):
        self.travel_time = _check("travel_time", travel_time, lo_open=True)
        self.impedance = _check("impedance", impedance, lo_open=True)
        self.coupling = _check("topdrive.coupling_damping", coupling)
        self.bit_inertia = _check("bit.inertia", bit_inertia, lo_open=True)
        self.bit = bit

    @property
    def reflection(self) -> float:
        """Reflection coefficient of the top coupling, ``(c_a − ζ)/(c_a + ζ)``."""
        return (self.coupling - self.impedance) / (self.coupling + self.impedance)

    @classmethod
    def from_parameters(cls, parameters: Mapping[str, float], sections=None) -> "NeutralModel":
        p = {**defaults(), **check_parameters(dict(parameters))}
        secs = sections_of(p, sections)
        if len(secs) != 1:
            raise ValueError(f"sections: the neutral model needs a uniform string (one section), got {len(secs)}")
        if p["topdrive.mode"] != 2:
            raise ValueError(f"topdrive.mode: the neutral model has the viscous top coupling (mode 2), got {p['topdrive.mode']}")
        return cls(secs[0]["travel_time"], secs[0]["impedance"], p["topdrive.coupling_damping"], p["bit.inertia"],
                   VelocityWeakeningBit.from_parameters(p))

    def simulate(self, t_end: float, speed_command: float, weight_on_bit: float, steps_per_round_trip: int = 2000,
                 output_interval: float = 0.01, initial_speed: float = 0.0) -> Dict[str, np.ndarray]:
        """Integrate from a rigid rotation at ``initial_speed`` (zero torque) to ``t_end`` with constant inputs.

        Returns ``time``, ``bit.speed``, ``bit.torque`` sampled every ``output_interval`` (linear
        interpolation between steps).
        """
        t_end = _check("t_end", t_end)
        m = int(steps_per_round_trip)
        if m < 2:
            raise ValueError(f"steps_per_round_trip: must be an integer >= 2, got {steps_per_round_trip!r}")
        W = _check("bit.weight_on_bit", weight_on_bit)
        omega_cmd = _check("topdrive.speed_command", speed_command, lo=-math.inf)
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
        return {"time": times, "bit.speed": np.interp(times, steps, speeds), "bit.torque": np.interp(times, steps, torques)}


class LumpedChain:
    """A torsional chain: inertia matrix ``M`` (diagonal) and stiffness matrix ``K`` [N·m/rad] over the free
    nodes, top first; ``top`` is "clamped" or "inertia"."""

    def __init__(self, inertia: np.ndarray, stiffness: np.ndarray, top: str, positions: np.ndarray):
        self.inertia = inertia
        self.stiffness = stiffness
        self.top = top
        self.positions = positions

    @property
    def dof(self) -> int:
        return len(self.inertia)

    def natural_frequencies(self, count: int = 5) -> np.ndarray:
        """The lowest ``count`` non-zero natural angular frequencies [rad/s]."""
        minv = 1.0 / np.sqrt(self.inertia)
        a = self.stiffness * minv[:, None] * minv[None, :]
        lam = np.sort(np.linalg.eigvalsh(a))
        lam = lam[lam > 1e-9 * max(lam.max(), 1e-300)]
        return np.sqrt(lam[:count])

    def speed_response(self, omega: Sequence[float], damping: float = 0.0) -> np.ndarray:
        """Bit-speed response to a top speed (clamped top) or to a top torque (inertia top) at angular
        frequencies ``omega``: ``ω_bit/ω_top`` resp. ``ω_bit/τ_top`` [rad/(N·m·s)], complex. ``damping`` k_t
        [1/s] adds ``k_t·M`` viscous damping."""
        w = np.asarray(omega, dtype=float)
        out = np.empty(w.shape, dtype=complex)
        n = self.dof
        for i, wi in enumerate(w):
            s = 1j * wi
            a = np.diag(self.inertia) * s * s + np.diag(self.inertia) * damping * s + self.stiffness
            if self.top == "clamped":  # unit top rotation rate: forcing through the first element
                rhs = np.zeros(n, dtype=complex)
                rhs[0] = self._k_top / s
                x = np.linalg.solve(a, rhs)
                out[i] = x[-1] * s
            else:
                rhs = np.zeros(n, dtype=complex)
                rhs[0] = 1.0
                x = np.linalg.solve(a, rhs)
                out[i] = x[-1] * s
        return out


def lumped_chain(parameters: Optional[Mapping[str, float]] = None, n: int = 10, sections=None, top: str = "clamped",
                 top_inertia: Optional[float] = None, bit_inertia: Optional[float] = None) -> LumpedChain:
    """An ``n``-element chain of the string of ``parameters`` / ``sections`` (each section gets elements in
    proportion to its torsional travel time, at least one; with fewer elements than sections, equal elements
    of the string's series compliance and total inertia). ``top``: "clamped" (top speed prescribed) or
    "inertia" (the top-drive inertia, ``topdrive.inertia`` unless ``top_inertia``). The bit carries
    ``bit.inertia`` (or ``bit_inertia``)."""
    p = {**defaults(), **check_parameters(dict(parameters or {}))}
    if top not in ("clamped", "inertia"):
        raise ValueError(f"top: must be 'clamped' or 'inertia', got {top!r}")
    n = int(n)
    if n < 1:
        raise ValueError(f"n: must be an integer >= 1, got {n}")
    secs = sections_of(p, sections)
    k_el, i_el, pos = [], [], [0.0]
    if n < len(secs):  # fewer elements than sections: n equal elements of the series string
        compliance = sum(s["length"] / (s["shear_modulus"] * s["polar_moment"]) for s in secs)
        total_inertia = sum(s["density"] * s["polar_moment"] * s["length"] for s in secs)
        length = sum(s["length"] for s in secs)
        for e in range(n):
            k_el.append(n / compliance)
            i_el.append(total_inertia / n)
            pos.append(length * (e + 1) / n)
    else:
        times = np.array([s["travel_time"] for s in secs])
        counts = np.maximum(1, np.round(n * times / times.sum()).astype(int))
        while counts.sum() > n:
            counts[np.argmax(counts)] -= 1
        while counts.sum() < n:
            counts[np.argmax(times / counts)] += 1
        for s, c in zip(secs, counts):
            dx = s["length"] / c
            gj = s["shear_modulus"] * s["polar_moment"]
            rj = s["density"] * s["polar_moment"]
            for _ in range(c):
                k_el.append(gj / dx)
                i_el.append(rj * dx)
                pos.append(pos[-1] + dx)
    nodes = len(k_el) + 1
    inertia = np.zeros(nodes)
    stiff = np.zeros((nodes, nodes))
    for e, (ke, ie) in enumerate(zip(k_el, i_el)):
        inertia[e] += 0.5 * ie
        inertia[e + 1] += 0.5 * ie
        stiff[e, e] += ke
        stiff[e + 1, e + 1] += ke
        stiff[e, e + 1] -= ke
        stiff[e + 1, e] -= ke
    inertia[-1] += p["bit.inertia"] if bit_inertia is None else _check("bit_inertia", bit_inertia)
    if top == "clamped":
        chain = LumpedChain(inertia[1:], stiff[1:, 1:], top, np.asarray(pos[1:]))
        chain._k_top = k_el[0]
    else:
        inertia[0] += p["topdrive.inertia"] if top_inertia is None else _check("top_inertia", top_inertia)
        chain = LumpedChain(inertia, stiff, top, np.asarray(pos))
        chain._k_top = 0.0
    return chain


def one_dof(parameters: Optional[Mapping[str, float]] = None, **kw) -> LumpedChain:
    """The classical 1-DOF model: one spring ``GJ/L``, half the string inertia on the bit (``n = 1``)."""
    return lumped_chain(parameters, 1, **kw)


def two_dof(parameters: Optional[Mapping[str, float]] = None, **kw) -> LumpedChain:
    """The 2-DOF model (``n = 2``)."""
    return lumped_chain(parameters, 2, **kw)
