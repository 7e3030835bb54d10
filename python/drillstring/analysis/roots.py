"""Zeros of analytic functions in a rectangle: argument principle (winding number), bisection, Newton.

For the characteristic functions here (entire quasi-polynomials such as Δ(s) of a string, or
Δ_a·Δ_t·(1 − G_a − G_t)) the number of zeros inside a rectangle is the winding number of f along its
boundary. The boundary is sampled adaptively until the phase changes by less than ``max_step`` between
neighbouring samples, the rectangle is bisected until each piece holds one zero, and Newton's method
(derivative by a central difference, valid because f is analytic) polishes it; a Newton result that
leaves its box is rejected and the box is split further. Nothing is guessed from a grid: a zero that the
winding number reports is found or an error is raised.
"""

from __future__ import annotations

import math
from typing import Callable, List, Tuple

import numpy as np

Rect = Tuple[float, float, float, float]  # (re_min, re_max, im_min, im_max)


class RootFindingError(RuntimeError):
    pass


class _ZeroOnContour(Exception):
    pass


def _edge_winding(f, z0: complex, z1: complex, max_step: float, n0: int = 32, max_points: int = 400000) -> float:
    """Total change of arg f along the segment z0 → z1 [rad], adaptively refined.

    A piece of the segment is bisected while the phase step across it exceeds ``max_step`` or while the
    logarithmic derivative |f'/f| at either end times its length does: a zero at distance δ from the
    contour makes |f'/f| ≈ 1/δ at the samples near it, so it is resolved even when two zeros close to the
    edge leave the end values alike (the phase would turn by 2π unseen between two samples otherwise).
    """
    length = abs(z1 - z0)
    direction = (z1 - z0) / length
    h = 1e-7 * max(length, abs(z0), abs(z1), 1e-300)

    def sample(t):
        z = z0 + (z1 - z0) * t
        both = np.asarray(f(np.concatenate([z, z + h * direction])), dtype=complex)
        v, vh = both[:len(z)], both[len(z):]
        return v, np.abs((vh - v) / (h * v))

    t = np.linspace(0.0, 1.0, n0 + 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        vals, rate = sample(t)
    while True:
        if not np.all(np.isfinite(vals)):
            raise RootFindingError(f"f is not finite on the contour segment {z0} → {z1}")
        mag = np.abs(vals)
        neighbours = np.maximum(np.concatenate([mag[1:], mag[-1:]]), np.concatenate([mag[:1], mag[:-1]]))
        if np.any(mag <= 1e-13 * neighbours) or np.any(mag == 0.0):
            raise _ZeroOnContour()
        d = np.angle(vals[1:] / vals[:-1])
        seg = np.diff(t) * length
        bad = (np.abs(d) > max_step) | (np.maximum(rate[1:], rate[:-1]) * seg > 2.0 * max_step)
        if not bad.any():
            return float(np.sum(d))
        if len(t) > max_points:
            raise RootFindingError(f"contour segment {z0} → {z1} needs more than {max_points} points "
                                   "(a zero very close to it?)")
        idx = np.nonzero(bad)[0]
        mid = 0.5 * (t[idx] + t[idx + 1])
        with np.errstate(divide="ignore", invalid="ignore"):
            vm, rm = sample(mid)
        t = np.insert(t, idx + 1, mid)
        vals = np.insert(vals, idx + 1, vm)
        rate = np.insert(rate, idx + 1, rm)


def count_zeros(f: Callable, rect: Rect, max_step: float = 0.5) -> int:
    """Number of zeros (with multiplicity) of the analytic ``f`` inside ``rect`` (none may lie on it)."""
    x0, x1, y0, y1 = rect
    corners = [complex(x0, y0), complex(x1, y0), complex(x1, y1), complex(x0, y1), complex(x0, y0)]
    total = sum(_edge_winding(f, corners[i], corners[i + 1], max_step) for i in range(4))
    n = total / (2.0 * math.pi)
    k = int(round(n))
    if abs(n - k) > 0.05:
        raise RootFindingError(f"winding number {n:.3f} is not an integer on {rect}")
    return k


def newton(f: Callable, z: complex, tol: float = 1e-12, max_iter: int = 60) -> complex:
    """Newton's method with a central-difference derivative; returns the last iterate."""
    for _ in range(max_iter):
        h = 1e-6 * (1.0 + abs(z))
        fz, fp, fm = np.asarray(f(np.array([z, z + h, z - h])), dtype=complex)
        if fz == 0:
            return z
        der = (fp - fm) / (2 * h)
        if der == 0 or not np.isfinite(der):
            return z
        dz = fz / der
        z = z - dz
        if abs(dz) <= tol * (1.0 + abs(z)):
            return z
    return z


def _count_robust(f, rect, max_step):
    # shift an edge slightly if a zero sits on it
    x0, x1, y0, y1 = rect
    for k in range(6):
        try:
            return count_zeros(f, (x0, x1, y0, y1), max_step), (x0, x1, y0, y1)
        except _ZeroOnContour:
            e = 1e-7 * (1 + abs(x1 - x0) + abs(y1 - y0)) * (k + 1) * math.pi
            x0, x1, y0, y1 = x0 - e, x1 + e, y0 - e, y1 + e
    raise RootFindingError(f"a zero lies on the contour of {rect}")


def find_roots(f: Callable, rect: Rect, *, max_step: float = 0.5, tol: float = 1e-10, conjugate_symmetric=False,
               max_roots: int = 500) -> np.ndarray:
    """All zeros of ``f`` in ``rect`` = (re_min, re_max, im_min, im_max), sorted by real part (rightmost
    first). ``conjugate_symmetric``: f(conj s) = conj f(s) (real coefficients); then only the zeros with
    Im ≥ 0 are returned (choose im_min slightly below 0 so real zeros are inside)."""
    x0, x1, y0, y1 = (float(v) for v in rect)
    if not (x0 < x1 and y0 < y1):
        raise ValueError(f"rect: needs re_min < re_max and im_min < im_max, got {rect}")
    n, rect = _count_robust(f, (x0, x1, y0, y1), max_step)
    if n > max_roots:
        raise RootFindingError(f"{n} zeros in {rect}: more than max_roots = {max_roots}; use a smaller rectangle")
    roots: List[complex] = []
    stack = [(rect, n, 0)]
    size0 = max(rect[1] - rect[0], rect[3] - rect[2])
    while stack:
        (a0, a1, b0, b1), k, depth = stack.pop()
        if k == 0:
            continue
        w, h = a1 - a0, b1 - b0
        if k == 1 or max(w, h) < 1e-9 * size0:
            z = newton(f, complex(0.5 * (a0 + a1), 0.5 * (b0 + b1)), tol)
            margin = 1e-9 * size0
            inside = a0 - margin <= z.real <= a1 + margin and b0 - margin <= z.imag <= b1 + margin
            if inside and abs(f(np.array([z]))[0]) <= 1e-6 * max(1.0, _scale(f, z, w, h)):
                roots.extend([z] * k)
                continue
            if max(w, h) < 1e-12 * size0 + 1e-300:
                roots.extend([complex(0.5 * (a0 + a1), 0.5 * (b0 + b1))] * k)
                continue
        if depth > 200:
            raise RootFindingError("bisection did not isolate the zeros")
        # split the longer side, off-centre so as not to land on symmetric zeros
        if w >= h:
            m = a0 + w * 0.5013
            parts = [(a0, m, b0, b1), (m, a1, b0, b1)]
        else:
            m = b0 + h * 0.5013
            parts = [(a0, a1, b0, m), (a0, a1, m, b1)]
        k1, r1 = _count_robust(f, parts[0], max_step)
        # the second part is what is left (the shifted first part may overlap slightly: recount it)
        k2, r2 = _count_robust(f, parts[1], max_step)
        if k1 + k2 != k:
            # a zero on the split line moved by the shift: recount with a different split
            m2 = (a0 + w * 0.4711) if w >= h else (b0 + h * 0.4711)
            parts = [(a0, m2, b0, b1), (m2, a1, b0, b1)] if w >= h else [(a0, a1, b0, m2), (a0, a1, m2, b1)]
            k1, r1 = _count_robust(f, parts[0], max_step)
            k2, r2 = _count_robust(f, parts[1], max_step)
            if k1 + k2 != k:
                raise RootFindingError(f"inconsistent zero counts {k1} + {k2} != {k} on {parts}")
        stack.append((r1, k1, depth + 1))
        stack.append((r2, k2, depth + 1))
    out = np.array(roots, dtype=complex)
    if conjugate_symmetric:
        out = out[out.imag >= -1e-9 * (1 + np.abs(out))]
        out = np.where(np.abs(out.imag) <= 1e-9 * (1 + np.abs(out)), out.real + 0j, out)
    return out[np.argsort(-out.real, kind="stable")]


def _scale(f, z, w, h):
    ring = z + 0.5 * max(w, h) * np.exp(2j * np.pi * np.arange(8) / 8)
    return float(np.max(np.abs(f(ring))))


def rightmost_roots(f: Callable, im_max: float, re_min: float, re_max: float, count: int = 1,
                    conjugate_symmetric: bool = True, max_step: float = 0.5) -> np.ndarray:
    """The ``count`` rightmost zeros with re_min < Re s < re_max and |Im s| < im_max (fewer if there are
    fewer). For a delay equation the zeros to the right of re_min in a bounded strip are finitely many,
    so this is exact for that strip; choose re_max above any possible growth rate."""
    y0 = -0.02 * im_max if conjugate_symmetric else -im_max
    r = find_roots(f, (re_min, re_max, y0, im_max), conjugate_symmetric=conjugate_symmetric, max_step=max_step)
    return r[:count]
