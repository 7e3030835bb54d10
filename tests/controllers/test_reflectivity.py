"""Top-drive reflectivity: the analytic R(f) of the three controllers against the seeds' statements, and
the reflection measured in simulation (up- and down-going waves at the top) against the analytic R."""

from __future__ import annotations

import math

import numpy as np
import pytest

import drillstring as ds
from drillstring import controllers as C
from drillstring import reflectivity as R

ZETA = ds.sections_of()[0]["impedance"]
I_TD = 2000.0
F_C = 0.224  # about the default string's fundamental frequency (clamped top)


def test_stiff_pi_reflects_almost_everything_over_the_band():
    c = C.StiffPI(ZETA, I_TD)
    f = np.logspace(-2, 1, 200)
    r = R.reflectivity(c, f)
    assert np.all(r > 0.97)
    # Z_L = K_p + j(I_TD ω − K_i/ω): R ≥ (K_p − ζ_p)/(K_p + ζ_p) = 99/101, reached where the inertia and
    # the integral cancel, ω = sqrt(K_i/I_TD) = sqrt(5) rad/s
    rc = R.reflectivity(c, f, continuous=True)
    assert np.all(rc >= 99 / 101 - 1e-12)
    assert R.reflectivity(c, math.sqrt(5.0) / (2 * math.pi), continuous=True) == pytest.approx(99 / 101, rel=1e-12)


@pytest.mark.parametrize("f_c", [0.15, F_C, 0.6])
def test_tuned_pi_has_its_minimum_at_f_c_equal_to_the_gain_mismatch(f_c):
    c = C.SoftTorque(ZETA, I_TD, f_c, sample_period=1e-3)
    kp = c.tuning["kp"]
    expected = abs(kp - ZETA) / (kp + ZETA)  # = 3/5 for K_p = 4 ζ_p
    assert expected == pytest.approx(0.6, rel=1e-15)
    # analog controller: exactly at f_c
    assert R.reflectivity(c, f_c, continuous=True) == pytest.approx(expected, rel=1e-12)
    f = np.linspace(0.5 * f_c, 2 * f_c, 20001)
    r = R.reflectivity(c, f, continuous=True)
    assert f[np.argmin(r)] == pytest.approx(f_c, rel=2e-4)
    assert r.min() == pytest.approx(expected, rel=1e-7)
    # sampled at 1 ms: the hold shifts it only slightly
    rs = R.reflectivity(c, f)
    assert f[np.argmin(rs)] == pytest.approx(f_c, rel=1e-2)
    assert rs.min() == pytest.approx(expected, rel=2e-3)


def test_ztorque_stays_below_the_tuned_pi_over_a_wider_band():
    soft = C.SoftTorque(ZETA, I_TD, F_C)
    ideal = dict(kp=100 * ZETA, inertia_compensation=1.0)  # stiff speed loop, inertia compensated
    for z, f_max in ((C.ZTorque(ZETA, I_TD), 2.5),  # defaults: K_p = 20 ζ_p, no inertia compensation
                     (C.ZTorque(ZETA, I_TD, **ideal), 5.0),
                     (C.ZTorque(ZETA, I_TD, lowpass_frequency=5.0, measurement_delay=0.02, **ideal), 4.0)):
        f = np.logspace(-1.5, np.log10(f_max), 400)  # 0.03 Hz ... f_max
        rz, rs = R.reflectivity(z, f), R.reflectivity(soft, f)
        assert np.all(rz < rs)
        # the band where R < 0.7 (the tuned PI's is a narrow notch around f_c)
        width_z = np.ptp(np.log(f[rz < 0.7]))
        width_s = np.ptp(np.log(f[rs < 0.7]))
        assert width_z > 5 * width_s
    # inertia compensation widens the band: at 1 Hz
    assert R.reflectivity(C.ZTorque(ZETA, I_TD, **ideal), 1.0) < 0.1 < R.reflectivity(C.ZTorque(ZETA, I_TD), 1.0)
    # instrumentation limits ZTorque: the delay and low-pass make R grow at high frequency (> 1: the drive
    # then feeds energy into the string)
    z = C.ZTorque(ZETA, I_TD, lowpass_frequency=5.0, measurement_delay=0.02, **ideal)
    assert R.reflectivity(z, 6.0) > 1.0 > R.reflectivity(C.ZTorque(ZETA, I_TD, **ideal), 6.0)
    # tracking limits it at low frequency: below the high-pass cut-off the drive follows the set-point
    assert R.reflectivity(C.ZTorque(ZETA, I_TD, highpass_frequency=0.05), 0.01) > 0.9


def test_plot_reflectivity_writes_a_figure(tmp_path):
    path = tmp_path / "r.png"
    R.plot_reflectivity({"stiff": C.StiffPI(ZETA, I_TD), "soft": C.SoftTorque(ZETA, I_TD, F_C),
                         "ztorque": C.ZTorque(ZETA, I_TD)}, path=path, measured={"soft": ([F_C], [0.6])})
    assert path.stat().st_size > 10_000


def test_reflectivity_errors():
    with pytest.raises(ValueError, match="frequency: must be finite and > 0"):
        R.reflectivity(C.StiffPI(ZETA, I_TD), [0.1, -1.0])
    with pytest.raises(ValueError, match="controller"):
        R.reflectivity(lambda t, m: 0.0, 0.1)
    with pytest.raises(ValueError, match="at most 1e5 m"):
        R.measure_reflectivity(C.StiffPI(ZETA, I_TD), 0.5, settle_time=40.0)


def _dt():
    return ds.Simulator({"bha.length": 0.0, "pipe.length": 1000.0}).dt


CASES = [
    ("stiff", lambda h: C.StiffPI(ZETA, I_TD, sample_period=h), (0.2, 1.0)),
    ("soft", lambda h: C.SoftTorque(ZETA, I_TD, F_C, sample_period=h), (0.1, F_C, 0.5)),
    ("ztorque", lambda h: C.ZTorque(ZETA, I_TD, sample_period=h, lowpass_frequency=5.0, measurement_delay=6 * h),
     (0.1, 1.0)),
    ("ztorque-compensated", lambda h: C.ZTorque(ZETA, I_TD, sample_period=h, kp=100 * ZETA, inertia_compensation=1.0,
                                                lowpass_frequency=5.0), (0.3, 1.0)),
]


@pytest.mark.parametrize("name,make,freqs", CASES, ids=[c[0] for c in CASES])
def test_simulated_reflection_agrees_with_the_analytic_reflectivity(name, make, freqs):
    c = make(3 * _dt())  # samples on solver steps
    for f in freqs:
        r_sim, details = R.measure_reflectivity(c, f, return_details=True)
        r = float(R.reflectivity(c, f))
        assert r_sim == pytest.approx(r, rel=0.02, abs=2e-3), (name, f)
        # the excitation really is the incident wave of the given amplitude
        assert abs(details["incident"]) == pytest.approx(1000.0, rel=1e-3)


def test_simulated_reflection_of_a_python_controller():
    # a plain callable called every solver step dt: a damper c·(ω_sp − ω) on the inertia, held over each
    # step: Z_L = I jω + c·(1 − e^{−jωdt})/(jωdt)
    c, f, dt = 3.0 * ZETA, 0.4, _dt()
    r = R.measure_reflectivity(lambda t, m: c * (m["setpoint.speed"] - m["measured.speed"]), f,
                               topdrive_inertia=I_TD, settle_time=10.0, window=5.0)
    s = 2j * math.pi * f
    z = I_TD * s + c * (1 - np.exp(-s * dt)) / (s * dt)
    assert r == pytest.approx(abs((z - ZETA) / (z + ZETA)), rel=2e-3)
