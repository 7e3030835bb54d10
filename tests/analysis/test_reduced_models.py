"""Reduced models against the distributed solver: the neutral-type delay model of seed 002 (uniform
string, no distributed damping, the same bit law and viscous top coupling) converges to the distributed
solution at first order in the step; lumped chains converge to the distributed first natural frequency."""
import numpy as np
import pytest

import drillstring as ds
from drillstring import _core
from drillstring.reduced import NeutralModel, lumped_chain, one_dof, two_dof
from tests.helpers.physics import SALDIVAR_MONDIE


def both(weight, omega, cell, steps, t_end):
    neutral = NeutralModel.from_parameters(SALDIVAR_MONDIE).simulate(
        t_end, omega, weight, steps_per_round_trip=steps, output_interval=0.001)
    dist = _core.Core({**SALDIVAR_MONDIE, "solver.cell_length": cell}).run(
        t_end, 0.001, {"topdrive.speed_command": omega, "bit.weight_on_bit": weight})
    return neutral, dist


def test_neutral_model_reflection_coefficient_is_that_of_the_top_coupling():
    m = NeutralModel.from_parameters(SALDIVAR_MONDIE)
    z = ds.sections_of(SALDIVAR_MONDIE)[0]["impedance"]
    assert m.reflection == pytest.approx((2000.0 - z) / (2000.0 + z), rel=1e-14)


def test_neutral_model_converges_to_the_distributed_solver_at_first_order():
    errors = []
    for cell, steps in ((4.0, 400), (1.0, 1600)):  # the same resolution of the round trip in both
        a, b = both(31649.0, 10.0, cell, steps, 5.0)
        np.testing.assert_array_equal(a["time"], b["time"])
        errors.append(np.abs(a["bit.speed"] - b["bit.speed"]).max())
    assert errors[1] < 0.3 * errors[0]
    assert errors[1] < 0.03 * 10.0


def test_neutral_model_reproduces_the_distributed_stick_slip_cycle():
    a, b = both(97347.0, 10.0, 4.0, 400, 60.0)
    late = a["time"] > 30.0

    def stick_starts(w):
        return np.flatnonzero((w[1:] == 0.0) & (w[:-1] > 0.0)) + 1

    ta, tb = a["time"][stick_starts(a["bit.speed"])], b["time"][stick_starts(b["bit.speed"])]
    ta, tb = ta[ta > 30.0], tb[tb > 30.0]
    assert len(ta) >= 5 and len(tb) >= 5
    assert np.diff(ta).mean() == pytest.approx(np.diff(tb).mean(), rel=5e-3)
    assert a["bit.speed"][late].max() == pytest.approx(b["bit.speed"][late].max(), rel=5e-3)
    assert np.mean(a["bit.speed"][late] == 0.0) == pytest.approx(np.mean(b["bit.speed"][late] == 0.0), abs=0.02)


def test_neutral_model_needs_a_uniform_string_and_the_viscous_top():
    with pytest.raises(ValueError, match="sections"):
        NeutralModel.from_parameters({**SALDIVAR_MONDIE, "bha.length": 100.0})
    with pytest.raises(ValueError, match="topdrive.mode"):
        NeutralModel.from_parameters({**SALDIVAR_MONDIE, "topdrive.mode": 1})


@pytest.mark.parametrize("params", [{"bit.inertia": 0.0}, {"bit.inertia": 300.0}, {"bha.length": 0.0}],
                         ids=["pipe+BHA", "bit-inertia", "uniform"])
def test_lumped_chains_converge_to_the_distributed_first_frequency(params):
    exact = ds.natural_frequencies(ds.sections_of(params), top="clamped", bit_inertia=params.get("bit.inertia", 0.0),
                                   count=1)[0]
    errs = [abs(lumped_chain(params, n).natural_frequencies(1)[0] / exact - 1.0) for n in (1, 2, 4, 8, 16, 64, 256)]
    assert all(e2 < e1 for e1, e2 in zip(errs[1:], errs[2:])), errs  # monotone from the first section split
    assert errs[-1] < 1e-4
    assert one_dof(params).dof == 1 and two_dof(params).dof == 2


def test_lumped_models_have_limited_applicability_above_the_first_mode():
    """Seed 000: the 1-DOF model has one resonance; the distributed string has many. A 64-element chain
    gets the first three of the distributed model to a percent."""
    exact = ds.natural_frequencies(ds.sections_of({}), top="clamped", count=3)
    chain = lumped_chain({}, 64).natural_frequencies(3)
    np.testing.assert_allclose(chain, exact, rtol=1e-2)
    assert len(one_dof({}).natural_frequencies(3)) == 1
