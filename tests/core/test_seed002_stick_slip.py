"""The claims of seed 002 (Saldivar & Mondié): stick-slip at W = 97,347 N and Ω = 10 rad/s, reduced or
removed by less weight on bit (31,649 N) or a faster top (20 rad/s), and by more bottom damping."""
import numpy as np
import pytest

from drillstring import _core
from tests.helpers.physics import SALDIVAR_MONDIE, stick_slip_severity


def late_bit_speed(weight, omega, **overrides):
    params = {**SALDIVAR_MONDIE, "solver.cell_length": 5.0, **overrides}
    res = _core.Core(params).run(100.0, 0.01, {"topdrive.speed_command": omega, "bit.weight_on_bit": weight})
    return res["bit.speed"][res["time"] > 50.0]


def test_high_weight_low_speed_gives_stick_slip():
    w = late_bit_speed(97347.0, 10.0)
    assert stick_slip_severity(w) > 1.0
    assert np.mean(w == 0.0) > 0.2  # the bit sticks for a good part of each cycle
    assert w.max() > 1.5 * 10.0  # and whips well above the surface speed


@pytest.mark.parametrize("weight, omega", [(31649.0, 10.0), (97347.0, 20.0)], ids=["less-WOB", "faster-top"])
def test_less_weight_or_more_speed_removes_stick_slip(weight, omega):
    w = late_bit_speed(weight, omega)
    assert stick_slip_severity(w) < 0.05
    assert np.all(w > 0.0)


def test_equilibrium_speed_is_where_coupling_torque_meets_bit_torque():
    # Steady rigid rotation: c_a·(Ω − ω) = c_b·ω + W·R_b·μ_b(ω).
    weight, omega = 31649.0, 10.0
    w = late_bit_speed(weight, omega)[-1]
    p = SALDIVAR_MONDIE
    mu = p["bit.coulomb_friction_coefficient"] + (
        p["bit.static_friction_coefficient"] - p["bit.coulomb_friction_coefficient"]
    ) * np.exp(-p["bit.friction_decay"] * w)
    bit_torque = p["bit.viscous_damping"] * w + weight * p["bit.radius"] * mu
    assert p["topdrive.coupling_damping"] * (omega - w) == pytest.approx(bit_torque, rel=1e-6)


def test_bottom_damping_reduces_stick_slip():
    # Seed 002, Fig. 6: c_b = 0.8, 15, 65, 150 N·m·s/rad; the oscillation shrinks and is gone at 150.
    severities = [stick_slip_severity(late_bit_speed(97347.0, 10.0, **{"bit.viscous_damping": cb}))
                  for cb in (0.8, 15.0, 65.0, 150.0)]
    assert severities[0] > severities[1] > severities[2] > severities[3]
    assert severities[3] < 0.05
