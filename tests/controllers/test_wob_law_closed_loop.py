"""The WOB law of seed 002, W(ω) = K_w·|ω| + W_0, as a closed loop around drillstring.Simulator: at the
stick-slip case of seed 002 (W = 97,347 N, Ω = 10 rad/s) it removes the stick-slip. K_w is ours (the seed
gives none)."""
import numpy as np
import pytest

import drillstring as ds
from drillstring.reduced_bitlaws import WOBLaw, wob_closed_loop
from tests.helpers.physics import SALDIVAR_MONDIE, stick_slip_severity


def late_speed(law):
    sim = ds.Simulator({**SALDIVAR_MONDIE, "solver.cell_length": 5.0})
    res = wob_closed_loop(sim, law, 100.0, 0.01, inputs={"topdrive.speed_command": 10.0})
    late = res["time"] > 50.0
    return res["bit.speed"][late], res["bit.weight_on_bit"][late]


def test_constant_weight_sticks_and_slips():
    w, weight = late_speed(WOBLaw(0.0, 97347.0))
    assert np.all(weight == 97347.0)
    assert stick_slip_severity(w) > 1.0


@pytest.mark.parametrize("gain, floor", [(2000.0, 97347.0), (6570.0, 31649.0)], ids=["floor-97kN", "floor-32kN"])
def test_wob_law_mitigates_the_seed_002_stick_slip(gain, floor):
    w, weight = late_speed(WOBLaw(gain, floor))
    assert stick_slip_severity(w) < 0.05
    assert np.all(w > 0.0)
    assert np.all(weight >= floor) and weight.mean() > floor
    np.testing.assert_allclose(weight, gain * np.abs(w) + floor, rtol=0, atol=gain * 0.5)  # held over a step


def test_wob_law_checks_its_parameters():
    with pytest.raises(ValueError, match="floor"):
        WOBLaw(1.0, 0.0)
    with pytest.raises(ValueError, match="gain"):
        WOBLaw(-1.0, 10.0)
    assert WOBLaw(2.0, 5.0)(-3.0) == 11.0
