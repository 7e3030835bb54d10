"""The regenerative bit (bit.model 2, seed 000): steady drilling against the analytic steady state of the
bit law, the linearised delay t_N = 2π/(N·ω0), the loss of stability with more WOB or less RPM (on-bottom
stick-slip), the axial loop going unstable first and bit bouncing at a large axial gain, and the state
round-trip in the middle of stick-slip."""
import math

import numpy as np
import pytest

import drillstring as ds
from drillstring import _core

# Damped enough that the steady state is reached in a minute; the cutter ratio sets the axial loop gain.
BASE = {"topdrive.mode": 1, "axial.enabled": 1, "bit.model": 2, "damping.viscous": 0.5,
        "damping.axial_viscous": 0.5, "bit.cutter_ratio": 0.1}


def drill(params=None, v0=0.005, w0=10.0, t_end=60.0, **inputs):
    p = {**BASE, "initial.speed": w0, **(params or {})}
    ins = {"hoist.velocity": v0, "topdrive.speed_command": w0, **inputs}
    res = _core.Core(p).run(t_end, 0.01, ins)
    late = res["time"] > 0.75 * t_end
    return p, {k: np.asarray(v)[late] for k, v in res.items() if isinstance(v, np.ndarray) and v.shape == res["time"].shape}


def test_steady_drilling_matches_the_analytic_steady_state_and_delay():
    v0, w0 = 0.005, 10.0
    p, r = drill(v0=v0, w0=w0, t_end=150.0)  # the slowest mode decays to 1e-7 by the end
    defaults = {v.name: v.start for v in ds.variables()}
    q = {**defaults, **p}
    a, eps, zeta, n = q["bit.radius"], q["bit.specific_energy"], q["bit.cutter_ratio"], q["bit.blades"]
    sigma, l, mu, gamma = q["bit.contact_strength"], q["bit.wearflat_length"], q["bit.contact_friction"], q["bit.geometry_factor"]
    d0 = 2.0 * math.pi * v0 / w0                      # N·v0·t_N with t_N = 2π/(N·ω0)
    wf = sigma * a * l                                # contact force of the wear flats
    w_b = a * zeta * eps * d0 + wf
    t_b = 0.5 * a * a * eps * d0 + 0.5 * mu * gamma * a * wf
    r = {k: v[-500:] for k, v in r.items()}  # the last 5 s
    assert r["bit.depth_of_cut"] == pytest.approx(d0, rel=1e-6)
    assert r["bit.weight"] == pytest.approx(w_b, rel=1e-6)
    assert r["bit.torque"] == pytest.approx(t_b, rel=1e-6)
    assert r["bit.cutting_delay"] == pytest.approx(2.0 * math.pi / (n * w0), rel=1e-6)
    assert r["bit.rate_of_penetration"] == pytest.approx(v0, rel=1e-6)
    assert r["bit.speed"] == pytest.approx(w0, rel=1e-6)


def test_lower_rotary_speed_turns_steady_drilling_into_stick_slip():
    _, fast = drill(w0=10.0)
    _, slow = drill(w0=3.0)
    assert np.ptp(fast["bit.speed"]) < 1e-3 * 10.0
    assert np.mean(slow["bit.speed"] == 0.0) > 0.05   # the bit sticks, exactly
    assert slow["bit.speed"].max() > 2.0 * 3.0         # and whips


def test_more_weight_on_bit_turns_steady_drilling_into_stick_slip():
    """Hook-force top (axial.top_mode 1): the driller sets the weight on bit as weight − hook force."""
    params = {"axial.top_mode": 1}
    weight = _core.Core({**BASE, **params}).outputs()["hook.load"]  # hanging, bit touching: the buoyed weight
    _, light = drill(params, v0=0.0, **{"hook.force": weight - 10e3})
    _, heavy = drill(params, v0=0.0, **{"hook.force": weight - 20e3})
    assert np.ptp(light["bit.speed"]) < 1e-3 * 10.0
    assert light["bit.weight"].mean() == pytest.approx(10e3, rel=0.05)  # less the axial damping of the feed
    assert np.mean(heavy["bit.speed"] == 0.0) > 0.1
    assert heavy["bit.rate_of_penetration"].mean() > light["bit.rate_of_penetration"].mean()


def test_large_axial_gain_destabilises_the_axial_loop_first_then_the_bit_bounces():
    _, stable = drill({"bit.cutter_ratio": 0.1})
    _, axial = drill({"bit.cutter_ratio": 0.4})
    _, bouncing = drill({"bit.cutter_ratio": 1.0})
    assert np.ptp(stable["bit.weight"]) < 1e-3 * stable["bit.weight"].mean()
    # Axial limit cycle: the weight on bit swings and the bit stops advancing, the rotation hardly notices.
    assert np.ptp(axial["bit.weight"]) > 0.5 * axial["bit.weight"].mean()
    assert np.min(axial["bit.rate_of_penetration"]) <= 1e-9
    assert np.ptp(axial["bit.speed"]) < 0.05 * 10.0
    # Bit bouncing: the bit lifts off (no cutting, no contact: zero weight and depth of cut).
    off = bouncing["bit.weight"] == 0.0
    assert np.mean(off) > 0.1
    assert np.all(bouncing["bit.depth_of_cut"][off] == 0.0)


def test_state_round_trips_in_the_middle_of_regenerative_stick_slip():
    p = {**BASE, "initial.speed": 3.0}
    ins = {"hoist.velocity": 0.005, "topdrive.speed_command": 3.0}
    a = _core.Core(p)
    a.run(30.0, 0.1, ins)
    assert a.get("bit.speed") == 0.0 or a.get("bit.stuck") == 0.0
    blob = a.serialize_state()
    b = _core.Core(p)
    b.deserialize_state(blob)
    assert b.get_state() == a.get_state()
    ra, rb = a.run(40.0, 0.01, ins), b.run(40.0, 0.01, ins)
    for name in ("bit.speed", "bit.weight", "bit.depth_of_cut", "hook.load", "bit.cutting_delay"):
        np.testing.assert_array_equal(ra[name], rb[name])
    assert np.mean(ra["bit.speed"] == 0.0) > 0.02  # it was in stick-slip


def test_python_api_runs_the_regenerative_bit_and_names_the_new_variables():
    names = set(ds.input_names()) | set(ds.output_names()) | set(ds.parameter_names())
    for name in ("hoist.velocity", "hook.force", "bit.weight", "hook.load", "bit.depth_of_cut",
                 "bit.rate_of_penetration", "bit.depth", "bit.blades", "bit.specific_energy", "bit.cutter_ratio",
                 "bit.contact_strength", "bit.wearflat_length", "bit.contact_friction", "bit.geometry_factor",
                 "material.youngs_modulus", "axial.enabled"):
        assert name in names, name
    res = ds.simulate({**BASE, "initial.speed": 10.0}, t_end=5.0, output_interval=0.05,
                      inputs={"hoist.velocity": 0.005, "topdrive.speed_command": 10.0})
    assert res["bit.depth"][-1] > 0.0
    sim = ds.Simulator({**BASE, "initial.speed": 10.0})
    sim.set_inputs({"hoist.velocity": 0.005, "topdrive.speed_command": 10.0})
    sim.advance_to(2.0)
    copy = sim.copy()
    sim.advance_to(3.0)
    copy.advance_to(3.0)
    assert copy["bit.weight"] == sim["bit.weight"] and sim["bit.weight"] > 0.0


def test_regenerative_bit_needs_axial_dynamics():
    with pytest.raises(ValueError, match=r"bit\.model.*axial\.enabled"):
        _core.Core({"bit.model": 2})
