"""The autodriller (drillstring.autodriller.AutoDriller) closing the hoist loop around the string with the
regenerative bit: steady drilling at the WOB set-point and at the bit law's analytic rate of penetration,
the surface WOB off by exactly the axial drag, the undamped 30 RPM case held on average where a prescribed
feed piles up weight, the torque limiter taking over, ROP mode, the state round-trip, and errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

import drillstring as ds
from drillstring import controllers as C
from drillstring.autodriller import AutoDriller, autodriller_variables, tuning_for_string

# Damped enough that drilling settles in a minute (as tests/test_physics_bit_rock.py); coarse cells.
STEADY = {"axial.enabled": 1, "bit.model": 2, "topdrive.mode": 1, "initial.speed": 10.0, "solver.cell_length": 50.0,
          "damping.viscous": 0.5, "damping.axial_viscous": 0.5, "bit.cutter_ratio": 0.1}
# The case: the default (undamped) string at 30 RPM with the default bit.
UNDAMPED = {"axial.enabled": 1, "bit.model": 2, "topdrive.mode": 1, "initial.speed": math.pi,
            "solver.cell_length": 50.0}


def drill(params, autodriller, t_end, **kw):
    w = params["initial.speed"]
    return C.closed_loop(None, params, t_end=t_end, autodriller=autodriller, communication_step=0.1,
                         inputs={"topdrive.speed_command": w}, **kw)


def window(res, t0, t1=math.inf):
    m = (res.time > t0) & (res.time <= t1)
    return {name: res[name][m] for name in res.names}


def bit_law(params):
    q = {**ds.defaults(), **params}
    a, eps, zeta = q["bit.radius"], q["bit.specific_energy"], q["bit.cutter_ratio"]
    return a, eps, zeta, q["bit.contact_strength"] * a * q["bit.wearflat_length"]


def steady_rop(params, wob, omega):
    """The regenerative bit's steady state: d = 2πV/ω per revolution, W = aζε·d + σal."""
    a, eps, zeta, wf = bit_law(params)
    return omega * (wob - wf) / (2.0 * math.pi * a * zeta * eps)


def string_mass(params):
    return sum(s["density"] * math.pi / 4 * (s["outer_diameter"] ** 2 - s["inner_diameter"] ** 2) * s["length"]
               for s in ds.sections_of(params))


@pytest.mark.parametrize("wob_source", [0, 1])
def test_steady_drilling_holds_the_wob_and_drills_at_the_bit_laws_steady_rate(wob_source):
    setpoint = 12e3
    ad = AutoDriller.for_string(STEADY, filter_time=1.0, wob_source=wob_source)
    r = window(drill(STEADY, ad, 120.0, weight_on_bit=setpoint), 110.0)
    wob, rop, omega = r["bit.weight"].mean(), r["bit.rate_of_penetration"].mean(), r["bit.speed"].mean()
    assert np.ptp(r["bit.weight"]) < 1e-3 * wob  # settled
    assert rop == pytest.approx(steady_rop(STEADY, wob, omega), rel=1e-6)
    assert r["hoist.velocity"].mean() == pytest.approx(rop, rel=1e-4)  # the block feeds what the bit drills
    if wob_source == 1:  # downhole WOB: the set-point itself
        assert wob == pytest.approx(setpoint, rel=1e-4)
    else:  # off-bottom hook load − hook load also carries the viscous axial drag k_a·m·v of the moving string
        # (to 10 %: on coarse cells the grid's travel time, and with it the lumped damping, is rounded)
        drag = STEADY["damping.axial_viscous"] * string_mass(STEADY) * rop
        assert setpoint - wob == pytest.approx(drag, rel=0.1)
        assert abs(wob / setpoint - 1.0) < 0.05


def test_steady_drilling_with_little_axial_drag_holds_the_surface_wob_within_2_percent():
    params = {**STEADY, "damping.axial_viscous": 0.2}  # (0.1 is too little: the axial loop then cycles)
    ad = AutoDriller.for_string(params, filter_time=1.0)
    res = drill(params, ad, 150.0, weight_on_bit=12e3)
    r = window(res, 130.0)
    assert r["bit.weight"].mean() == pytest.approx(12e3, rel=0.02)
    assert r["bit.rate_of_penetration"].mean() == pytest.approx(
        steady_rop(params, r["bit.weight"].mean(), r["bit.speed"].mean()), rel=1e-4)
    assert ad.off_bottom_hook_load == res["hook.load"][0]  # taken at the first sample: hanging, bit touching


def test_undamped_30_rpm_case_keeps_the_wob_bounded_and_its_mean_near_the_set_point():
    setpoint = 50e3
    # A prescribed feed of 30 m/h: the bit drills slower than it is fed and the weight piles up, minute by
    # minute. (The regime is chaotic: the last minute's mean is 190–220 kN in builds that differ by round-off.)
    fed = ds.simulate(UNDAMPED, t_end=240.0, output_interval=0.1,
                      inputs={"hoist.velocity": 30.0 / 3600.0, "topdrive.speed_command": math.pi})
    minutes = [fed["bit.weight"][(fed["time"] > t0) & (fed["time"] <= t0 + 60.0)].mean() for t0 in (60.0, 120.0, 180.0)]
    assert minutes[0] < minutes[1] < minutes[2]
    assert minutes[2] > 3.0 * setpoint
    # The autodriller: stick-slip and bit bouncing remain, the mean WOB is held.
    res = drill(UNDAMPED, AutoDriller.for_string(UNDAMPED), 600.0, weight_on_bit=setpoint)
    r = window(res, 200.0)
    assert r["bit.weight"].mean() == pytest.approx(setpoint, rel=0.10)
    # The regime is chaotic: 200 s means wander more (by up to 30 % on other grids), but do not drift.
    for t0, t1 in ((200.0, 400.0), (400.0, 600.0)):
        w = window(res, t0, t1)
        assert w["bit.weight"].mean() == pytest.approx(setpoint, rel=0.4)
        assert np.mean(w["bit.speed"] == 0.0) > 0.05  # still sticking: the autodriller is no cure for that
    assert r["bit.weight"].max() < 40.0 * setpoint  # impacts, but no pile-up
    assert r["hook.load"].mean() > 0.9 * res["hook.load"][0]
    assert 0.0 < r["bit.rate_of_penetration"].mean() < 30.0 / 3600.0


def test_torque_limiter_takes_over_when_a_higher_set_point_would_exceed_the_limit():
    # (downhole WOB here, so that the set-point is the bit's weight without the axial drag)
    base = drill(STEADY, AutoDriller.for_string(STEADY, filter_time=1.0, wob_source=1), 120.0, weight_on_bit=12e3)
    torque_12k = window(base, 110.0)["topdrive.torque"].mean()
    limit = torque_12k + 400.0
    ad = AutoDriller.for_string(STEADY, filter_time=1.0, torque_limit=limit, max_velocity=0.05, wob_source=1)
    # the set-point raised from 12 kN to 20 kN at 60 s
    res = drill(STEADY, ad, 200.0, weight_on_bit=([0.0, 60.0, 60.1], [12e3, 12e3, 20e3]))
    before, after = window(res, 50.0, 60.0), window(res, 190.0)
    assert before["bit.weight"].mean() == pytest.approx(12e3, rel=0.02)
    assert before["topdrive.torque"].mean() < limit
    assert after["topdrive.torque"].mean() == pytest.approx(limit, rel=2e-3)  # the torque at its limit
    assert 12e3 < after["bit.weight"].mean() < 0.9 * 20e3  # the WOB below its set-point
    assert ad.loop == "torque"
    # Without the limit the set-point is held on average, with more torque (20 kN at this speed is past
    # the stability limit of steady drilling: the WOB swings about its mean).
    free = drill(STEADY, AutoDriller.for_string(STEADY, filter_time=1.0, max_velocity=0.05, wob_source=1), 300.0,
                 weight_on_bit=([0.0, 60.0, 60.1], [12e3, 12e3, 20e3]))
    late = window(free, 150.0)
    assert late["bit.weight"].mean() == pytest.approx(20e3, rel=0.05)
    assert late["topdrive.torque"].mean() > limit + 500.0


def test_rop_mode_holds_the_rate_of_penetration_and_the_wob_follows_from_the_bit_law():
    target = 0.008  # m/s, about 29 m/h
    ad = AutoDriller.for_string(STEADY, mode="ROP", filter_time=1.0)
    r = window(drill(STEADY, ad, 150.0, rate_of_penetration=target), 140.0)
    assert r["bit.rate_of_penetration"].mean() == pytest.approx(target, rel=1e-3)
    a, eps, zeta, wf = bit_law(STEADY)
    wob = 2.0 * math.pi * a * zeta * eps * target / r["bit.speed"].mean() + wf
    assert r["bit.weight"].mean() == pytest.approx(wob, rel=1e-3)
    # in ROP mode a WOB set-point is a limit: the most restrictive wins
    limited = AutoDriller.for_string(STEADY, mode=1, filter_time=1.0, wob_source=1)
    r = window(drill(STEADY, limited, 150.0, rate_of_penetration=target, weight_on_bit=10e3), 140.0)
    assert r["bit.weight"].mean() == pytest.approx(10e3, rel=0.01)
    assert r["bit.rate_of_penetration"].mean() < target and limited.loop == "WOB"


def test_with_a_soft_torque_top_drive_both_loops_close():
    params = {**STEADY, "topdrive.mode": 0}
    td = C.SoftTorque.for_string(params, sample_period=0.01)
    ad = AutoDriller.for_string(params, filter_time=1.0)
    res = C.closed_loop(td, params, t_end=120.0, setpoint=10.0, autodriller=ad, weight_on_bit=12e3)
    assert set(res.names) >= {"setpoint.speed", "motor_torque", "setpoint.weight_on_bit", "hoist.velocity"}
    r = window(res, 110.0)
    assert r["bit.speed"].mean() == pytest.approx(10.0, rel=1e-3)
    drag = 0.5 * string_mass(params) * r["hoist.velocity"].mean()
    assert 12e3 - r["bit.weight"].mean() == pytest.approx(drag, rel=0.1)


def test_state_round_trips_through_copy_and_bytes_in_the_middle_of_a_run():
    ad = AutoDriller.for_string(UNDAMPED)
    sim = ds.Simulator(UNDAMPED)
    sim.set_input("topdrive.speed_command", math.pi)
    res = C.closed_loop(None, simulator=sim, t_end=30.0, autodriller=ad, weight_on_bit=50e3,
                        inputs={"topdrive.speed_command": math.pi})
    assert res["hoist.velocity"][-1] != 0.0
    twin, blob = ad.copy(), ad.serialize_state()
    other = AutoDriller(ad.parameters)
    other.deserialize_state(blob)
    sim2 = sim.copy()
    sim3 = sim.copy()
    kw = dict(t_end=40.0, weight_on_bit=50e3, inputs={"topdrive.speed_command": math.pi})
    a = C.closed_loop(None, simulator=sim, autodriller=ad, **kw)
    b = C.closed_loop(None, simulator=sim2, autodriller=twin, **kw)
    c = C.closed_loop(None, simulator=sim3, autodriller=other, **kw)
    for name in ("hoist.velocity", "bit.weight", "hook.load"):
        np.testing.assert_array_equal(a[name], b[name])
        np.testing.assert_array_equal(a[name], c[name])
    with pytest.raises(ValueError, match="not a serialized autodriller state"):
        other.deserialize_state(b"DSWOBLS\0" + blob[8:])
    with pytest.raises(ValueError, match="truncated"):
        other.deserialize_state(blob[:-1])
    tight = AutoDriller(max_velocity=1e-6, min_velocity=-1e-6)
    with pytest.raises(ValueError, match=r"block velocity .* outside"):
        tight.deserialize_state(blob)  # a state that does not fit its limits is refused


def test_tuning_follows_the_strings_axial_stiffness_and_the_bits_delay():
    t = tuning_for_string(UNDAMPED)
    secs = ds.sections_of(UNDAMPED)
    e = ds.defaults()["material.youngs_modulus"]
    k = 1.0 / sum(s["length"] / (e * math.pi / 4 * (s["outer_diameter"] ** 2 - s["inner_diameter"] ** 2))
                  for s in secs)
    assert t["axial_stiffness"] == pytest.approx(k, rel=1e-12)
    assert t["blade_delay"] == pytest.approx(2 * math.pi / (4 * math.pi))  # 4 blades at 30 RPM: 0.5 s
    a, eps, zeta, _ = bit_law(UNDAMPED)
    assert t["bit_gain"] == pytest.approx(2 * math.pi * a * zeta * eps / math.pi)
    tau = t["closed_loop_time"]
    assert tau == pytest.approx(10 * 5.0)  # ten filter times (the longest delay here)
    assert t["autodriller.wob_kp"] == pytest.approx(1.0 / (k * tau))
    assert t["autodriller.wob_ki"] == pytest.approx(t["autodriller.wob_kp"] / min(t["bit_time"], 4 * tau))
    # the core's defaults are this tuning, rounded
    defaults = {v["name"]: v["start"] for v in autodriller_variables()}
    for name in ("wob_kp", "wob_ki", "rop_kp", "rop_ki", "torque_kp", "torque_ki"):
        assert defaults["autodriller." + name] == pytest.approx(t["autodriller." + name], rel=0.05), name
    stiffer = tuning_for_string({**UNDAMPED, "pipe.length": 1150.0}, closed_loop_time=tau)
    assert stiffer["axial_stiffness"] > 1.5 * k and stiffer["autodriller.wob_kp"] < t["autodriller.wob_kp"]


def test_bad_parameters_and_measurements_are_value_errors_naming_them():
    for kw, message in (({"sample_period": 0.0}, r"autodriller\.sample_period: must be in \(0, 3600\], got 0"),
                        ({"mode": 2}, r"autodriller\.mode: must be in \[0, 1\], got 2"),
                        ({"mode": "drill"}, r"autodriller\.mode: must be 0, 1, 'WOB' or 'ROP'"),
                        ({"wob_ki": -1.0}, r"autodriller\.wob_ki: must be in \[0, 1\], got -1"),
                        ({"rop_kp": 0.0}, r"autodriller\.rop_kp: must be in \(0, 100\], got 0"),
                        ({"torque_limit": math.nan}, r"autodriller\.torque_limit: must be finite"),
                        ({"min_velocity": 0.05}, r"autodriller\.min_velocity: must be at most autodriller\.max_vel"),
                        ({"wob_source": 0.5}, r"autodriller\.wob_source: must be an integer"),
                        ({"colour": 1.0}, r"unknown autodriller parameter 'autodriller\.colour'")):
        with pytest.raises(ValueError, match=message):
            AutoDriller(**kw)
    ad = AutoDriller()
    with pytest.raises(ValueError, match="measured.hook_load: must be finite"):
        ad.step(0.0, {"measured.hook_load": math.inf, "measured.torque": 0.0, "measured.bit_depth": 0.0})
    with pytest.raises(ValueError, match="missing 'measured.bit_depth'"):
        ad.step(0.0, {"measured.hook_load": 1.0, "measured.torque": 0.0})
    ad.step(1.0, {"measured.hook_load": 1.0, "measured.torque": 0.0, "measured.bit_depth": 0.0})
    with pytest.raises(ValueError, match="time: must not go back"):
        ad.step(0.5, {"measured.hook_load": 1.0, "measured.torque": 0.0, "measured.bit_depth": 0.0})
    with pytest.raises(ValueError, match="axial.enabled = 1"):
        C.closed_loop(None, {"topdrive.mode": 1}, t_end=1.0, autodriller=AutoDriller())
    with pytest.raises(ValueError, match="hoist.velocity is the autodriller's output"):
        C.closed_loop(None, UNDAMPED, t_end=1.0, autodriller=AutoDriller(), inputs={"hoist.velocity": 0.0})
