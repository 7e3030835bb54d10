"""Exact transfer functions of a multi-section string (torsional or axial), in the Laplace domain.

Each section is a uniform line with impedance ζ (torsion: J·√(Gρ); axial: A·√(Eρ)), one-way travel
time T = L/c and distributed viscous damping k [1/s] (``damping.viscous``). With the state
``[Ω(x), τ(x)]`` (speed and the load carried by the pipe, positive when the top drives the bottom),
one section maps its top end to its bottom end by the exact transfer matrix

    [Ω_b]   [ cosh u            −(s·T/ζ)·sinhc u ] [Ω_t]
    [τ_b] = [ −ζ(s+k)·T·sinhc u   cosh u          ] [τ_t],   u = √(s(s+k))·T,  sinhc u = sinh(u)/u,

which is entire in s (no branch cut: both functions are even in u). For k = 0 it is the pair of
travelling waves e^{±sT} with reflection (ζ2−ζ1)/(ζ2+ζ1) at every joint. The ends:

- top: ``τ(0) = F − Z_L(s)·Ω(0)``, F the input (motor torque in ``topdrive.mode`` 0, c_a·Ω_cmd in mode 2);
  ``Z_L`` is "clamped" (Ω(0) = prescribed input), "free" (0), a number (viscous c_a), or any callable
  s → complex (a controller's impedance, e.g. C(s) + I_TD·s); ``top_inertia`` adds I_TD·s.
- bit: ``τ(L) − Z_B(s)·Ω(L) = τ_bit``, Z_B = I_B·s + c_B (lumped bit inertia and a linear bit damping,
  e.g. the slope of a velocity-weakening bit law at the operating point).

``g(s) = −ζ_bit·Ω_bit/τ_bit`` is the seed-000 normalisation (``Ω_b/T_b = −g_t/ζ_t``), ζ_bit the
impedance of the bottom section; g = 1 for a string without reflections.
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass, replace
from typing import Callable, List, Optional, Sequence, Tuple, Union

import numpy as np

TopSpec = Union[str, float, Callable]


@dataclass(frozen=True)
class Line:
    """One uniform section: impedance ``zeta``, one-way travel time ``travel_time`` [s], ``length`` [m]."""

    zeta: float
    travel_time: float
    length: float = 1.0
    name: str = ""

    @property
    def wave_speed(self) -> float:
        return self.length / self.travel_time


def _positive(name: str, x: float) -> float:
    x = float(x)
    if not (math.isfinite(x) and x > 0.0):
        raise ValueError(f"{name}: must be finite and > 0, got {x!r}")
    return x


def _nonneg(name: str, x: float) -> float:
    x = float(x)
    if not (math.isfinite(x) and x >= 0.0):
        raise ValueError(f"{name}: must be finite and >= 0, got {x!r}")
    return x


def torsional_lines(parameters: Optional[dict] = None, sections=None) -> List[Line]:
    """The torsional lines of a string, from the table parameters or explicit sections (as the solver)."""
    from ..geometry import sections_of

    return [Line(s["impedance"], s["travel_time"], s["length"], s["name"]) for s in sections_of(parameters, sections)]


def axial_lines(parameters: Optional[dict] = None, sections=None, young_modulus: float = 210e9) -> List[Line]:
    """Axial lines of the same string: the same code with E instead of G, ζ_a = A·√(Eρ), c_a = √(E/ρ)."""
    from ..geometry import sections_of

    E = _positive("young_modulus", young_modulus)
    out = []
    for s in sections_of(parameters, sections):
        area = math.pi / 4.0 * (s["outer_diameter"] ** 2 - s["inner_diameter"] ** 2)
        rho = s["density"]
        c = math.sqrt(E / rho)
        out.append(Line(area * math.sqrt(E * rho), s["length"] / c, s["length"], s["name"]))
    return out


def _sinhc(u):
    u = np.asarray(u, dtype=complex)
    small = np.abs(u) < 1e-4
    safe = np.where(small, 1.0, u)
    return np.where(small, 1.0 + u * u / 6.0, np.sinh(safe) / safe)


def _cosh_sinhc(u):
    """(cosh u, sinh(u)/u) for complex arrays, from the real hyperbolic and circular functions of Re u and
    Im u (cosh(x+iy) = cosh x·cos y + i·sinh x·sin y, sinh(x+iy) = sinh x·cos y + i·cosh x·sin y): the same
    values as the complex functions to round-off, at a fraction of their cost; sinhc by its series near 0."""
    x, y = u.real, u.imag
    chx, shx, cy, sy = np.cosh(x), np.sinh(x), np.cos(y), np.sin(y)
    ch, sh = np.empty_like(u), np.empty_like(u)
    np.multiply(chx, cy, out=ch.real)
    np.multiply(shx, sy, out=ch.imag)
    np.multiply(shx, cy, out=sh.real)
    np.multiply(chx, sy, out=sh.imag)
    small = np.abs(u) < 1e-4
    if small.any():
        safe = np.where(small, 1.0, u)
        return ch, np.where(small, 1.0 + u * u / 6.0, sh / safe)
    return ch, sh / u


def section_matrix(line: Line, s, damping: float = 0.0):
    """Entries (A, B, C, D) of the exact transfer matrix of one section at the points ``s``."""
    s = np.asarray(s, dtype=complex)
    u = np.sqrt(s * (s + damping)) * line.travel_time
    ch, sc = _cosh_sinhc(u)
    return ch, -(s * line.travel_time / line.zeta) * sc, -line.zeta * (s + damping) * line.travel_time * sc, ch


@dataclass
class StringModel:
    """A string (lines top first) between a top impedance and a bit end; all methods take arrays of s.

    ``top``: "clamped", "free", a number (viscous coupling c_a [N·m·s/rad]), a callable s → Z_L(s), or a
    rational impedance ``(numerator, denominator)`` (coefficients in s, highest power first, e.g.
    :func:`pi_top` for a PI speed controller); ``top_inertia`` adds I_TD·s. A callable with poles (a PI's
    k_i/s) is fine for frequency responses, but its poles count against the zeros in the argument
    principle: give such impedances in the rational form for stability and root finding. ``bit_inertia`` I_B
    and ``bit_damping`` c_B give Z_B = I_B·s + c_B.
    ``damping``: distributed viscous damping k [1/s].
    """

    lines: Sequence[Line]
    top: TopSpec = "clamped"
    top_inertia: float = 0.0
    bit_inertia: float = 0.0
    bit_damping: float = 0.0
    damping: float = 0.0

    def __post_init__(self):
        self.lines = list(self.lines)
        if not self.lines:
            raise ValueError("lines: the string needs at least one section")
        for i, ln in enumerate(self.lines):
            _positive(f"lines[{i}].zeta", ln.zeta)
            _positive(f"lines[{i}].travel_time", ln.travel_time)
        self.top_inertia = _nonneg("top_inertia", self.top_inertia)
        self.bit_inertia = _nonneg("bit_inertia", self.bit_inertia)
        self.damping = _nonneg("damping", self.damping)
        bd = float(self.bit_damping)
        if not math.isfinite(bd):
            raise ValueError(f"bit_damping: must be finite, got {self.bit_damping!r}")
        self.bit_damping = bd
        if isinstance(self.top, str):
            if self.top not in ("clamped", "free"):
                raise ValueError(f"top: must be 'clamped', 'free', a number (viscous c_a) or a callable Z_L(s), "
                                 f"got {self.top!r}")
            if self.top == "clamped" and self.top_inertia:
                raise ValueError("top_inertia: has no effect with top = 'clamped'; use 0")
        elif isinstance(self.top, tuple):
            if len(self.top) != 2:
                raise ValueError("top: a rational impedance is (numerator, denominator) coefficient lists in s, "
                                 "highest power first")
            num, den = (np.atleast_1d(np.asarray(c, dtype=float)) for c in self.top)
            if not (np.all(np.isfinite(num)) and np.all(np.isfinite(den))) or not np.any(den != 0.0):
                raise ValueError(f"top: rational impedance coefficients must be finite with a non-zero denominator, "
                                 f"got {self.top!r}")
            self.top = (num, den)
        elif not callable(self.top):
            c = float(self.top)
            if not (math.isfinite(c) and c >= 0.0):
                raise ValueError(f"top: a viscous coupling must be finite and >= 0, got {self.top!r}")
            self.top = c

    # --- construction from the simulator's parameters -----------------------------------------------
    @classmethod
    def from_parameters(cls, parameters: Optional[dict] = None, sections=None, *, bit_damping: float = 0.0,
                        top: Optional[TopSpec] = None) -> StringModel:
        """The torsional model of a simulator parameter set: ``topdrive.mode`` 0 → inertia I_TD (input:
        motor torque), 1 → clamped (input: speed command), 2 → viscous c_a (input: c_a·Ω_cmd);
        ``bit.inertia`` → I_B, ``damping.viscous`` → k. ``top`` overrides the top impedance."""
        from ..table import check_parameters, defaults

        p = dict(defaults())
        p.update(check_parameters(parameters))
        mode = int(p["topdrive.mode"])
        top_inertia = 0.0
        if top is None:
            if mode == 0:
                top, top_inertia = "free", p["topdrive.inertia"]
            elif mode == 1:
                top = "clamped"
            else:
                top = p["topdrive.coupling_damping"]
        return cls(torsional_lines(parameters, sections), top=top, top_inertia=top_inertia,
                   bit_inertia=p["bit.inertia"], bit_damping=bit_damping, damping=p["damping.viscous"])

    def with_(self, **changes) -> StringModel:
        return replace(self, **changes)

    # --- pieces ----------------------------------------------------------------------------------------
    @property
    def zeta_bit(self) -> float:
        return self.lines[-1].zeta

    @property
    def zeta_top(self) -> float:
        return self.lines[0].zeta

    @property
    def travel_time(self) -> float:
        return sum(ln.travel_time for ln in self.lines)

    def chain(self, s):
        """(A, B, C, D) of the whole string, top to bit."""
        s = np.asarray(s, dtype=complex)
        A, B, C, D = section_matrix(self.lines[0], s, self.damping)  # the product starts with the top section
        for ln in self.lines[1:]:
            a, b, c, d = section_matrix(ln, s, self.damping)
            A, B, C, D = a * A + b * C, a * B + b * D, c * A + d * C, c * B + d * D
        return A, B, C, D

    def top_impedance(self, s):
        s = np.asarray(s, dtype=complex)
        if isinstance(self.top, str) and self.top == "clamped":
            return np.full_like(s, np.inf)
        if isinstance(self.top, tuple):
            return np.polyval(self.top[0], s) / np.polyval(self.top[1], s) + self.top_inertia * s
        z = np.zeros_like(s) if isinstance(self.top, str) else (
            np.asarray(self.top(s), dtype=complex) * np.ones_like(s) if callable(self.top) else self.top + 0 * s)
        return z + self.top_inertia * s

    def bit_impedance(self, s):
        s = np.asarray(s, dtype=complex)
        return self.bit_inertia * s + self.bit_damping

    def _top_row(self, s):
        """Top condition as p·Ω(0) + q·τ(0) = input."""
        s = np.asarray(s, dtype=complex)
        if isinstance(self.top, str) and self.top == "clamped":
            return np.ones_like(s), np.zeros_like(s)
        if isinstance(self.top, tuple):  # Z = n/d: d·Z·Ω0 + d·τ0 = d·F keeps Δ entire (no poles of Z_L)
            den = np.polyval(self.top[1], s)
            return np.polyval(self.top[0], s) + self.top_inertia * s * den, den
        return self.top_impedance(s), np.ones_like(s)

    def determinant(self, s):
        """Δ(s), entire in s; its zeros are the poles of every transfer function (the string's modes)."""
        A, B, C, D = self.chain(s)
        zb = self.bit_impedance(s)
        p, q = self._top_row(s)
        return p * (D - zb * B) - q * (C - zb * A)

    def determinant_at(self, s: complex) -> complex:
        """Δ at one point, in scalar complex arithmetic (``cmath``): the reference for the vectorised
        :meth:`determinant`."""
        s = complex(s)
        A, B, C, D = 1.0 + 0j, 0j, 0j, 1.0 + 0j
        for ln in self.lines:
            T = ln.travel_time
            u = cmath.sqrt(s * (s + self.damping)) * T
            ch = cmath.cosh(u)
            sc = 1.0 + u * u / 6.0 if abs(u) < 1e-4 else cmath.sinh(u) / u
            a, b, c, d = ch, -(s * T / ln.zeta) * sc, -ln.zeta * (s + self.damping) * T * sc, ch
            A, B, C, D = a * A + b * C, a * B + b * D, c * A + d * C, c * B + d * D
        zb = self.bit_inertia * s + self.bit_damping
        if isinstance(self.top, str) and self.top == "clamped":
            p, q = 1.0 + 0j, 0j
        elif isinstance(self.top, tuple):
            den = complex(np.polyval(self.top[1], s))
            p, q = complex(np.polyval(self.top[0], s)) + self.top_inertia * s * den, den
        elif callable(self.top):
            p, q = complex(np.asarray(self.top(np.array([s])), dtype=complex).ravel()[0]) + self.top_inertia * s, 1.0
        else:
            p, q = (0.0 if isinstance(self.top, str) else self.top) + self.top_inertia * s, 1.0
        return p * (D - zb * B) - q * (C - zb * A)

    def _solve(self, s, top_input, bit_load):
        A, B, C, D = self.chain(s)
        zb = self.bit_impedance(s)
        p, q = self._top_row(s)
        # rows: p Ω0 + q τ0 = top_input ; (C − zb A) Ω0 + (D − zb B) τ0 = bit_load
        r1, r2 = C - zb * A, D - zb * B
        if isinstance(self.top, tuple):
            top_input = top_input * q  # the row was multiplied by the denominator
        det = p * r2 - q * r1
        om0 = (top_input * r2 - q * bit_load) / det
        tau0 = (p * bit_load - r1 * top_input) / det
        return om0, tau0, A * om0 + B * tau0, C * om0 + D * tau0

    # --- transfer functions ------------------------------------------------------------------------------
    def bit_mobility(self, s):
        """Ω_bit / τ_bit with the top input held at zero [rad/(N·m·s)]."""
        return self._solve(s, 0.0, 1.0)[2]

    def g(self, s):
        """Seed-000 transfer function g(s) = −ζ_bit·Ω_bit/τ_bit (1 for a reflection-free string)."""
        return -self.zeta_bit * self.bit_mobility(s)

    def response(self, s, output: str = "bit.speed"):
        """Response to the top input (F of the top row; Ω_cmd for a clamped top) with the bit load at zero.

        ``output``: "bit.speed", "topdrive.speed", "bit.torque_string" (τ(L)), "topdrive.torque" (τ(0)).
        For ``topdrive.mode`` 2 the input is c_a·Ω_cmd, so multiply by c_a for Ω_cmd → output.
        """
        om0, tau0, omL, tauL = self._solve(s, 1.0, 0.0)
        table = {"bit.speed": omL, "topdrive.speed": om0, "topdrive.torque": tau0, "bit.torque_string": tauL}
        if output not in table:
            raise ValueError(f"output: must be one of {', '.join(table)}, got {output!r}")
        return table[output]

    def frequency_response(self, omega, output: str = "bit.speed"):
        """``response(jω)`` for real ω [rad/s]."""
        return self.response(1j * np.asarray(omega, dtype=float), output)

    # --- modes -------------------------------------------------------------------------------------------
    def poles(self, re_range: Tuple[float, float] = (-5.0, 1.0), im_max: Optional[float] = None, count: int = 5):
        """Zeros of Δ(s) in the rectangle (upper half plane), by the argument principle + Newton."""
        from .roots import find_roots

        if im_max is None:
            im_max = (count + 1.5) * math.pi / self.travel_time
        return find_roots(self.determinant, (re_range[0], re_range[1], -0.02 * im_max, im_max),
                          conjugate_symmetric=True)

    def natural_frequencies(self, count: int = 5) -> np.ndarray:
        """Lowest ``count`` undamped natural frequencies [rad/s] (k = 0, Z_B = I_B·s; top as given, which
        must be lossless: clamped, free, a pure inertia) from the poles of the transfer functions. A rigid-body
        mode (s = 0, free top) is not listed, as in :func:`drillstring.natural_frequencies`."""
        if not isinstance(self.top, str) and (callable(self.top) or isinstance(self.top, tuple) or self.top != 0.0):
            raise ValueError("top: natural_frequencies needs a lossless top ('clamped', 'free' or top_inertia)")
        undamped = self.with_(damping=0.0, bit_damping=0.0)
        im_max = (count + 1.5) * math.pi / self.travel_time
        while True:
            roots = undamped.poles((-0.5 / self.travel_time, 0.5 / self.travel_time), im_max)
            w = np.sort(np.abs(roots.imag[roots.imag > 1e-9]))  # the rigid-body zero s = 0 is left out
            if len(w) >= count:
                return w[:count]
            im_max *= 2.0

    def mode_shape(self, omega: float, points: int = 200):
        """Mode shape at the natural frequency ω: (depth [m], Ω(x)/max|Ω|, τ(x) scaled alike), real for an
        undamped string. Uses the null vector of the boundary rows at s = jω."""
        s = 1j * float(omega)
        A, B, C, D = self.chain(s)
        zb = self.bit_impedance(s)
        p, q = self._top_row(s)
        r1, r2 = C - zb * A, D - zb * B
        # null vector of [[p, q], [r1, r2]] : pick the better-conditioned row
        v = np.array([q, -p]) if abs(p) + abs(q) >= abs(r1) + abs(r2) else np.array([r2, -r1])
        v = v.astype(complex).ravel()
        depth, om, tau = [0.0], [v[0]], [v[1]]
        x0 = 0.0
        state = v.copy()
        for ln in self.lines:
            xs = np.linspace(0.0, ln.length, max(2, int(points * ln.travel_time / self.travel_time)))[1:]
            for x in xs:
                part = Line(ln.zeta, ln.travel_time * x / ln.length, x)
                a, b, c, d = section_matrix(part, s, self.damping)
                depth.append(x0 + x)
                om.append(complex(a * state[0] + b * state[1]))
                tau.append(complex(c * state[0] + d * state[1]))
            a, b, c, d = section_matrix(ln, s, self.damping)
            state = np.array([a * state[0] + b * state[1], c * state[0] + d * state[1]]).ravel()
            x0 += ln.length
        speed, torque = np.array(om), np.array(tau)
        k = int(np.argmax(np.abs(speed)))
        phase = speed[k] / abs(speed[k])
        return np.array(depth), (speed / phase).real / abs(speed[k]), (torque / phase) / abs(speed[k])

    # --- the lumped comparison ---------------------------------------------------------------------------
    def lumped(self) -> LumpedModel:
        """The one-degree-of-freedom model of the same string: a torsional spring K = 1/Σ(T_i/ζ_i) with a
        third of the string inertia Σζ_i·T_i added to the bit inertia, between the same ends."""
        K = 1.0 / sum(ln.travel_time / ln.zeta for ln in self.lines)
        inertia = sum(ln.zeta * ln.travel_time for ln in self.lines)
        return LumpedModel(self, K, self.bit_inertia + inertia / 3.0)


def _family_key(model: StringModel):
    """What two models must share for Δ to differ only in the bit damping c_B (so that one chain serves
    both): the lines, the top, the inertias and the distributed damping."""
    top: object = model.top
    if isinstance(model.top, tuple):
        top = ("rational", tuple(map(float, model.top[0])), tuple(map(float, model.top[1])))
    elif callable(model.top):
        top = ("callable", id(model.top))
    return (tuple((ln.zeta, ln.travel_time) for ln in model.lines), top, model.top_inertia, model.bit_inertia,
            model.damping)


def batch_determinant(models: Sequence[StringModel]) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
    """``F(s, k)`` = ``models[k[i]].determinant(s[i])`` for arrays s, k, for the batched root finder
    (:func:`~drillstring.analysis.roots.find_roots_batch`). Models that differ only in ``bit_damping`` (the
    points of a W × Ω map of one string) share the evaluation of the chain: Δ is computed by the same
    formula as :meth:`StringModel.determinant`, point by point, with each point's own c_B."""
    models = list(models)
    keys: dict = {}
    family = np.empty(len(models), dtype=int)
    for i, m in enumerate(models):
        family[i] = keys.setdefault(_family_key(m), len(keys))
    first = [models[int(np.nonzero(family == f)[0][0])] for f in range(len(keys))]
    bit_damping = np.array([m.bit_damping for m in models], dtype=float)

    def det(rep, sf, cb):
        A, B, C, D = rep.chain(sf)
        zb = rep.bit_inertia * sf + cb
        p, q = rep._top_row(sf)
        return p * (D - zb * B) - q * (C - zb * A)

    def F(s, k):
        s = np.asarray(s, dtype=complex)
        k = np.asarray(k, dtype=int)
        if len(first) == 1:
            return det(first[0], s, bit_damping[k])
        out = np.empty(s.shape, dtype=complex)
        fam = family[k]
        for f in np.unique(fam):
            sel = fam == f
            out[sel] = det(first[f], s[sel], bit_damping[k[sel]])
        return out

    def gathered(points, index, k):
        """F(points[index], k): the chain and the top row once per point (one string), then each
        sample's c_B in the same formula as det, so the values are F's."""
        points = np.asarray(points, dtype=complex)
        k = np.asarray(k, dtype=int)
        if len(first) != 1:
            return F(points[index], k)
        rep = first[0]
        A, B, C, D = rep.chain(points)
        p, q = rep._top_row(points)
        s = points[index]
        zb = rep.bit_inertia * s + bit_damping[k]
        return p[index] * (D[index] - zb * B[index]) - q[index] * (C[index] - zb * A[index])

    F.gathered = gathered  # type: ignore[attr-defined]
    return F


def pi_top(kp: float, ki: float, topdrive_inertia: float = 0.0):
    """Rational top impedance of a PI speed controller on a top-drive inertia, seed 000:
    Z_L(s) = C(s) + I_TD·s = (I_TD·s² + k_p·s + k_i)/s (pass as ``StringModel(top=pi_top(...))``)."""
    for name, v in (("kp", kp), ("ki", ki), ("topdrive_inertia", topdrive_inertia)):
        if not (math.isfinite(v) and v >= 0.0):
            raise ValueError(f"{name}: must be finite and >= 0, got {v!r}")
    return ([float(topdrive_inertia), float(kp), float(ki)], [1.0, 0.0])


@dataclass
class LumpedModel:
    """Spring K between the top (impedance of ``model``) and a bit inertia I; the same inputs/outputs."""

    model: StringModel
    stiffness: float
    inertia: float

    def response(self, s, output: str = "bit.speed"):
        s = np.asarray(s, dtype=complex)
        zb = self.inertia * s + self.model.bit_damping
        spring = self.stiffness / s  # τ = (K/s)(Ω0 − Ωb)
        p, q = self.model._top_row(s)
        # Ω_b = spring/(spring + zb) Ω0 ; τ0 = τ_s = zb·Ω_b
        h = spring / (spring + zb)
        tau_per_om0 = zb * h
        om0 = (q if isinstance(self.model.top, tuple) else 1.0) / (p + q * tau_per_om0)
        table = {"bit.speed": h * om0, "topdrive.speed": om0, "topdrive.torque": tau_per_om0 * om0,
                 "bit.torque_string": tau_per_om0 * om0}
        if output not in table:
            raise ValueError(f"output: must be one of {', '.join(table)}, got {output!r}")
        return table[output]

    def frequency_response(self, omega, output: str = "bit.speed"):
        return self.response(1j * np.asarray(omega, dtype=float), output)


def compare_lumped(model: StringModel, omega, output: str = "bit.speed"):
    """(distributed, lumped) frequency responses at ω, e.g. for ``bode_plot``."""
    return model.frequency_response(omega, output), model.lumped().frequency_response(omega, output)


def bode_plot(omega, responses, labels=None, path=None, title: str = ""):
    """Magnitude (dB) and phase (deg) over ω [rad/s] of one or more responses; saves to ``path`` if given."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if isinstance(responses, np.ndarray) and responses.ndim == 1:
        responses = [responses]
    labels = labels or [None] * len(responses)
    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(7, 5.5))
    for h, lab in zip(responses, labels):
        a1.semilogx(omega, 20 * np.log10(np.abs(h)), label=lab)
        a2.semilogx(omega, np.degrees(np.unwrap(np.angle(h))), label=lab)
    a1.set_ylabel("magnitude [dB]")
    a2.set_ylabel("phase [deg]")
    a2.set_xlabel("ω [rad/s]")
    a1.grid(True, which="both", alpha=0.3)
    a2.grid(True, which="both", alpha=0.3)
    if any(labels):
        a1.legend()
    if title:
        a1.set_title(title)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=120)
        plt.close(fig)
    return fig
