"""Top-drive controllers (drillstring.controllers over cpp/src/controllers.cpp): published tunings, the
discrete-time laws sample by sample, zero-order hold timing, limits, state, errors, and the closed loop
against the in-process string."""

from __future__ import annotations

import math
import struct

import numpy as np
import pytest

import drillstring as ds
from drillstring import _core
from drillstring import controllers as C

ZETA = ds.sections_of()[0]["impedance"]  # default 5" pipe
I_TD = 2000.0


def meas(sp=0.0, w=0.0, tau=0.0):
    return {"setpoint.speed": sp, "measured.speed": w, "measured.torque": tau}


# --- tunings ----------------------------------------------------------------------------------------
def test_published_tunings():
    s = C.StiffPI(ZETA, I_TD)
    assert s.tuning["kp"] == pytest.approx(100 * ZETA, rel=1e-15)
    assert s.tuning["ki"] == pytest.approx(5 * I_TD, rel=1e-15)
    t = C.SoftTorque(ZETA, I_TD, 0.3)
    assert t.tuning["kp"] == pytest.approx(4 * ZETA, rel=1e-15)
    # K_i = (2π f_c)² I_TD (N·m/rad), not the seeds' I_TD²
    assert t.tuning["ki"] == pytest.approx((2 * math.pi * 0.3) ** 2 * I_TD, rel=1e-15)
    z = C.ZTorque(ZETA, I_TD)
    assert z.tuning["kp"] == pytest.approx(20 * ZETA) and z.tuning["ki"] == pytest.approx(5 * I_TD)
    assert z.parameters["controller.inertia_compensation"] == 0.0
    g = C.StiffPI(ZETA, I_TD, kp=1234.0, ki=56.0)
    assert (g.tuning["kp"], g.tuning["ki"]) == (1234.0, 56.0)


def test_soft_torque_for_string_tunes_to_the_fundamental_frequency():
    params = {"pipe.length": 3000.0, "bha.length": 0.0, "bit.inertia": 300.0, "topdrive.inertia": 1500.0}
    c = C.SoftTorque.for_string(params)
    w1 = ds.natural_frequencies(parameters=params, top="clamped", bit_inertia=300.0, count=1)[0]
    assert c.parameters["controller.tuning_frequency"] == pytest.approx(w1 / (2 * math.pi), rel=1e-14)
    assert c.parameters["controller.topdrive_inertia"] == 1500.0
    assert c.pipe_impedance == pytest.approx(ds.sections_of(params)[0]["impedance"], rel=1e-15)
    # one section, clamped top, bit inertia: kL tan kL = ρJL/I_B
    sec = ds.sections_of(params)[0]
    k = w1 / sec["wave_speed"]
    L = 3000.0
    assert k * L * math.tan(k * L) == pytest.approx(sec["density"] * sec["polar_moment"] * L / 300.0, rel=1e-6)


# --- the discrete laws ------------------------------------------------------------------------------
def test_pi_law_sample_by_sample_and_zero_order_hold():
    h = 0.01
    c = C.StiffPI(ZETA, I_TD, sample_period=h, kp=10.0, ki=3.0)
    e = 0.5
    outs = []
    for k in range(5):
        # several calls per period: only the first at or after each instant samples
        for sub in (0.0, 0.3 * h, 0.7 * h):
            u = c.step(k * h + sub, meas(sp=1.0, w=1.0 - e))
            outs.append(u)
        assert c._core.samples == k + 1
    expected = [10.0 * e + 3.0 * h * e * (k + 1) for k in range(5)]
    assert outs[::3] == pytest.approx(expected, rel=1e-15)
    assert outs[1::3] == outs[::3] and outs[2::3] == outs[::3]  # held between samples


def test_a_long_call_interval_takes_every_missed_sample_with_the_held_measurement():
    h = 0.01
    a = C.StiffPI(ZETA, I_TD, sample_period=h, kp=0.0 + 1.0, ki=2.0)
    b = a.copy()
    a.step(0.0, meas(sp=1.0))
    ua = a.step(0.05, meas(sp=1.0))  # instants 0.01 ... 0.05
    for k in range(6):
        ub = b.step(k * h, meas(sp=1.0))
    assert ua == ub and a._core.samples == 6


def test_ztorque_filters_and_delay_step_response():
    h, flp, fhp, delay = 0.01, 2.0, 0.1, 0.03
    c = C.ZTorque(ZETA, I_TD, sample_period=h, lowpass_frequency=flp, highpass_frequency=fhp,
                  measurement_delay=delay, inertia_compensation=0.0, torque_feedforward=0.0, kp=1.0, ki=1e-30)
    a, b, d = math.exp(-2 * math.pi * flp * h), math.exp(-2 * math.pi * fhp * h), 3
    assert c.tuning["delay_samples"] == d
    c.step(0.0, meas(tau=0.0))  # at rest
    lp, hp_in, hp, line = 0.0, 0.0, 0.0, [0.0] * d
    for k in range(1, 30):
        tau = 1000.0  # a torque step at sample 1
        u = c.step(k * h, meas(tau=tau))
        lp = a * lp + (1 - a) * tau
        line.append(lp)
        tf = line.pop(0)
        hp = b * (hp + tf - hp_in)
        hp_in = tf
        cmd = 0.0 - hp / ZETA
        assert c.speed_command == pytest.approx(cmd, rel=1e-13, abs=1e-15)
        assert u == pytest.approx(cmd, rel=1e-9, abs=1e-15)  # kp = 1, speed 0, integral negligible
        if k <= d:
            assert u == 0.0  # the delay holds the measurement back d samples exactly


def test_ztorque_inertia_compensation_and_feedforward_sample_law():
    h, kp, ki, kappa, gamma = 0.01, 300.0, 50.0, 0.7, 0.9
    c = C.ZTorque(ZETA, I_TD, sample_period=h, highpass_frequency=0.0, kp=kp, ki=ki,
                  inertia_compensation=kappa, torque_feedforward=gamma)
    rng = np.random.default_rng(7)
    integral, prev = 0.0, None
    for k in range(50):
        sp, w, tau = 3.0 + rng.normal(), 3.0 + rng.normal(), 5e3 + 1e3 * rng.normal()
        u = c.step(k * h, meas(sp, w, tau))
        cmd = sp - tau / ZETA  # no filters: the measured torque itself
        prev = cmd if prev is None else prev
        e = cmd - w
        integral += ki * h * e
        expected = kp * e + integral + kappa * I_TD * (cmd - prev) / h + gamma * tau
        assert u == pytest.approx(expected, rel=1e-12)
        prev = cmd


def test_sampled_ztorque_is_nearly_passive_up_to_nyquist_and_less_so_when_stiffer():
    h = 0.01
    f = np.linspace(0.01, 0.5 / h, 2000)
    default = C.ZTorque(ZETA, I_TD, sample_period=h).reflectivity(f)
    stiff = C.ZTorque(ZETA, I_TD, sample_period=h, kp=100 * ZETA, inertia_compensation=1.0).reflectivity(f)
    assert default.max() < 1.05
    assert stiff.max() > 1.3  # a hold lag h/2 against a stiff loop: the drive feeds high frequencies
    assert np.all(C.StiffPI(ZETA, I_TD, sample_period=h).reflectivity(f[:-1]) <= 1.0 + 1e-12)


def test_ztorque_ideal_is_the_pipe_impedance():
    c = C.ZTorque(ZETA, I_TD, highpass_frequency=0.0, inertia_compensation=1.0)
    f = np.logspace(-2, 1, 50)
    z = c.impedance(f, continuous=True)
    assert np.allclose(z, ZETA, rtol=1e-12)
    assert np.max(c.reflectivity(f, continuous=True)) < 1e-12
    # sampled: the hold's phase lag is the only reflection left, small below 1 Hz at h = 10 ms
    assert np.max(c.reflectivity(f[f < 1.0])) < 0.04
    assert c.reflectivity(0.01) < 1e-6


def test_torque_limit_and_anti_windup():
    h = 0.01
    lim = 500.0
    c = C.StiffPI(ZETA, I_TD, sample_period=h, kp=100.0, ki=1000.0, torque_limit=lim)
    free = C.StiffPI(ZETA, I_TD, sample_period=h, kp=100.0, ki=1000.0)
    for k in range(100):  # a large error for 1 s: saturated throughout
        u = c.step(k * h, meas(sp=10.0))
        assert abs(u) <= lim
    assert u == lim and c._core.saturated
    integral = c.get_state().integral
    assert integral <= lim  # conditional integration: no wind-up beyond the limit
    # error reverses: the limited controller leaves the limit at once
    u = c.step(100 * h, meas(sp=0.0, w=1.0))
    assert u == pytest.approx(-100.0 + integral - 1000.0 * h, rel=1e-12)
    assert u < lim
    del free


def test_state_copy_restore_and_bytes_continue_identically():
    c = C.ZTorque(ZETA, I_TD, lowpass_frequency=3.0, measurement_delay=0.05, torque_limit=2e4)
    rng = np.random.default_rng(1)
    data = rng.normal(size=(200, 3)) * [1, 1, 1000]
    for k in range(100):
        c.step(k * 0.01, meas(*data[k]))
    snap, raw = c.get_state(), c.serialize_state()
    twin = c.copy()
    ref = [c.step(k * 0.01, meas(*data[k])) for k in range(100, 200)]
    c.set_state(snap)
    assert [c.step(k * 0.01, meas(*data[k])) for k in range(100, 200)] == ref
    c.deserialize_state(raw)
    assert [c.step(k * 0.01, meas(*data[k])) for k in range(100, 200)] == ref
    assert [twin.step(k * 0.01, meas(*data[k])) for k in range(100, 200)] == ref
    with pytest.raises(ValueError, match="magic"):
        c.deserialize_state(b"garbage bytes here")
    with pytest.raises(ValueError, match="truncated"):
        c.deserialize_state(raw[:-9])
    other = C.ZTorque(ZETA, I_TD, measurement_delay=0.02)
    with pytest.raises(ValueError, match="delay line"):
        other.set_state(snap)


# --- errors -----------------------------------------------------------------------------------------
@pytest.mark.parametrize("make,message", [
    (lambda: C.StiffPI(-1.0, I_TD), r"controller.pipe_impedance: must be in \(0, "),
    (lambda: C.StiffPI(ZETA, -5.0), r"controller.topdrive_inertia: must be in \[0, "),
    (lambda: C.StiffPI(ZETA, I_TD, sample_period=0.0), r"controller.sample_period: must be in \(0, 10\]"),
    (lambda: C.StiffPI(ZETA, I_TD, kp=float("nan")), "controller.kp: must be finite"),
    (lambda: C.SoftTorque(ZETA, I_TD, 0.0), "controller.tuning_frequency: must be > 0 for controller.type 1"),
    (lambda: C.ZTorque(ZETA, I_TD, measurement_delay=-0.1), r"controller.measurement_delay: must be in \[0, 100\]"),
    (lambda: C.ZTorque(ZETA, I_TD, inertia_compensation=3.0), r"controller.inertia_compensation: must be in \[0, 2\]"),
    (lambda: C.Controller({"controller.type": 3}), r"controller.type: must be in \[0, 2\], got 3"),
    (lambda: C.Controller({"controller.type": 1.5}), "controller.type: must be an integer"),
    (lambda: C.Controller({"controller.kpp": 1.0}), "unknown controller parameter 'controller.kpp'"),
    (lambda: C.Controller({"controller.kp": "x"}), "controller.kp: must be a number"),
])
def test_invalid_parameters_name_the_parameter_and_range(make, message):
    with pytest.raises(ValueError, match=message):
        make()


def test_invalid_measurements_and_time():
    c = C.StiffPI(ZETA, I_TD)
    with pytest.raises(ValueError, match="measured.torque: must be finite"):
        c.step(0.0, meas(tau=float("inf")))
    with pytest.raises(ValueError, match="missing 'measured.speed'"):
        c.step(0.0, {"setpoint.speed": 1.0, "measured.torque": 0.0})
    c.step(1.0, meas())
    with pytest.raises(ValueError, match="time: must not go back"):
        c.step(0.5, meas())


# --- closed loop ------------------------------------------------------------------------------------
SHORT = {"pipe.length": 1000.0, "bha.length": 0.0, "solver.cell_length": 25.0, "bit.inertia": 100.0}


def test_closed_loop_stiff_pi_tracks_the_set_point():
    damped = {**SHORT, "damping.viscous": 0.5}
    c = C.StiffPI.for_string(damped)
    res = C.closed_loop(c, damped, t_end=40.0, setpoint=([0.0, 2.0], [0.0, 6.0]))
    assert res["setpoint.speed"][-1] == 6.0
    # no friction: at steady state the integral holds the speed, the (damped) string turns rigidly
    assert res["topdrive.speed"][-1] == pytest.approx(6.0, abs=2e-3)
    late = res.time >= 30.0
    assert np.mean(res["bit.speed"][late]) == pytest.approx(6.0, abs=2e-2)
    # the steady motor torque balances the viscous damping torque k_t·ρJL·ω of the rigid string
    sec = ds.sections_of(damped)[0]
    assert res["motor_torque"][-1] == pytest.approx(0.5 * sec["density"] * sec["polar_moment"] * 1000.0 * 6.0, rel=0.03)
    # the motor torque applied is what the controller returned
    assert res["motor_torque"][0] == 0.0


def test_closed_loop_with_a_callable_equals_the_same_law_in_python():
    h = None
    c = C.StiffPI(ZETA, I_TD, kp=2000.0, ki=500.0, sample_period=0.01)
    sim = ds.Simulator({**SHORT, "topdrive.mode": 0})
    h = 4 * sim.dt
    c = C.StiffPI(ZETA, I_TD, kp=2000.0, ki=500.0, sample_period=h)
    state = {"i": 0.0}

    def pi(t, m):
        e = m["setpoint.speed"] - m["measured.speed"]
        state["i"] += 500.0 * h * e
        return 2000.0 * e + state["i"]

    a = C.closed_loop(c, SHORT, t_end=5.0, setpoint=3.0, communication_step=h)
    b = C.closed_loop(pi, SHORT, t_end=5.0, setpoint=3.0, communication_step=h)
    assert np.allclose(a["bit.speed"], b["bit.speed"], rtol=1e-12, atol=1e-12)
    assert np.allclose(a["motor_torque"], b["motor_torque"], rtol=1e-12, atol=1e-9)


def test_closed_loop_refuses_other_top_drive_modes_and_bad_controllers():
    with pytest.raises(ValueError, match="topdrive.mode"):
        C.closed_loop(C.StiffPI(ZETA, I_TD), {"topdrive.mode": 1}, t_end=1.0, setpoint=1.0)
    with pytest.raises(ValueError, match="controller"):
        C.closed_loop(42, SHORT, t_end=1.0, setpoint=1.0)
    with pytest.raises(ValueError, match="not a number"):
        C.closed_loop(lambda t, m: "x", SHORT, t_end=1.0, setpoint=1.0)
    with pytest.raises(ValueError, match="motor_torque is the controller's output"):
        C.closed_loop(C.StiffPI(ZETA, I_TD), SHORT, t_end=1.0, setpoint=1.0, inputs={"topdrive.motor_torque": 1.0})


def test_a_restored_state_whose_sample_counter_or_first_time_does_not_fit_is_refused():
    """The endless-loop reproducers: a sample counter of INT64_MIN or a first sample time of -1e300 made
    step() loop for good (the sample instant never passed t); they are refused on restore, and a state that
    is consistent keeps working."""
    c = _core.Controller({"controller.sample_period": 0.01})
    for k in range(5):
        c.step(k * 0.01, 5.0, 4.0, 1e3)
    raw = c.serialize_state()  # magic (8), version (u64), flags (u64), samples (i64), first time (f64), ...
    for offset, fmt, value, match in ((24, "<q", -2**63, "sample count"), (24, "<q", 10**12, "do not fit"),
                                      (32, "<d", -1e300, "do not fit"), (32, "<d", float("nan"), "non-finite"),
                                      (16, "<Q", 9, "invalid flags")):
        b = bytearray(raw)
        struct.pack_into(fmt, b, offset, value)
        with pytest.raises(ValueError, match=match):
            c.deserialize_state(bytes(b))
    c.deserialize_state(raw)
    assert c.samples == 5
    c.step(0.05, 5.0, 4.0, 1e3)
