"""Axial dynamics (axial.enabled = 1): off by default and then without effect on the torsional results,
the hanging string is an exact equilibrium carrying its buoyed weight, the axial grid keeps the exact
impedances and travel times within dt/2, and a lossless fixed-free string rings with period 4·T_a."""
import math

import numpy as np
import pytest

import drillstring as ds
from drillstring import _core

TORSION = {"topdrive.mode": 1, "well.inclination": 0.5, "bit.model": 1, "bit.inertia": 50.0}
INPUTS = {"topdrive.speed_command": 6.0, "bit.weight_on_bit": 0.0}


def test_axial_is_off_by_default_and_leaves_torsion_unchanged_off_bottom():
    assert {v.name: v.start for v in ds.variables()}["axial.enabled"] == 0
    base = _core.Core({**TORSION, "bit.model": 0}).run(5.0, 0.01, INPUTS)
    coupled = _core.Core({**TORSION, "bit.model": 0, "axial.enabled": 1}).run(5.0, 0.01, INPUTS)
    for name in ("bit.speed", "topdrive.torque", "side_friction.torque"):
        np.testing.assert_array_equal(base[name], coupled[name])


def test_hanging_string_is_an_exact_equilibrium_carrying_its_buoyed_weight():
    params = {"axial.enabled": 1, "topdrive.mode": 1, "mud.density": 1300.0}
    core = _core.Core(params)
    weight = sum((s["density"] - 1300.0) * 9.80665 * math.pi / 4 * (s["outer_diameter"] ** 2 - s["inner_diameter"] ** 2)
                 * s["length"] for s in ds.sections_of(params))
    assert core.grid()["axial"]["total_weight"] == pytest.approx(weight, rel=1e-12)
    res = core.run(10.0, 0.1, {"hoist.velocity": 0.0})
    assert res["hook.load"] == pytest.approx(weight, rel=1e-12)
    assert np.abs(res["bit.rate_of_penetration"]).max() < 1e-9
    assert np.all(res["bit.weight"] == 0.0)


def test_axial_grid_keeps_impedances_and_travel_times():
    core = _core.Core({"axial.enabled": 1, "material.youngs_modulus": 200e9})
    g = core.grid()
    for sec, ax in zip(ds.sections_of({}), g["axial"]["sections"]):
        area = math.pi / 4 * (sec["outer_diameter"] ** 2 - sec["inner_diameter"] ** 2)
        assert ax["impedance"] == pytest.approx(area * math.sqrt(200e9 * sec["density"]), rel=1e-14)
        assert ax["travel_time"] == pytest.approx(sec["length"] / math.sqrt(200e9 / sec["density"]), rel=1e-14)
        assert abs(ax["grid_travel_time"] - ax["travel_time"]) <= 0.5 * g["dt"]
        assert ax["grid_travel_time"] == pytest.approx(ax["cells"] * g["dt"], rel=1e-14)


def test_fixed_free_string_rings_with_period_four_travel_times():
    """Block held, bit off bottom (free), no damping: a two-step hoist pulse (one update of the top node, which
    is active every second step) rings with period 4·n_a·dt."""
    params = {"axial.enabled": 1, "topdrive.mode": 1, "bha.length": 0.0, "pipe.length": 1500.0}
    core = _core.Core(params)
    dt = core.dt
    n_a = core.grid()["axial"]["segments"]
    steps = 12 * n_a
    res = core.run(steps * dt, dt, {"hoist.velocity": ([0.0, 2 * dt, 2 * dt * 1.000001], [1.0, 1.0, 0.0])})
    v = np.asarray(res["bit.rate_of_penetration"])
    assert np.abs(v).max() > 1.0  # the pulse arrives, doubled at the free end
    period = 4 * n_a
    np.testing.assert_allclose(v[period + 1:2 * period + 1], v[2 * period + 1:3 * period + 1], atol=1e-9)


def test_lossless_axial_string_keeps_its_wave_energy_exactly():
    # A horizontal well without friction (no gravity along the string, no side force): a hoist pulse enters
    # at the top, then the top is held (fixed end) and the bit is off bottom (free end). Between the ends and
    # across the pipe–collar joint the waves only reflect and transmit, so axial.energy stays constant.
    params = {"axial.enabled": 1, "topdrive.mode": 1, "bit.model": 0, "well.inclination": math.pi / 2,
              "side_friction.static_coefficient": 0.0, "side_friction.dynamic_coefficient": 0.0}
    sim = ds.Simulator(params)
    v = 0.1
    sim.set_inputs({"hoist.velocity": v})
    steps = sim.advance_to(2 * math.floor(0.025 / sim.dt) * sim.dt)  # an even number: the top is active every second step
    sim.set_inputs({"hoist.velocity": 0.0})
    sim.advance_to(0.06)
    energies = []
    for t in np.arange(0.1, 10.0, 0.1):
        sim.advance_to(t)
        energies.append(sim["axial.energy"])
    energies = np.array(energies)
    # The work the hoist did: force ζ_a·v at speed v over the pulse (a string at rest, no weight along it).
    impedance = sim.grid["axial"]["sections"][0]["impedance"]
    assert energies[0] == pytest.approx(impedance * v * v * steps * sim.dt, rel=1e-12)
    assert np.ptp(energies) <= 1e-12 * energies.max()
