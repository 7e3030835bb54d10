"""Transfer functions of drillstring.analysis against closed forms, the core's modes and simulations."""

import math

import numpy as np
import pytest

import drillstring as ds
from drillstring.analysis import Line, StringModel, bode_plot, compare_lumped, torsional_lines

SEED002 = {"pipe.length": 1172.0, "bha.length": 0.0, "material.density": 7983.193277,
           "pipe.inner_diameter": 0.108568, "bit.inertia": 89.0, "well.inclination": 0.0, "bit.model": 0}


def _bisect(f, a, b, n=200):
    fa = f(a)
    for _ in range(n):
        m = 0.5 * (a + b)
        if (f(m) > 0) == (fa > 0):
            a, fa = m, f(m)
        else:
            b = m
    return 0.5 * (a + b)


def test_natural_frequencies_equal_core_and_closed_form():
    p = dict(SEED002, **{"topdrive.mode": 1})
    model = StringModel.from_parameters(p)
    w = model.natural_frequencies(5)
    core = ds.natural_frequencies(parameters=p, bit_inertia=89.0, count=5)
    np.testing.assert_allclose(w, core, rtol=1e-9)
    # kL·tan(kL) = ρJL/I_B, ω = kL/T
    T = model.travel_time
    ratio = model.lines[0].zeta * T / 89.0
    closed = [_bisect(lambda x: x * math.tan(x) - ratio, n * math.pi + 1e-12, n * math.pi + math.pi / 2 - 1e-12) / T
              for n in range(5)]
    np.testing.assert_allclose(w, closed, rtol=1e-9)


@pytest.mark.parametrize("top,top_inertia", [("clamped", 0.0), ("free", 800.0)])
def test_natural_frequencies_two_sections(top, top_inertia):
    p = {"pipe.length": 2000.0, "bha.length": 300.0, "bit.inertia": 10.0}
    model = StringModel(torsional_lines(p), top=top, top_inertia=top_inertia, bit_inertia=10.0)
    core = ds.natural_frequencies(parameters=p, top="inertia" if top_inertia else top, top_inertia=top_inertia,
                                  bit_inertia=10.0, count=6)
    np.testing.assert_allclose(model.natural_frequencies(6), core, rtol=1e-9)


def test_single_section_g_is_the_reflection_formula():
    # g(s) = (1 − R e^{−2sT}) / (1 + R e^{−2sT}),  R = (c_a − ζ)/(c_a + ζ): clamped → tanh, matched → 1
    zeta, T = 300.0, 0.37
    s = np.array([0.3 + 2.0j, -0.2 + 11.0j, 1.5 + 0.1j, 0.05 + 40.0j])
    for ca in (2000.0, zeta, 50.0):
        R = (ca - zeta) / (ca + zeta)
        e = np.exp(-2 * s * T)
        expect = (1 - R * e) / (1 + R * e)
        got = StringModel([Line(zeta, T)], top=ca).g(s)
        np.testing.assert_allclose(got, expect, rtol=1e-12)
    np.testing.assert_allclose(StringModel([Line(zeta, T)], top="clamped").g(s), np.tanh(s * T), rtol=1e-12)
    np.testing.assert_allclose(StringModel([Line(zeta, T)], top=zeta).g(s), 1.0, rtol=1e-13)


def test_two_sections_joint_reflection():
    # A string of two sections with a matched top: the wave sent up from the bit meets only the joint.
    # Ω_b/T_b = −(1/ζ2)(1 − r e^{−2sT2})/(1 + r e^{−2sT2})... with r = (ζ1 − ζ2)/(ζ1 + ζ2) seen from below.
    z1, z2, T1, T2 = 300.0, 2000.0, 0.7, 0.06
    s = np.array([0.4 + 3.0j, 0.1 + 17.0j])
    r = (z1 - z2) / (z1 + z2)
    e = np.exp(-2 * s * T2)
    expect = (1 - r * e) / (1 + r * e)
    got = StringModel([Line(z1, T1), Line(z2, T2)], top=z1).g(s)
    np.testing.assert_allclose(got, expect, rtol=1e-12)


def test_callable_top_impedance_equals_number():
    s = np.array([0.2 + 5.0j, 1.0 + 1.0j])
    lines = torsional_lines({"pipe.length": 1500.0})
    a = StringModel(lines, top=2000.0, bit_inertia=50.0).g(s)
    b = StringModel(lines, top=lambda s: 2000.0 + 0 * s, bit_inertia=50.0).g(s)
    c = StringModel(lines, top=lambda s: 2000.0 + 300.0 * s, bit_inertia=50.0).g(s)
    d = StringModel(lines, top=2000.0, top_inertia=300.0, bit_inertia=50.0).g(s)
    np.testing.assert_allclose(a, b, rtol=1e-14)
    np.testing.assert_allclose(c, d, rtol=1e-13)


def _pulse_response(p, input_name, t_end=60.0, dt_out=0.002, sigma=0.03, amplitude=1.0, outputs=("bit.speed",)):
    t = np.arange(0.0, t_end + dt_out / 2, dt_out)
    u = amplitude * np.exp(-0.5 * ((t - 0.3) / sigma) ** 2)
    res = ds.simulate(p, t_end=t_end, output_interval=dt_out, inputs={input_name: (t, u)})
    om = 2 * np.pi * np.fft.rfftfreq(len(t), dt_out)
    U = np.fft.rfft(u)
    band = np.abs(U) >= 1e-12 * np.abs(U).max()  # beyond the pulse's band the ratio is noise
    return om[band], {o: np.fft.rfft(res[o])[band] / U[band] for o in outputs}


def _check(om, measured, model_h, freqs, tol):
    worst = []
    for w in freqs:
        k = int(np.argmin(abs(om - w)))
        ratio = measured[k] / model_h[k]
        worst.append(max(abs(abs(ratio) - 1), abs(np.angle(ratio))))
        assert abs(abs(ratio) - 1) < tol, (w, abs(ratio))
        assert abs(np.angle(ratio)) < tol, (w, np.angle(ratio))
    print("worst relative error", max(worst))


def test_frequency_response_from_simulation_viscous_top():
    # topdrive.mode 2: a Gaussian pulse on the speed command; bit speed / command against c_a·g-model
    p = dict(SEED002, **{"topdrive.mode": 2, "topdrive.coupling_damping": 2000.0, "solver.cell_length": 5.0})
    model = StringModel.from_parameters(p)
    om, H = _pulse_response(p, "topdrive.speed_command")
    h = 2000.0 * model.frequency_response(np.maximum(om, 1e-9))
    modes = StringModel.from_parameters(dict(p, **{"topdrive.mode": 1})).natural_frequencies(4)
    freqs = list(modes) + [0.5, 4.0, 12.0, 20.0, 30.0]
    _check(om, H["bit.speed"], h, freqs, 0.01)


def test_frequency_response_from_simulation_inertia_top_with_damping():
    # topdrive.mode 0: motor-torque pulse into a top-drive inertia, two sections, distributed damping
    p = {"topdrive.mode": 0, "topdrive.inertia": 600.0, "pipe.length": 1800.0, "bha.length": 200.0,
         "bit.inertia": 20.0, "damping.viscous": 0.3, "bit.model": 0, "well.inclination": 0.0,
         "solver.cell_length": 5.0}
    model = StringModel.from_parameters(p)
    assert model.top == "free" and model.top_inertia == 600.0 and model.damping == 0.3
    om, H = _pulse_response(p, "topdrive.motor_torque", t_end=80.0, amplitude=1000.0,
                            outputs=("bit.speed", "topdrive.speed"))
    w = np.maximum(om, 1e-9)
    modes = model.with_(damping=0.0).natural_frequencies(4)
    freqs = list(modes) + [0.7, 3.0, 9.0]
    _check(om, H["bit.speed"], model.frequency_response(w, "bit.speed"), freqs, 0.02)
    _check(om, H["topdrive.speed"], model.frequency_response(w, "topdrive.speed"), freqs, 0.02)


def test_mode_shape_uniform_clamped_is_a_sine():
    model = StringModel([Line(300.0, 0.4, 1200.0)], top="clamped", bit_inertia=0.0)
    w1 = model.natural_frequencies(1)[0]
    assert w1 == pytest.approx(math.pi / 2 / 0.4, rel=1e-10)  # quarter wave
    x, om, tau = model.mode_shape(w1)
    np.testing.assert_allclose(om, np.sin(w1 * x / 3000.0), atol=1e-9)


def test_lumped_matches_first_mode_only():
    p = dict(SEED002, **{"topdrive.mode": 1})
    model = StringModel.from_parameters(p)
    lumped = model.lumped()
    w = model.natural_frequencies(2)
    w_lumped = math.sqrt(lumped.stiffness / lumped.inertia)
    assert w_lumped == pytest.approx(w[0], rel=0.01)  # heavy bit: one DOF is good for the first mode
    dist, lump = compare_lumped(model.with_(damping=0.05), np.array([0.3 * w[0], w[1]]), "bit.speed")
    # clamped top: the response to the speed command at low frequency is ≈ 1 in both
    assert abs(dist[0]) == pytest.approx(abs(lump[0]), rel=0.02)
    assert abs(dist[1]) > 20 * abs(lump[1])  # the second mode is missing from the lumped model


def test_bode_plot_writes(tmp_path):
    model = StringModel.from_parameters(dict(SEED002, **{"topdrive.mode": 2, "topdrive.coupling_damping": 2000.0}))
    w = np.logspace(-1, 2, 300)
    d, l = compare_lumped(model, w)
    bode_plot(w, [d, l], ["distributed", "lumped"], path=tmp_path / "bode.png")
    assert (tmp_path / "bode.png").stat().st_size > 10000


def test_errors_name_the_parameter():
    with pytest.raises(ValueError, match="top: must be"):
        StringModel([Line(300.0, 0.4)], top="stiff")
    with pytest.raises(ValueError, match=r"lines\[0\].travel_time: must be finite and > 0"):
        StringModel([Line(300.0, -1.0)])
    with pytest.raises(ValueError, match="bit_inertia"):
        StringModel([Line(300.0, 0.4)], bit_inertia=-1.0)
    with pytest.raises(ValueError, match="output: must be one of"):
        StringModel([Line(300.0, 0.4)]).response(1j, "bit.sped")
    with pytest.raises(ValueError, match="natural_frequencies needs a lossless top"):
        StringModel([Line(300.0, 0.4)], top=2000.0).natural_frequencies()


def test_rational_pi_top_equals_callable_and_keeps_the_determinant_entire():
    from drillstring.analysis import pi_top
    from drillstring.analysis.roots import count_zeros, find_roots

    lines = torsional_lines({"pipe.length": 2000.0, "bha.length": 200.0})
    zeta = lines[0].zeta
    kp, ki, itd = 4.0 * zeta, 8000.0, 2000.0
    rational = StringModel(lines, top=pi_top(kp, ki, itd), bit_inertia=30.0, damping=0.1)
    callable_ = StringModel(lines, top=lambda s: kp + ki / s + itd * s, bit_inertia=30.0, damping=0.1)
    w = np.array([0.3, 1.7, 5.0, 13.0])
    np.testing.assert_allclose(rational.frequency_response(w), callable_.frequency_response(w), rtol=1e-11)
    np.testing.assert_allclose(rational.g(1j * w), callable_.g(1j * w), rtol=1e-11)
    np.testing.assert_allclose(rational.lumped().frequency_response(w), callable_.lumped().frequency_response(w),
                               rtol=1e-11)
    rect = (-1.0, 1.0, -0.2, 12.0)
    # the callable's k_i/s pole at s = 0 counts −1 in the argument principle; the rational form has none
    assert count_zeros(callable_.determinant, rect) == count_zeros(rational.determinant, rect) - 1
    roots = find_roots(rational.determinant, rect, conjugate_symmetric=True)
    assert len(roots) >= 3 and np.all(roots.real < 0)  # damped string, PI top: all modes decay
    d = np.abs(callable_.determinant(roots)) / np.abs(callable_.determinant(roots + 0.05))
    assert np.all(d < 1e-7)
    with pytest.raises(ValueError, match="ki: must be finite and >= 0"):
        pi_top(1.0, -1.0)


def test_axial_lines_use_young_modulus():
    from drillstring.analysis import axial_lines

    p = {"pipe.length": 1000.0, "bha.length": 0.0}
    sec = ds.sections_of(p)[0]
    (line,) = axial_lines(p, young_modulus=200e9)
    area = math.pi / 4 * (sec["outer_diameter"] ** 2 - sec["inner_diameter"] ** 2)
    assert line.zeta == pytest.approx(area * math.sqrt(200e9 * sec["density"]), rel=1e-14)
    assert line.travel_time == pytest.approx(1000.0 / math.sqrt(200e9 / sec["density"]), rel=1e-14)
    s = np.array([0.2 + 3.0j, 1.0 + 30.0j])
    np.testing.assert_allclose(StringModel([line], top="clamped").g(s), np.tanh(s * line.travel_time), rtol=1e-12)
    with pytest.raises(ValueError, match="young_modulus: must be finite and > 0"):
        axial_lines(p, young_modulus=0.0)
