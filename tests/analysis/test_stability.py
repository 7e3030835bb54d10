"""Linear stability (velocity-weakening bit, regenerative bit-rock loop) against closed forms and simulation."""

import math

import numpy as np
import pytest

import drillstring as ds
from drillstring.analysis import (BitRock, RegenerativeLoop, StringModel, axial_lines, boundary_on_line,
                                  nyquist_plot, operating_point, simulated_growth, stability_map,
                                  torsional_lines, velocity_weakening_stability)

W_SEED = 97347.0


@pytest.fixture(scope="module")
def seed002():
    return ds.load_case(str(__import__("pathlib").Path(__file__).parents[2] / "examples" / "saldivar_mondie.toml")).parameters


def test_operating_point_balances_torque(seed002):
    op = operating_point(seed002, 10.0, W_SEED)
    # c_a (Ω − ω0) = T_b(ω0) with T_b = c_b ω + W R_b (μ_c + (μ_s − μ_c) e^{−γω})
    tb = 0.03 * op.bit_speed + W_SEED * 0.155575 * (0.5 + 0.3 * math.exp(-0.9 * op.bit_speed))
    assert 2000.0 * (10.0 - op.bit_speed) == pytest.approx(tb, rel=1e-12)
    assert op.bit_damping == pytest.approx(0.03 - W_SEED * 0.155575 * 0.3 * 0.9 * math.exp(-0.9 * op.bit_speed),
                                           rel=1e-12)
    with pytest.raises(ValueError, match="bit.weight_on_bit: W = 97347 N has no steady rotation"):
        operating_point(seed002, 4.0, W_SEED)
    with pytest.raises(ValueError, match="topdrive.speed_command: the linear analysis needs a forward speed > 0"):
        operating_point(seed002, 0.0, W_SEED)


def test_linearised_roots_are_zeros_of_the_determinant(seed002):
    st, op = velocity_weakening_stability(seed002, 8.0, W_SEED)
    model = StringModel.from_parameters(seed002, bit_damping=op.bit_damping)
    d = model.determinant(st.roots)
    scale = np.abs(model.determinant(st.roots + 0.1))
    assert np.all(np.abs(d) < 1e-8 * scale)
    assert st.unstable_count == 1 and not st.stable  # W = 97,347 N, Ω = 8 rad/s: one growing mode
    assert st.rightmost.imag == pytest.approx(2.45, abs=0.05)  # near the first mode (2.5 rad/s)


def test_boundary_on_speed_line_agrees_with_simulation(seed002):
    """Seed-002 string at W = 97,347 N, topdrive.mode 2: on the line Ω = 7 … 9.5 rad/s the steady rotation
    loses stability where the rightmost root crosses Re s = 0; simulations started from the steady state
    with a 0.01 rad/s kick grow below that speed and decay above it (same grid interval)."""
    line = lambda om: velocity_weakening_stability(seed002, om, W_SEED)[0]
    omega_c = boundary_on_line(line, 7.0, 9.5, tol=1e-4)
    assert 8.0 < omega_c < 8.5
    grid = [7.0, 7.5, 8.0, 8.5, 9.0, 9.5]
    simulated = [simulated_growth(seed002, om, W_SEED, t_end=40.0, perturbation=0.01) for om in grid]
    linear = [line(om).growth_rate for om in grid]
    assert [g > 0 for g in simulated] == [om < omega_c for om in grid]
    assert [g > 0 for g in linear] == [om < omega_c for om in grid]
    # near the boundary (small amplitudes, no saturation) the rates agree quantitatively
    for om, gs, gl in zip(grid, simulated, linear):
        if om >= 8.0:
            assert gs == pytest.approx(gl, abs=0.02), om
    # the crossing root is on the imaginary axis
    assert abs(line(omega_c).rightmost.real) < 2e-3


def test_weight_line_boundary(seed002):
    line = lambda w: velocity_weakening_stability(seed002, 8.0, w)[0]
    w_c = boundary_on_line(line, 40e3, 120e3)
    assert 80e3 < w_c < 100e3
    assert line(0.97 * w_c).stable and not line(1.03 * w_c).stable


def _torsion(damping=0.2):
    return StringModel(torsional_lines({}), top=2000.0, bit_inertia=20.0, damping=damping)


def test_regenerative_roots_solve_the_characteristic_equation():
    t = _torsion()
    a = StringModel(axial_lines({}), top="clamped", bit_inertia=0.0, damping=0.2)
    loop = RegenerativeLoop(a, t, BitRock(K_a=8.0, K_t=3.0, t_N=2 * math.pi / (3 * 10.0)))
    st = loop.stability()
    assert len(st.roots) > 3
    res = np.abs(1.0 - loop.G(st.roots))
    assert np.all(res < 1e-6), res
    loops = loop.loops()
    assert set(loops) == {"coupled", "axial", "torsional"}
    # each loop alone is the same equation with the other gain set to zero
    lt = RegenerativeLoop(None, t, BitRock(0.0, 3.0, loop.bit_rock.t_N)).stability()
    np.testing.assert_allclose(loops["torsional"].roots, lt.roots, atol=1e-9)


def test_torsional_loop_crossing_is_on_the_axis():
    t = _torsion()
    tN = 2 * math.pi / (3 * 10.0)
    f = lambda k: RegenerativeLoop(None, t, BitRock(0.0, k, tN)).stability()
    assert f(0.0).stable  # the damped string alone
    k_c = boundary_on_line(f, 0.0, 20.0, tol=1e-7)
    root = f(k_c).rightmost
    assert abs(root.real) < 1e-4
    loop = RegenerativeLoop(None, t, BitRock(0.0, k_c, tN))
    assert abs(1.0 - loop.G_t(1j * root.imag)) < 1e-3
    # Nyquist: G_t(jω) passes through +1 at the crossing frequency
    w = np.linspace(0.1, 40.0, 4000)
    g = loop.G_t(1j * w)
    assert np.min(np.abs(g - 1.0)) < 2e-3


def test_bitrock_gains_from_bit_parameters():
    br = BitRock.from_bit(a=0.1, zeta=0.6, epsilon=60e6, blades=4, rop=0.005, omega0=12.0, zeta_a=7.7e5,
                          zeta_t=300.0)
    assert br.K_a == pytest.approx(0.1 * 0.6 * 60e6 * 4 / 7.7e5)
    assert br.K_t == pytest.approx(0.5 * 0.01 * 60e6 * 4 * (0.005 / 12.0) / 300.0)
    assert br.t_N == pytest.approx(2 * math.pi / 48.0)
    with pytest.raises(ValueError, match="blades: must be an integer >= 1"):
        BitRock.from_bit(0.1, 0.6, 60e6, 0, 0.005, 12.0, 7.7e5, 300.0)


def test_stability_map_and_nyquist(tmp_path):
    t = _torsion()
    a = StringModel(axial_lines({}), top="clamped", damping=0.2)
    tN = 2 * math.pi / 30.0
    ka = [0.0, 2.0]
    kt = [0.0, 1.0, 40.0]
    growth, count = stability_map(lambda x, y: RegenerativeLoop(a, t, BitRock(x, y, tN)).stability(), ka, kt)
    assert growth.shape == (3, 2) and count[0, 0] == 0
    assert count[2, 0] > 0  # a strong torsional loop is unstable
    loop = RegenerativeLoop(a, t, BitRock(2.0, 1.0, tN))
    nyquist_plot(loop.G, np.linspace(0.05, 60, 2000), path=tmp_path / "nyq.png")
    assert (tmp_path / "nyq.png").stat().st_size > 5000
