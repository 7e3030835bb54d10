"""Lumped torsional chains of a string, the classical reduced models beside the distributed solver.

:func:`lumped_chain`: ``n`` torsional elements of equal length per unit travel time, element stiffness
``GJ/Δx``, element inertia ``ρJΔx`` split between its two nodes, plus the top and bit inertias; top
clamped (an infinitely stiff speed control) or a free top inertia. :func:`one_dof` and
:func:`two_dof` are the classical 1- and 2-DOF models (``n = 1`` and ``n = 2``).
"""

from __future__ import annotations

from typing import Mapping, Optional, Sequence

import numpy as np

from ..geometry import sections_of
from ..table import check_parameters, defaults
from .bitlaws import check_range

__all__ = ["LumpedChain", "lumped_chain", "one_dof", "two_dof"]


class LumpedChain:
    """A torsional chain: inertia matrix ``M`` (diagonal) and stiffness matrix ``K`` [N·m/rad] over the free
    nodes, top first; ``top`` is "clamped" or "inertia"."""

    def __init__(self, inertia: np.ndarray, stiffness: np.ndarray, top: str, positions: np.ndarray):
        self.inertia = inertia
        self.stiffness = stiffness
        self.top = top
        self.positions = positions
        self._k_top = 0.0  # stiffness of the element to the clamped top (its forcing); 0 for a free top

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
    inertia[-1] += p["bit.inertia"] if bit_inertia is None else check_range("bit_inertia", bit_inertia)
    if top == "clamped":
        chain = LumpedChain(inertia[1:], stiff[1:, 1:], top, np.asarray(pos[1:]))
        chain._k_top = k_el[0]
    else:
        inertia[0] += p["topdrive.inertia"] if top_inertia is None else check_range("top_inertia", top_inertia)
        chain = LumpedChain(inertia, stiff, top, np.asarray(pos))
        chain._k_top = 0.0
    return chain


def one_dof(parameters: Optional[Mapping[str, float]] = None, **kw) -> LumpedChain:
    """The classical 1-DOF model: one spring ``GJ/L``, half the string inertia on the bit (``n = 1``)."""
    return lumped_chain(parameters, 1, **kw)


def two_dof(parameters: Optional[Mapping[str, float]] = None, **kw) -> LumpedChain:
    """The 2-DOF model (``n = 2``)."""
    return lumped_chain(parameters, 2, **kw)
