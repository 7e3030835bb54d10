"""The public names of the package and of the variable table (the contract shared with the FMU)."""

import dataclasses
import math

import numpy as np
import pytest

import drillstring as ds

REQUIRED_INPUTS = {"topdrive.motor_torque": "N.m", "topdrive.speed_command": "rad/s", "bit.weight_on_bit": "N"}
REQUIRED_OUTPUTS = {"topdrive.speed": "rad/s", "topdrive.torque": "N.m", "bit.speed": "rad/s", "bit.torque": "N.m"}
REQUIRED_PARAMETERS = [
    "topdrive.mode", "topdrive.inertia", "topdrive.coupling_damping", "pipe.length", "pipe.outer_diameter",
    "pipe.inner_diameter", "bha.length", "bha.outer_diameter", "bha.inner_diameter", "material.density",
    "material.shear_modulus", "bit.inertia", "well.inclination", "mud.density",
    "side_friction.static_coefficient", "side_friction.dynamic_coefficient", "side_friction.transition_speed",
    "damping.viscous", "bit.model", "bit.radius", "bit.static_friction_coefficient",
    "bit.coulomb_friction_coefficient", "bit.friction_decay", "bit.viscous_damping", "solver.cell_length",
    "initial.speed",
]


def test_package_exports_the_documented_api():
    for name in ["simulate", "Simulator", "Result", "Profiles", "Case", "Section", "load_case", "variables",
                 "input_names", "output_names", "parameter_names", "defaults", "natural_frequencies",
                 "sections_of", "metrics", "CaseError", "UnknownNameError"]:
        assert hasattr(ds, name), name
    for name in ["stick_slip_severity", "stuck_fraction", "rpm", "rad_per_s"]:
        assert callable(getattr(ds.metrics, name)), name


def test_required_names_and_units_are_in_the_table():
    units = ds.units()
    assert set(REQUIRED_INPUTS) <= set(ds.input_names())
    assert set(REQUIRED_OUTPUTS) <= set(ds.output_names())
    assert set(REQUIRED_PARAMETERS) <= set(ds.parameter_names())
    for name, unit in {**REQUIRED_INPUTS, **REQUIRED_OUTPUTS}.items():
        assert units[name] == unit, name


def test_variables_are_frozen_dataclasses_with_consistent_fields():
    rows = ds.variables()
    assert len({v.name for v in rows}) == len(rows), "names must be unique"
    assert len({v.value_reference for v in rows}) == len(rows), "value references must be unique"
    for v in rows:
        assert dataclasses.is_dataclass(v)
        with pytest.raises(dataclasses.FrozenInstanceError):
            v.name = "x"
        assert v.causality in {"parameter", "calculatedParameter", "input", "output"}
        assert v.type in {"Real", "Integer"}
    assert [v.name for v in ds.variables("input")] == ds.input_names()
    with pytest.raises(ValueError, match="causality"):
        ds.variables("state")


def test_defaults_are_the_table_start_values_and_in_range():
    d = ds.defaults()
    assert set(d) == set(ds.parameter_names())
    for v in ds.variables("parameter"):
        x = d[v.name]
        assert (x > v.min or (v.min_inclusive and x == v.min)) and x <= v.max, v.name
        if v.type == "Integer":
            assert isinstance(x, int), v.name
    # An omitted parameter takes its default: the parameters a run reports are the defaults.
    res = ds.simulate(t_end=0.05, output_interval=0.01)
    assert res.parameters == pytest.approx(d)


def test_sections_of_and_natural_frequencies():
    secs = ds.sections_of()
    assert [s["name"] for s in secs] == ["pipe", "bha"]
    pipe = secs[0]
    J = math.pi / 32 * (pipe["outer_diameter"] ** 4 - pipe["inner_diameter"] ** 4)
    assert pipe["polar_moment"] == pytest.approx(J)
    assert pipe["wave_speed"] == pytest.approx(math.sqrt(pipe["shear_modulus"] / pipe["density"]))
    assert pipe["impedance"] == pytest.approx(J * math.sqrt(pipe["shear_modulus"] * pipe["density"]))
    # A zero-length BHA is dropped, as the solver drops it.
    assert len(ds.sections_of({"bha.length": 0.0})) == 1

    # One clamped-free uniform section: omega_n = (2n-1)·π·c/(2L). The output of sections_of can be fed
    # straight back (its derived keys are ignored).
    uniform = ds.sections_of({"bha.length": 0.0})
    w = ds.natural_frequencies(uniform, top="clamped", count=3)
    c, L = uniform[0]["wave_speed"], uniform[0]["length"]
    assert w == pytest.approx([(2 * n - 1) * math.pi * c / (2 * L) for n in (1, 2, 3)], rel=1e-9)
    # Section dataclasses work the same as dicts; density falls back to material.density.
    sec = ds.Section("pipe", L, uniform[0]["outer_diameter"], uniform[0]["inner_diameter"])
    assert ds.natural_frequencies([sec], count=3) == pytest.approx(w)
    assert isinstance(ds.natural_frequencies(parameters={}), np.ndarray)
