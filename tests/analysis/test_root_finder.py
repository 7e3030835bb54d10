"""The argument-principle root finder on functions with known zeros."""

import math

import numpy as np
import pytest

from drillstring.analysis import RootFindingError, count_zeros, find_roots, rightmost_roots


def test_polynomial_zeros_exact():
    zeros = np.array([1.0, -2.0, 0.5 + 3.0j, 0.5 - 3.0j, -0.25 + 7.0j])
    f = lambda s: np.prod([s - z for z in zeros], axis=0)
    r = find_roots(f, (-5.0, 5.0, -10.0, 10.0))
    assert len(r) == 5
    for z in zeros:
        assert np.min(np.abs(r - z)) < 1e-10
    assert count_zeros(f, (0.0, 5.0, -10.0, 10.0)) == 3
    assert r[0].real == pytest.approx(1.0)


def test_neutral_chain_closed_form():
    # 1 + R e^{-2sT} = 0: s_k = ln(R)/(2T) + i(2k+1)π/(2T), a vertical chain (the neutral part of a string)
    R, T = 0.6, 0.37
    f = lambda s: 1.0 + R * np.exp(-2 * s * T)
    r = find_roots(f, (-3.0, 3.0, -1e-3, 60.0), conjugate_symmetric=True)
    k = np.arange(len(r))
    expect = math.log(R) / (2 * T) + 1j * (2 * k + 1) * math.pi / (2 * T)
    assert len(r) == int(60.0 // (math.pi / T) + (1 if (60.0 % (math.pi / T)) > math.pi / (2 * T) else 0))
    np.testing.assert_allclose(r[np.argsort(r.imag)], expect, atol=1e-10)


def test_hayes_delay_equation_crossing():
    # x' = −a x − b x(t − τ): s + a + b e^{-sτ} = 0 (b > a > 0); the rightmost pair crosses the imaginary
    # axis at ω = √(b² − a²), τ* = arccos(−a/b)/ω
    a, b = 1.0, 2.0
    w = math.sqrt(b * b - a * a)
    tau_c = math.acos(-a / b) / w
    for tau, stable in ((0.95 * tau_c, True), (1.05 * tau_c, False)):
        f = lambda s, tau=tau: s + a + b * np.exp(-s * tau)
        r = rightmost_roots(f, im_max=20.0, re_min=-3.0, re_max=3.0)
        assert (r[0].real < 0) == stable
        assert abs(r[0].imag - w) < 0.2
    f = lambda s: s + a + b * np.exp(-s * tau_c)
    r = rightmost_roots(f, im_max=20.0, re_min=-3.0, re_max=3.0)
    assert abs(r[0] - 1j * w) < 1e-9


def test_bad_rectangle_is_an_error():
    with pytest.raises(ValueError, match="rect: needs re_min < re_max"):
        find_roots(lambda s: s, (1.0, -1.0, 0.0, 1.0))
    with pytest.raises(RootFindingError, match="not finite"):
        find_roots(lambda s: np.exp(s) * np.inf, (-1.0, 1.0, -1.0, 1.0))


@pytest.mark.parametrize("z2", [0.3, 0.12, 0.1 + 1e-6])
def test_close_zeros_next_to_an_edge_are_all_found(z2):
    # two real zeros 3.5e-5 above the bottom edge and closer together than any initial sample spacing:
    # their phase turn of 2π happens between samples whose values look alike
    f = lambda s: (s - 0.1) * (s - z2) * np.exp(1.3 * s) * (s - (3 + 5j))
    rect = (-2.54, 27.5, -3.49e-5, 17.5)
    assert count_zeros(f, rect) == 3
    r = find_roots(f, rect)
    np.testing.assert_allclose(np.sort(r.real), sorted([0.1, z2, 3.0]), atol=1e-9)
