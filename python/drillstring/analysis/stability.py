"""Linear stability: the velocity-weakening bit (bit.model 1) and the regenerative bit-rock interaction.

Velocity-weakening bit (seed 002). The bit torque ``T_b(ω) = c_b·ω + W·R_b·μ_b(ω)``,
``μ_b = μ_c + (μ_s − μ_c)·e^{−γω}``, linearised at the steady bit speed ω0, is a bit-end damping
``c_B = dT_b/dω = c_b − W·R_b·(μ_s − μ_c)·γ·e^{−γω0}`` (negative when the weakening wins). The
linearised string is the :class:`~drillstring.analysis.transfer.StringModel` with Z_B = I_B·s + c_B; its
modes are the zeros of the entire function Δ(s), the equilibrium is unstable when one lies in Re s > 0.
The side friction sliding at its dynamic value has no linear part and is not included.

Regenerative bit-rock interaction (seed 000, Aarsnes & van de Wouw). With the depth of cut
``D(s) = (N/s)(1 − e^{−s t_N})(V_b − (v0/ω0)Ω_b)``, ``W_b = aζεd + W*``, ``T_b = ½a²εd + T*`` and the
string ``V_b/W_b = −g_a/ζ_a``, ``Ω_b/T_b = −g_t/ζ_t``, a perturbation exists when

    G_a(s) + G_t(s) = 1,  G_a = −g_a·(K_a/s)(1 − e^{−s t_N}),  G_t = g_t·(K_t/s)(1 − e^{−s t_N}),
    K_a = a·ζ·ε·N/ζ_a,  K_t = ½·a²·ε·N·(v0/ω0)/ζ_t,  t_N = 2π/(N·ω0).

The roots are the zeros of the entire function F(s) = Δ_a·Δ_t − Δ_t·N_a·(−K_a)·φ − Δ_a·N_t·K_t·φ
(g = N/Δ, φ(s) = (1 − e^{−s t_N})/s), found by the argument principle. Each loop alone (K_t = 0: axial,
K_a = 0: torsional) is available separately, as seed 000 separates them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import partial
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

from .roots import find_roots, find_roots_batch
from .transfer import StringModel, batch_determinant


# --- velocity-weakening bit -----------------------------------------------------------------------------
def _params(parameters):
    from ..table import check_parameters, defaults

    p = dict(defaults())
    p.update(check_parameters(parameters))
    return p


def bit_torque(p: dict, w: float, weight: float) -> float:
    """Steady bit torque T_b(ω) of bit.model 1 for ω > 0 [N·m]."""
    mu_c, mu_s = p["bit.coulomb_friction_coefficient"], p["bit.static_friction_coefficient"]
    mu = mu_c + (mu_s - mu_c) * math.exp(-p["bit.friction_decay"] * w)
    return p["bit.viscous_damping"] * w + weight * p["bit.radius"] * mu


def bit_damping_slope(p: dict, w: float, weight: float) -> float:
    """dT_b/dω at ω (bit.model 1) [N·m·s/rad]: c_b − W·R_b·(μ_s − μ_c)·γ·e^{−γω}."""
    d = p["bit.static_friction_coefficient"] - p["bit.coulomb_friction_coefficient"]
    return p["bit.viscous_damping"] - weight * p["bit.radius"] * d * p["bit.friction_decay"] * math.exp(
        -p["bit.friction_decay"] * w)


@dataclass
class OperatingPoint:
    bit_speed: float  # ω0 [rad/s], uniform along the string
    bit_torque: float  # T_b(ω0) [N·m]
    top_torque: float  # torque at the top [N·m]
    bit_damping: float  # c_B = dT_b/dω at ω0


def operating_point(parameters: Optional[dict], speed_command: float, weight_on_bit: float,
                    sections=None) -> OperatingPoint:
    """Steady rotation of a string with bit.model 1 (or 0) under ``topdrive.mode`` 1 or 2.

    In steady state ω is uniform; the torque grows from T_b(ω0) at the bit by the distributed damping
    k·ζ_i·T_i·ω0 per section. Mode 1: ω0 = Ω; mode 2: c_a(Ω − ω0) = T_b(ω0) + k·Σζ_iT_i·ω0 (bisection on
    (0, Ω]; the root nearest Ω if several).
    """
    p = _params(parameters)
    return _steady_rotation(p, lambda: _string_damping(p, parameters, sections), speed_command, weight_on_bit)


def _string_damping(p: dict, parameters: Optional[dict], sections) -> float:
    """k·Σζ_iT_i: the steady torque per unit speed that the distributed damping adds along the string."""
    from ..geometry import sections_of

    return p["damping.viscous"] * sum(s["impedance"] * s["travel_time"] for s in sections_of(parameters, sections))


def _steady_rotation(p: dict, string_damping: Callable[[], float], speed_command: float,
                     weight_on_bit: float) -> OperatingPoint:
    """:func:`operating_point` from the checked parameters ``p`` (``string_damping()`` gives k·Σζ_iT_i)."""
    omega = float(speed_command)
    weight = float(weight_on_bit)
    if not (math.isfinite(omega) and omega > 0.0):
        raise ValueError("topdrive.speed_command: the linear analysis needs a forward speed > 0, "
                         f"got {speed_command!r}")
    if not (math.isfinite(weight) and weight >= 0.0):
        raise ValueError(f"bit.weight_on_bit: must be finite and >= 0, got {weight_on_bit!r}")
    model = int(p["bit.model"])
    if model not in (0, 1):
        raise ValueError(f"bit.model: the velocity-weakening analysis covers bit.model 0 and 1, got {model}")
    if model == 0:
        weight = 0.0
    tb = (lambda w: bit_torque(p, w, weight)) if model == 1 else (lambda w: 0.0)
    slope = (lambda w: bit_damping_slope(p, w, weight)) if model == 1 else (lambda w: 0.0)
    D = string_damping()
    mode = int(p["topdrive.mode"])
    if mode == 1:
        w0 = omega
    elif mode == 2:
        ca = p["topdrive.coupling_damping"]
        f = lambda w: ca * (omega - w) - tb(w) - D * w
        # scan down from Ω (where f < 0 unless the bit is free) for the first sign change, then bisect
        grid = np.linspace(omega, 0.0, 2001)
        grid[-1] = 1e-9 * omega
        if model == 1:  # f on the whole grid at once (only its signs are used)
            mu = p["bit.coulomb_friction_coefficient"] + (p["bit.static_friction_coefficient"] -
                                                          p["bit.coulomb_friction_coefficient"]) * np.exp(
                -p["bit.friction_decay"] * grid)
            vals = ca * (omega - grid) - (p["bit.viscous_damping"] * grid + weight * p["bit.radius"] * mu) - D * grid
        else:
            vals = ca * (omega - grid) - D * grid
        if vals[0] >= 0.0:
            lo = hi = grid[0]
        else:
            up = np.nonzero(vals >= 0.0)[0]
            if len(up) == 0:
                raise ValueError(f"bit.weight_on_bit: W = {weight:g} N has no steady rotation at "
                                 f"topdrive.speed_command = {omega:g} rad/s (c_a·Ω is below the bit torque at "
                                 "every speed; nothing to linearise about)")
            lo, hi = grid[up[0]], grid[up[0] - 1]
        hi_negative = f(hi) < 0.0  # hi only ever moves to a mid of the same sign: evaluated once
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if mid == lo or mid == hi:  # lo and hi are neighbouring floats: nothing changes any more
                break
            if (f(mid) < 0.0) == hi_negative:
                hi = mid
            else:
                lo = mid
        w0 = 0.5 * (lo + hi)
    else:
        raise ValueError(f"topdrive.mode: the operating point needs mode 1 or 2, got {mode}")
    w0 = float(w0)
    return OperatingPoint(w0, float(tb(w0)), float(tb(w0) + D * w0), float(slope(w0)))


def linearized_model(parameters: Optional[dict], speed_command: float, weight_on_bit: float, sections=None,
                     top=None) -> Tuple[StringModel, OperatingPoint]:
    """The linearised torsional string about the operating point (Z_B = I_B·s + c_B)."""
    op = operating_point(parameters, speed_command, weight_on_bit, sections)
    return StringModel.from_parameters(parameters, sections, bit_damping=op.bit_damping, top=top), op


def default_strip(model: StringModel, modes: int = 8) -> Tuple[float, float, float]:
    """(re_min, re_max, im_max) of the search strip: the lowest ``modes`` modes, growth rates below 20/T."""
    T = model.travel_time
    return -2.0 / T, 20.0 / T, (modes + 0.75) * math.pi / T


@dataclass
class Stability:
    roots: np.ndarray  # rightmost first (Im >= 0)
    unstable_count: int  # zeros in Re s > 0 of the strip (upper half plane and real axis)

    @property
    def rightmost(self) -> complex:
        return complex(self.roots[0]) if len(self.roots) else complex(-math.inf, 0.0)

    @property
    def growth_rate(self) -> float:
        return self.rightmost.real

    @property
    def stable(self) -> bool:
        """No root in Re s > 0 (roots on the imaginary axis are marginal and count as stable)."""
        return self.unstable_count == 0


def stability_of(f: Callable, strip: Tuple[float, float, float]) -> Stability:
    """Roots of an entire, conjugate-symmetric f in the strip (re_min, re_max, im_max), and the count in
    Re s > 0."""
    re_min, re_max, im_max = strip
    y0 = -0.02 * im_max  # real zeros well inside; conjugates below the axis are dropped
    roots = find_roots(f, (re_min, re_max, y0, im_max), conjugate_symmetric=True)
    return _stability(roots)


def _stability(roots: np.ndarray) -> Stability:
    # a root on the imaginary axis (a lossless string) comes out of Newton with Re s at round-off level:
    # it is marginal, not unstable
    tol = 1e-9 * (1.0 + np.abs(roots))
    return Stability(roots, int(np.sum(roots.real > tol)))


def stabilities_of(models: Sequence[StringModel], strips: Sequence[Tuple[float, float, float]]) -> List[Stability]:
    """:func:`stability_of` of each model's Δ in its strip, all at once (one batched root search): the
    same roots as one at a time."""
    if not len(models):
        return []
    rects = [(re_min, re_max, -0.02 * im_max, im_max) for re_min, re_max, im_max in strips]
    return [_stability(r) for r in find_roots_batch(batch_determinant(models), rects, conjugate_symmetric=True)]


def velocity_weakening_stability(parameters: Optional[dict], speed_command: float, weight_on_bit: float,
                                 sections=None, top=None, modes: int = 8) -> Tuple[Stability, OperatingPoint]:
    """Linear stability of steady rotation with the velocity-weakening bit (bit.model 1)."""
    model, op = linearized_model(parameters, speed_command, weight_on_bit, sections, top)
    return stability_of(model.determinant, default_strip(model, modes)), op


def velocity_weakening_stabilities(points: Sequence[Tuple[Optional[dict], float, float, Optional[list]]],
                                   modes: int = 8) -> List[Optional[Tuple[Stability, OperatingPoint]]]:
    """:func:`velocity_weakening_stability` of many points ``(parameters, speed_command, weight_on_bit,
    sections)`` in one batched root search; None for a point without a steady rotation (where the single
    call raises ValueError)."""
    models, ops, where = [], [], []
    # The points of a map usually share their string (only inputs change): its parameters are checked and
    # its model built once; each point then needs only its operating point. linearized_model's values.
    strings: Dict[str, Any] = {}
    for i, (parameters, omega, weight, sections) in enumerate(points):
        key = repr((sorted((parameters or {}).items(), key=lambda kv: kv[0]), sections))
        if key not in strings:
            try:
                p = _params(parameters)
                strings[key] = (p, _string_damping(p, parameters, sections),
                                StringModel.from_parameters(parameters, sections))
            except ValueError:
                strings[key] = None  # invalid: no point of this string has a linearisation
        if strings[key] is None:
            continue
        p, damping, model = strings[key]
        try:
            op = _steady_rotation(p, partial(float, damping), omega, weight)
            model = model.with_(bit_damping=op.bit_damping)
        except ValueError:
            continue
        models.append(model)
        ops.append(op)
        where.append(i)
    out: List[Optional[Tuple[Stability, OperatingPoint]]] = [None] * len(points)
    for i, st, op in zip(where, stabilities_of(models, [default_strip(m, modes) for m in models]), ops):
        out[i] = (st, op)
    return out


# --- regenerative bit-rock interaction -------------------------------------------------------------------
@dataclass(frozen=True)
class BitRock:
    """Loop gains of the regenerative bit-rock law: K_a [1/s·(…)] , K_t, and the delay t_N [s]."""

    K_a: float
    K_t: float
    t_N: float

    @classmethod
    def from_bit(cls, a: float, zeta: float, epsilon: float, blades: int, rop: float, omega0: float,
                 zeta_a: float, zeta_t: float) -> BitRock:
        """From the bit radius ``a`` [m], the bit constant ζ, the intrinsic specific energy ε [Pa],
        ``blades`` N, the operating point (ROP v0 [m/s], ω0 [rad/s]) and the bottom impedances ζ_a, ζ_t."""
        for name, v in (("a", a), ("epsilon", epsilon), ("omega0", omega0), ("zeta_a", zeta_a), ("zeta_t", zeta_t)):
            if not (math.isfinite(v) and v > 0.0):
                raise ValueError(f"{name}: must be finite and > 0, got {v!r}")
        if int(blades) != blades or blades < 1:
            raise ValueError(f"blades: must be an integer >= 1, got {blades!r}")
        if not (math.isfinite(rop) and rop >= 0.0):
            raise ValueError(f"rop: must be finite and >= 0, got {rop!r}")
        N = int(blades)
        return cls(a * zeta * epsilon * N / zeta_a, 0.5 * a * a * epsilon * N * (rop / omega0) / zeta_t,
                   2.0 * math.pi / (N * omega0))


def _phi(s, t_N):
    s = np.asarray(s, dtype=complex)
    small = np.abs(s * t_N) < 1e-6
    safe = np.where(small, 1.0, s)
    x = s * t_N
    return np.where(small, t_N * (1 - x / 2 + x * x / 6), -np.expm1(-safe * t_N) / safe)


def _num_den(model: StringModel):
    """g = N/Δ with N, Δ entire: N(s) = −ζ_bit·(Ω_bit per unit bit load)·Δ(s)."""
    def num(s):
        A, B, C, D = model.chain(s)
        p, q = model._top_row(s)
        return -model.zeta_bit * (p * B - q * A)   # Ω_L·det = A·(−q) + B·p for load 1

    return num, model.determinant


class RegenerativeLoop:
    """The characteristic equation 1 − G_a(s) − G_t(s) = 0 of seed 000 for given strings and gains."""

    def __init__(self, axial: Optional[StringModel], torsional: Optional[StringModel], bit_rock: BitRock):
        if axial is None and torsional is None:
            raise ValueError("axial, torsional: at least one loop is needed")
        if not (math.isfinite(bit_rock.t_N) and bit_rock.t_N > 0.0):
            raise ValueError(f"t_N: must be finite and > 0, got {bit_rock.t_N!r}")
        self.axial, self.torsional, self.bit_rock = axial, torsional, bit_rock

    def G_a(self, s):
        if self.axial is None or self.bit_rock.K_a == 0.0:
            return np.zeros_like(np.asarray(s, dtype=complex))
        return -self.axial.g(s) * self.bit_rock.K_a * _phi(s, self.bit_rock.t_N)

    def G_t(self, s):
        if self.torsional is None or self.bit_rock.K_t == 0.0:
            return np.zeros_like(np.asarray(s, dtype=complex))
        return self.torsional.g(s) * self.bit_rock.K_t * _phi(s, self.bit_rock.t_N)

    def G(self, s):
        return self.G_a(s) + self.G_t(s)

    def characteristic(self, s):
        """Entire F(s) = Δ_a·Δ_t·(1 − G_a − G_t) (a missing loop contributes Δ = 1, N = 0)."""
        s = np.asarray(s, dtype=complex)
        phi = _phi(s, self.bit_rock.t_N)
        one = np.ones_like(s)
        if self.axial is not None:
            na, da = _num_den(self.axial)
            Na, Da = na(s), da(s)
        else:
            Na, Da = 0 * one, one
        if self.torsional is not None:
            nt, dt_ = _num_den(self.torsional)
            Nt, Dt = nt(s), dt_(s)
        else:
            Nt, Dt = 0 * one, one
        return Da * Dt + self.bit_rock.K_a * phi * Na * Dt - self.bit_rock.K_t * phi * Nt * Da

    def strip(self, modes: int = 8):
        """(re_min, re_max, im_max): the lowest ``modes`` modes of the slower loop; re_max also above
        the real root near s = K (G ≈ K/s for large real s, where g → 1)."""
        T = max(m.travel_time for m in (self.axial, self.torsional) if m is not None)
        gain = abs(self.bit_rock.K_a) + abs(self.bit_rock.K_t)
        return -2.0 / T, 20.0 / T + 4.0 * gain, (modes + 0.75) * math.pi / T

    def stability(self, modes: int = 8, strip=None) -> Stability:
        return stability_of(self.characteristic, strip or self.strip(modes))

    def loops(self, modes: int = 8) -> Dict[str, Stability]:
        """Stability of the axial loop alone (K_t = 0), the torsional loop alone (K_a = 0) and both."""
        br = self.bit_rock
        out = {"coupled": self.stability(modes)}
        if self.axial is not None:
            out["axial"] = RegenerativeLoop(self.axial, None, BitRock(br.K_a, 0.0, br.t_N)).stability(modes)
        if self.torsional is not None:
            out["torsional"] = RegenerativeLoop(None, self.torsional, BitRock(0.0, br.K_t, br.t_N)).stability(modes)
        return out


# --- maps and plots -------------------------------------------------------------------------------------
def stability_map(func: Callable[[float, float], Stability], x: Sequence[float], y: Sequence[float]):
    """Rightmost real part and unstable-root count over the grid x × y (arrays [len(y), len(x)])."""
    growth = np.full((len(y), len(x)), np.nan)
    count = np.zeros((len(y), len(x)), dtype=int)
    for i, yv in enumerate(y):
        for j, xv in enumerate(x):
            st = func(float(xv), float(yv))
            growth[i, j] = st.growth_rate
            count[i, j] = st.unstable_count
    return growth, count


def boundary_on_line(func: Callable[[float], Stability], lo: float, hi: float, tol: float = 1e-3) -> float:
    """The parameter in [lo, hi] where stability changes (bisection on the unstable count)."""
    s_lo, s_hi = func(lo).stable, func(hi).stable
    if s_lo == s_hi:
        raise ValueError(f"the stability does not change on [{lo:g}, {hi:g}] (stable = {s_lo} at both ends)")
    a, b = lo, hi
    while abs(b - a) > tol * max(1.0, abs(a), abs(b)):
        m = 0.5 * (a + b)
        if func(m).stable == s_lo:
            a = m
        else:
            b = m
    return 0.5 * (a + b)


def nyquist_plot(G: Callable, omega, path=None, critical: complex = 1.0, title: str = "", label: str = "G(jω)"):
    """Nyquist diagram of G(jω) (and its mirror image) with the critical point (+1 for 1 − G = 0)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    w = np.asarray(omega, dtype=float)
    g = np.asarray(G(1j * w))
    fig, ax = plt.subplots(figsize=(5.5, 5))
    ax.plot(g.real, g.imag, label=label)
    ax.plot(g.real, -g.imag, "--", color="C0", alpha=0.5)
    ax.plot([critical.real if isinstance(critical, complex) else critical], [0.0], "rx", ms=10, label="critical point")
    ax.set_xlabel("Re")
    ax.set_ylabel("Im")
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_aspect("equal", adjustable="datalim")
    if title:
        ax.set_title(title)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=120)
        plt.close(fig)
    return fig


def map_plot(x, y, values, path=None, xlabel="", ylabel="", title="", boundary=None, cbar_label=""):
    """Heat map of ``values[len(y), len(x)]`` with an optional boundary (list of (x, y) arrays) on top."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.5, 5))
    mesh = ax.pcolormesh(np.asarray(x), np.asarray(y), np.asarray(values), shading="nearest", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label=cbar_label)
    if boundary is not None:
        for k, (bx, by) in enumerate(boundary):
            ax.plot(bx, by, "w-", lw=2.0, label="linear stability boundary" if k == 0 else None)
        ax.legend(loc="upper right")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=120)
        plt.close(fig)
    return fig


# --- simulation from a perturbed steady state -------------------------------------------------------------
def perturbed_steady_state(parameters: Optional[dict], speed_command: float, weight_on_bit: float,
                           perturbation: float = 0.05, sections=None):
    """A :class:`drillstring.Simulator` at the steady rotation of :func:`operating_point` with the bit
    speed kicked by ``perturbation`` [rad/s]; returns (simulator, operating point)."""
    from ..simulator import Simulator

    op = operating_point(parameters, speed_command, weight_on_bit, sections)
    p = _params(parameters)
    sim = Simulator(parameters, sections=sections)
    sim.set_inputs({"topdrive.speed_command": float(speed_command), "bit.weight_on_bit": float(weight_on_bit)})
    grid = sim.grid
    z = np.asarray(grid["segment_impedance"], dtype=float)
    depth = np.asarray(grid["depth"], dtype=float)
    mid = 0.5 * (depth[1:] + depth[:-1])
    k = p["damping.viscous"]
    # torque along the string: T_b plus the damping torque of everything below (ρJ = ζ/c per metre)
    rhoJ = np.empty_like(z)
    for sec in grid["sections"]:
        a, n = sec["first_segment"], sec["cells"]
        rhoJ[a:a + n] = sec["impedance"] / sec["wave_speed"]
    cell = np.diff(depth)
    below = np.concatenate([np.cumsum((rhoJ * cell)[::-1])[::-1][1:], [0.0]]) + 0.5 * rhoJ * cell
    tau = op.bit_torque + k * op.bit_speed * below
    del mid
    w = np.full(len(depth), op.bit_speed)
    steady = lambda st: st.with_waves(tau + z * op.bit_speed, tau - z * op.bit_speed, w)
    sim.set_state(steady(sim.get_state()))
    sim.step(1)  # lets the lumped inertias record the steady wave torques
    sim.set_state(steady(sim.get_state()))
    w[-1] += perturbation
    sim.set_state(sim.get_state().with_waves(None, None, w))
    return sim, op


def simulated_growth(parameters: Optional[dict], speed_command: float, weight_on_bit: float, t_end: float,
                     perturbation: float = 0.05, sections=None, windows: int = 4) -> float:
    """Growth rate [1/s] of |bit speed − ω0| from a simulation started at the perturbed steady state:
    log of the ratio of the peak deviation in the last to the first of ``windows`` equal windows over their
    spacing (positive: growing). Saturation by stick-slip caps it, the sign is what matters."""
    sim, op = perturbed_steady_state(parameters, speed_command, weight_on_bit, perturbation, sections)
    rec = sim._core.run(sim.time + float(t_end), sim.dt, inputs={"topdrive.speed_command": float(speed_command),
                                                                  "bit.weight_on_bit": float(weight_on_bit)})
    return growth_of(np.asarray(rec["time"]) - rec["time"][0], np.asarray(rec["bit.speed"]) - op.bit_speed, windows,
                     kick=abs(perturbation))


def growth_of(time, deviation, windows: int = 4, kick: float = 0.0, amplification: float = 20.0) -> float:
    """Growth rate [1/s] of a deviation record: log(peak |deviation| of the last window / of the first)
    over their spacing; when the deviation grows beyond ``amplification``·``kick`` (a growing mode that
    saturates, e.g. in stick-slip), ln(amplification)/(time to get there) instead."""
    t = np.asarray(time, dtype=float)
    dev = np.abs(np.asarray(deviation, dtype=float))
    if kick > 0.0:
        hit = np.nonzero(dev >= amplification * kick)[0]
        if len(hit) and t[hit[0]] > t[0]:
            return float(math.log(amplification) / (t[hit[0]] - t[0]))
    parts = np.array_split(np.arange(len(dev)), windows)
    span = float(t[parts[-1][0]] - t[parts[0][0]])
    return float(math.log(max(dev[parts[-1]].max(), 1e-300) / max(dev[parts[0]].max(), 1e-300)) / span)
