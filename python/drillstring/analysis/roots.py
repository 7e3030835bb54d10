"""Zeros of analytic functions in a rectangle: argument principle (winding number), bisection, Newton.

For the characteristic functions here (entire quasi-polynomials such as Δ(s) of a string, or
Δ_a·Δ_t·(1 − G_a − G_t)) the number of zeros inside a rectangle is the winding number of f along its
boundary. The boundary is sampled adaptively until the phase changes by less than ``max_step`` between
neighbouring samples, the rectangle is bisected until each piece holds one zero, and Newton's method
(derivative by a central difference, valid because f is analytic) polishes it; a Newton result that
leaves its box is rejected and the box is split further. Nothing is guessed from a grid: a zero that the
winding number reports is found or an error is raised.

The work is vectorised: every contour segment of every rectangle being counted is refined together
(one call of f per refinement pass for all of them), the boxes of one bisection level are counted and
polished together, and :func:`find_roots_batch` does the same for many independent problems at once
(f then takes the problem index of each sample point). Each segment, box and Newton iteration follows
exactly the rule it would follow alone, so the zeros do not depend on what else is in the batch.
"""

from __future__ import annotations

import math
from typing import Callable, List, Optional, Sequence, Tuple

import numpy as np

Rect = Tuple[float, float, float, float]  # (re_min, re_max, im_min, im_max)

# f(s, problem) → values: the characteristic function of problem ``problem[i]`` at ``s[i]``. It may also have
# ``f.gathered(points, index, problem)`` = f(points[index], problem), for problems whose f shares the part that
# depends on s alone (the strings of one map): that part is then computed once per point of ``points``.
BatchFunction = Callable[[np.ndarray, np.ndarray], np.ndarray]

_ACTIVE, _DONE, _ZERO, _FAILED = 0, 1, 2, 3  # states of a contour segment being refined
_SHIFTS = 6  # attempts to move a rectangle's edges off a zero that lies on them


class RootFindingError(RuntimeError):
    pass


def _single(f: Callable) -> BatchFunction:
    return lambda s, problem: f(s)


def _same_rows(rows: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """(first, group): the index of the first of each distinct row of ``rows`` and the group of every row
    (rows[i] == rows[first[group[i]]]); by a lexicographic sort, much faster than np.unique(axis=0)."""
    order = np.lexsort(rows.T[::-1])
    ordered = rows[order]
    new = np.ones(len(rows), dtype=bool)
    new[1:] = (ordered[1:] != ordered[:-1]).any(axis=1)
    group = np.empty(len(rows), dtype=int)
    group[order] = np.cumsum(new) - 1
    return order[new], group


def _windings(F: BatchFunction, z0: np.ndarray, z1: np.ndarray, problem: np.ndarray, max_step: float,
              n0: int = 32, max_points: int = 400000) -> Tuple[np.ndarray, np.ndarray, List[str]]:
    """Total change of arg f along each segment z0[e] → z1[e] [rad], every segment refined adaptively.

    A piece of a segment is bisected while the phase step across it exceeds ``max_step`` or while the
    logarithmic derivative |f'/f| at either end times its length does: a zero at distance δ from the
    contour makes |f'/f| ≈ 1/δ at the samples near it, so it is resolved even when two zeros close to the
    edge leave the end values alike (the phase would turn by 2π unseen between two samples otherwise).

    Returns (winding per segment, state per segment: _DONE, _ZERO (a zero on or next to the segment) or
    _FAILED, the message of each failure ("" otherwise)). All segments are sampled in one flat array
    (sorted by segment, then by position) so that each refinement pass is one call of F.
    """
    E = len(z0)
    length = np.abs(z1 - z0)
    direction = (z1 - z0) / length
    step = 1e-7 * np.maximum(np.maximum(length, np.abs(z0)), np.maximum(np.abs(z1), 1e-300))
    winding = np.full(E, np.nan)
    state = np.full(E, _ACTIVE)
    messages = [""] * E

    def rates(both, e):
        both = np.asarray(both, dtype=complex)
        v, vh = both[:len(e)], both[len(e):]
        return v, np.abs((vh - v) / (step[e] * v))

    def sample(t, e):
        z = z0[e] + (z1[e] - z0[e]) * t
        pe = problem[e]
        return rates(F(np.concatenate([z, z + step[e] * direction[e]]), np.concatenate([pe, pe])), e)

    t0 = np.linspace(0.0, 1.0, n0 + 1)
    t = np.tile(t0, E)
    eid = np.repeat(np.arange(E), n0 + 1)
    gathered = getattr(F, "gathered", None)
    with np.errstate(divide="ignore", invalid="ignore"):
        if gathered is None:
            vals, rate = sample(t, eid)
        else:
            # The first samples of segments with the same end points (the same rectangle of many problems)
            # are the same points: evaluate the shared part there once. The points are computed by the
            # expressions of sample(), so every value is the one sample() gives.
            ends = np.stack([z0.real, z0.imag, z1.real, z1.imag], axis=1).view(np.uint64)  # bits: -0.0 ≠ 0.0
            first, gid = _same_rows(ends)
            zf = z0[first][:, None] + (z1[first] - z0[first])[:, None] * t0[None, :]
            points = np.concatenate([zf.ravel(), (zf + (step[first] * direction[first])[:, None]).ravel()])
            at = gid[eid] * (n0 + 1) + np.tile(np.arange(n0 + 1), E)
            pe = problem[eid]
            vals, rate = rates(gathered(points, np.concatenate([at, at + zf.size]), np.concatenate([pe, pe])), eid)
    while len(t):
        stop = np.zeros(E, dtype=bool)  # segments that end in this pass
        bad_finite = ~np.isfinite(vals)
        if bad_finite.any():
            for e in np.unique(eid[bad_finite]):
                state[e] = _FAILED
                messages[e] = f"f is not finite on the contour segment {complex(z0[e])} → {complex(z1[e])}"
                stop[e] = True
        mag = np.abs(vals)
        same = eid[1:] == eid[:-1]  # pair i, i+1 on one segment
        right = np.concatenate([np.where(same, mag[1:], mag[:-1]), mag[-1:]])
        left = np.concatenate([mag[:1], np.where(same, mag[:-1], mag[1:])])
        with np.errstate(invalid="ignore"):
            zero = (mag <= 1e-13 * np.maximum(right, left)) | (mag == 0.0)
        if zero.any():
            for e in np.unique(eid[zero]):
                if not stop[e]:
                    state[e] = _ZERO
                    stop[e] = True
        with np.errstate(divide="ignore", invalid="ignore"):
            d = np.angle(vals[1:] / vals[:-1])
            seg = np.diff(t) * length[eid[:-1]]
            bad = same & ((np.abs(d) > max_step) | (np.maximum(rate[1:], rate[:-1]) * seg > 2.0 * max_step))
        bad &= ~stop[eid[:-1]]
        starts = np.concatenate([[0], np.nonzero(~same)[0] + 1])
        ends = np.concatenate([starts[1:], [len(t)]])
        which = eid[starts]
        has_bad = np.zeros(E, dtype=bool)
        has_bad[eid[:-1][bad]] = True
        running = ~stop[which]
        finished = running & ~has_bad[which]
        if finished.any():  # the phase steps of each finished segment summed (pairs a .. b−2)
            a, b = starts[finished], ends[finished]
            csum = np.concatenate([[0.0], np.cumsum(np.where(same & np.isfinite(d), d, 0.0))])
            winding[which[finished]] = csum[b - 1] - csum[a]
        state[which[finished]] = _DONE
        stop[which[finished]] = True
        for e in which[running & has_bad[which] & (ends - starts > max_points)]:
            state[e] = _FAILED
            messages[e] = (f"contour segment {complex(z0[e])} → {complex(z1[e])} needs more than {max_points} "
                           "points (a zero very close to it?)")
            stop[e] = True
        keep = ~stop[eid]
        if not keep.all():
            # drop the segments that ended (a bad pair lies inside one running segment, so marking it by
            # its left sample survives the compression)
            bad_left = np.append(bad, False)[keep]
            t, eid, vals, rate = t[keep], eid[keep], vals[keep], rate[keep]
            if not len(t):
                break
            bad = bad_left[:-1]
        idx = np.nonzero(bad)[0]
        if not len(idx):
            continue
        mid = 0.5 * (t[idx] + t[idx + 1])
        with np.errstate(divide="ignore", invalid="ignore"):
            vm, rm = sample(mid, eid[idx])
        t = np.insert(t, idx + 1, mid)
        eid = np.insert(eid, idx + 1, eid[idx])
        vals = np.insert(vals, idx + 1, vm)
        rate = np.insert(rate, idx + 1, rm)
    return winding, state, messages


def _count_many(F: BatchFunction, rects: Sequence[Rect], problems: Sequence[int],
                max_step: float) -> List[Tuple[int, Rect]]:
    """(zero count, rectangle used) per rectangle: a rectangle with a zero on an edge is grown slightly
    (up to _SHIFTS times) and counted again."""
    out: List[Optional[Tuple[int, Rect]]] = [None] * len(rects)
    pending: List[Tuple[int, Rect]] = [(i, (float(r[0]), float(r[1]), float(r[2]), float(r[3])))
                                       for i, r in enumerate(rects)]
    for attempt in range(_SHIFTS):
        if not pending:
            break
        r = np.array([rect for _, rect in pending], dtype=float).reshape(-1, 4)
        # the corners (x0,y0), (x1,y0), (x1,y1), (x0,y1) and back, real and imaginary parts set exactly
        c = np.empty((len(pending), 5), dtype=complex)
        c.real = r[:, [0, 1, 1, 0, 0]]
        c.imag = r[:, [2, 2, 3, 3, 2]]
        prob = np.repeat(np.array([problems[i] for i, _ in pending], dtype=int), 4)
        winding, state, messages = _windings(F, c[:, :4].ravel(), c[:, 1:].ravel(), prob, max_step)
        state = state.reshape(-1, 4)
        # the edges in order, as counted one after the other: the first zero or failure decides
        undone = state != _DONE
        has_first = undone.any(axis=1)
        first = np.argmax(undone, axis=1)
        first_state = state[np.arange(len(pending)), first]
        n = winding.reshape(-1, 4).sum(axis=1) / (2.0 * math.pi)
        kk = np.round(n)
        with np.errstate(invalid="ignore"):
            failed = has_first & (first_state == _FAILED)
            not_integer = ~has_first & ~(np.abs(n - kk) <= 0.05)
        bad = np.nonzero(failed | not_integer)[0]
        if len(bad):  # the first box in order with a failure raises, as when counted one by one
            k = int(bad[0])
            if failed[k]:
                raise RootFindingError(messages[4 * k + int(first[k])])
            raise RootFindingError(f"winding number {n[k]:.3f} is not an integer on {pending[k][1]}")
        again: List[Tuple[int, Rect]] = []
        for k in np.nonzero(has_first)[0].tolist():  # a zero on this contour: shift the edges outwards
            i, (x0, x1, y0, y1) = pending[k]
            e = 1e-7 * (1 + abs(x1 - x0) + abs(y1 - y0)) * (attempt + 1) * math.pi
            again.append((i, (x0 - e, x1 + e, y0 - e, y1 + e)))
        for k in np.nonzero(~has_first)[0].tolist():
            i, rect = pending[k]
            out[i] = (int(kk[k]), rect)
        pending = again
    if pending:
        raise RootFindingError(f"a zero lies on the contour of {tuple(rects[pending[0][0]])}")
    return out  # type: ignore[return-value]


def count_zeros(f: Callable, rect: Rect, max_step: float = 0.5) -> int:
    """Number of zeros (with multiplicity) of the analytic ``f`` inside ``rect`` (none may lie on it)."""
    winding_rect = tuple(float(v) for v in rect)
    x0, x1, y0, y1 = winding_rect
    c = np.array([complex(x0, y0), complex(x1, y0), complex(x1, y1), complex(x0, y1), complex(x0, y0)])
    winding, state, messages = _windings(_single(f), c[:4], c[1:], np.zeros(4, dtype=int), max_step)
    for e in range(4):
        if state[e] == _FAILED:
            raise RootFindingError(messages[e])
        if state[e] == _ZERO:
            raise RootFindingError(f"a zero lies on the contour of {rect}")
    n = sum(float(w) for w in winding) / (2.0 * math.pi)
    k = int(round(n))
    if abs(n - k) > 0.05:
        raise RootFindingError(f"winding number {n:.3f} is not an integer on {rect}")
    return k


def _newton_many(F: BatchFunction, z: np.ndarray, problem: np.ndarray, tol: float = 1e-12,
                 max_iter: int = 60) -> np.ndarray:
    """Newton's method with a central-difference derivative from each start z[i] on problem[i]."""
    z = np.array(z, dtype=complex)
    active = np.arange(len(z))
    for _ in range(max_iter):
        if not len(active):
            break
        za, pa = z[active], problem[active]
        h = 1e-6 * (1.0 + np.abs(za))
        vals = np.asarray(F(np.concatenate([za, za + h, za - h]), np.concatenate([pa, pa, pa])), dtype=complex)
        m = len(za)
        fz, fp, fm = vals[:m], vals[m:2 * m], vals[2 * m:]
        with np.errstate(divide="ignore", invalid="ignore"):
            der = (fp - fm) / (2 * h)
            usable = (fz != 0) & (der != 0) & np.isfinite(der)
            dz = np.where(usable, fz / np.where(usable, der, 1.0), 0.0)
        znew = za - dz
        z[active] = np.where(usable, znew, za)
        converged = np.abs(dz) <= tol * (1.0 + np.abs(znew))
        active = active[usable & ~converged]
    return z


def newton(f: Callable, z: complex, tol: float = 1e-12, max_iter: int = 60) -> complex:
    """Newton's method with a central-difference derivative; returns the last iterate."""
    return complex(_newton_many(_single(f), np.array([z]), np.zeros(1, dtype=int), tol, max_iter)[0])


def find_roots_batch(F: BatchFunction, rects: Sequence[Rect], *, max_step: float = 0.5, tol: float = 1e-10,
                     conjugate_symmetric: bool = False, max_roots: int = 500) -> List[np.ndarray]:
    """:func:`find_roots` of many problems at once: ``F(s, problem)`` evaluates problem ``problem[i]`` at
    ``s[i]`` (arrays), ``rects[p]`` is the rectangle of problem p. Returns the zeros of each problem."""
    P = len(rects)
    checked = []
    for r in rects:
        x0, x1, y0, y1 = (float(v) for v in r)
        if not (x0 < x1 and y0 < y1):
            raise ValueError(f"rect: needs re_min < re_max and im_min < im_max, got {r}")
        checked.append((x0, x1, y0, y1))
    counted = _count_many(F, checked, list(range(P)), max_step)
    roots: List[List[complex]] = [[] for _ in range(P)]
    size0 = []
    level = []  # boxes of one bisection level: (rect, zero count, depth, problem)
    for p, (n, rect) in enumerate(counted):
        if n > max_roots:
            raise RootFindingError(f"{n} zeros in {rect}: more than max_roots = {max_roots}; use a smaller rectangle")
        size0.append(max(rect[1] - rect[0], rect[3] - rect[2]))
        level.append((rect, n, 0, p))
    while level:
        level = [b for b in level if b[1] > 0]
        polish = [b for b in level
                  if b[1] == 1 or max(b[0][1] - b[0][0], b[0][3] - b[0][2]) < 1e-9 * size0[b[3]]]
        split = [b for b in level if not (b[1] == 1 or max(b[0][1] - b[0][0], b[0][3] - b[0][2]) < 1e-9 * size0[b[3]])]
        if polish:
            starts = np.array([complex(0.5 * (r[0] + r[1]), 0.5 * (r[2] + r[3])) for r, _, _, _ in polish])
            probs = np.array([p for _, _, _, p in polish], dtype=int)
            zs = _newton_many(F, starts, probs, tol)
            ring = np.exp(2j * np.pi * np.arange(8) / 8)
            radius = np.array([0.5 * max(r[1] - r[0], r[3] - r[2]) for r, _, _, _ in polish])
            with np.errstate(all="ignore"):  # a Newton iterate that ran away is rejected below
                at = np.abs(np.asarray(F(zs, probs), dtype=complex))
                rings = (zs[:, None] + radius[:, None] * ring[None, :]).ravel()
                scale = np.max(np.abs(np.asarray(F(rings, np.repeat(probs, 8)), dtype=complex)).reshape(-1, 8),
                               axis=1)
            for i, ((a0, a1, b0, b1), k, depth, p) in enumerate(polish):
                z = complex(zs[i])
                w, h = a1 - a0, b1 - b0
                margin = 1e-9 * size0[p]
                inside = a0 - margin <= z.real <= a1 + margin and b0 - margin <= z.imag <= b1 + margin
                if inside and at[i] <= 1e-6 * max(1.0, float(scale[i])):
                    roots[p].extend([z] * k)
                    continue
                if max(w, h) < 1e-12 * size0[p] + 1e-300:
                    roots[p].extend([complex(0.5 * (a0 + a1), 0.5 * (b0 + b1))] * k)
                    continue
                split.append(((a0, a1, b0, b1), k, depth, p))
        for b in split:
            if b[2] > 200:
                raise RootFindingError("bisection did not isolate the zeros")
        # split the longer side, off-centre so as not to land on symmetric zeros
        halves = [_halves(b[0], 0.5013) for b in split]
        counts = _count_many(F, [part for hv in halves for part in hv],
                             [b[3] for b in split for _ in range(2)], max_step)
        nxt, retry = [], []
        for i, b in enumerate(split):
            (k1, r1), (k2, r2) = counts[2 * i], counts[2 * i + 1]
            if k1 + k2 != b[1]:
                retry.append(b)  # a zero on the split line moved by the shift: split elsewhere
            else:
                nxt.extend([(r1, k1, b[2] + 1, b[3]), (r2, k2, b[2] + 1, b[3])])
        if retry:
            halves = [_halves(b[0], 0.4711) for b in retry]
            counts = _count_many(F, [part for hv in halves for part in hv],
                                 [b[3] for b in retry for _ in range(2)], max_step)
            for i, b in enumerate(retry):
                (k1, r1), (k2, r2) = counts[2 * i], counts[2 * i + 1]
                if k1 + k2 != b[1]:
                    raise RootFindingError(f"inconsistent zero counts {k1} + {k2} != {b[1]} on {list(halves[i])}")
                nxt.extend([(r1, k1, b[2] + 1, b[3]), (r2, k2, b[2] + 1, b[3])])
        level = nxt
    result = []
    for p in range(P):
        out = np.array(roots[p], dtype=complex)
        if conjugate_symmetric:
            out = out[out.imag >= -1e-9 * (1 + np.abs(out))]
            out = np.where(np.abs(out.imag) <= 1e-9 * (1 + np.abs(out)), out.real + 0j, out)
        result.append(out[np.argsort(-out.real, kind="stable")])
    return result


def _halves(rect: Rect, at: float) -> Tuple[Rect, Rect]:
    a0, a1, b0, b1 = rect
    w, h = a1 - a0, b1 - b0
    if w >= h:
        m = a0 + w * at
        return (a0, m, b0, b1), (m, a1, b0, b1)
    m = b0 + h * at
    return (a0, a1, b0, m), (a0, a1, m, b1)


def find_roots(f: Callable, rect: Rect, *, max_step: float = 0.5, tol: float = 1e-10, conjugate_symmetric=False,
               max_roots: int = 500) -> np.ndarray:
    """All zeros of ``f`` in ``rect`` = (re_min, re_max, im_min, im_max), sorted by real part (rightmost
    first). ``conjugate_symmetric``: f(conj s) = conj f(s) (real coefficients); then only the zeros with
    Im ≥ 0 are returned (choose im_min slightly below 0 so real zeros are inside)."""
    return find_roots_batch(_single(f), [rect], max_step=max_step, tol=tol, conjugate_symmetric=conjugate_symmetric,
                            max_roots=max_roots)[0]


def rightmost_roots(f: Callable, im_max: float, re_min: float, re_max: float, count: int = 1,
                    conjugate_symmetric: bool = True, max_step: float = 0.5) -> np.ndarray:
    """The ``count`` rightmost zeros with re_min < Re s < re_max and |Im s| < im_max (fewer if there are
    fewer). For a delay equation the zeros to the right of re_min in a bounded strip are finitely many,
    so this is exact for that strip; choose re_max above any possible growth rate."""
    y0 = -0.02 * im_max if conjugate_symmetric else -im_max
    r = find_roots(f, (re_min, re_max, y0, im_max), conjugate_symmetric=conjugate_symmetric, max_step=max_step)
    return r[:count]
