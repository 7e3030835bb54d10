"""The WOB law of seed 002, W(ω) = K_w·|ω| + W_0, as a component of a co-simulation: the DrillString FMU
(Saldivar–Mondié case, topdrive.mode 2) with the law fed by the bit speed and driving bit.weight_on_bit.
With W_0 = 97,347 N (the seed's Fig. 5) the law keeps the bit turning where a constant 97,347 N sticks and
slips."""
import numpy as np

from drillstring import cosim, fmu
from drillstring.reduced_bitlaws import WOBLaw
from tests.helpers.physics import SALDIVAR_MONDIE, stick_slip_severity


def run(weight_law=None, weight=97347.0, fmi_version=3):
    s = cosim.System()
    s.add_fmu("string", fmu.packaged_fmu(fmi_version), {**SALDIVAR_MONDIE, "solver.cell_length": 5.0})
    s.set_input("string.topdrive.speed_command", 10.0)
    if weight_law is None:
        s.set_input("string.bit.weight_on_bit", weight)
    else:
        s.add_controller("wob", weight_law, inputs=["measured.bit_speed"], output="weight_on_bit")
        s.connect("string.bit.speed", "wob.measured.bit_speed")
        s.connect("wob.weight_on_bit", "string.bit.weight_on_bit")
    res = s.simulate(100.0, 0.01, algorithm="gauss-seidel", order=["string"] + (["wob"] if weight_law else []),
                     record=["string.bit.speed", "string.bit.torque"])
    t = np.asarray(res.time)
    return np.asarray(res["string.bit.speed"])[t > 50.0]


def test_constant_high_weight_sticks_and_slips_in_cosimulation():
    w = run()
    assert stick_slip_severity(w) > 1.0 and np.mean(w == 0.0) > 0.2


def test_wob_law_in_cosimulation_removes_the_stick_slip():
    # Seed 002, Fig. 5: the law with W_0 = 97,347 N at Ω = 10 rad/s (the seed gives no K_w; this one is ours).
    w = run(WOBLaw(gain=2000.0, floor=97347.0))
    assert np.all(w > 0.0)
    assert stick_slip_severity(w) < 0.05
