"""The sweep metrics that need the axial model: bit-bounce fraction and rate of penetration, on the
regenerative bit (bit.model 2) in steady drilling and in bit bouncing."""

import drillstring as ds
from drillstring.sweep import _metric_functions

BASE = {"topdrive.mode": 1, "axial.enabled": 1, "bit.model": 2, "damping.viscous": 0.5,
        "damping.axial_viscous": 0.5, "initial.speed": 10.0}
INPUTS = {"hoist.velocity": 0.005, "topdrive.speed_command": 10.0}


def metrics_of(cutter_ratio, t_end=60.0):
    res = ds.simulate({**BASE, "bit.cutter_ratio": cutter_ratio}, t_end=t_end, output_interval=0.01, inputs=INPUTS)
    window = res.time > t_end / 2
    f = _metric_functions()
    return f["bit_bounce_fraction"](res, window), f["rop"](res, window)


def test_steady_drilling_never_lifts_off_and_penetrates_at_the_hoisting_speed():
    bounce, rop = metrics_of(0.1)
    assert bounce == 0.0
    assert abs(rop - INPUTS["hoist.velocity"]) < 1e-3 * INPUTS["hoist.velocity"]


def test_a_strong_axial_loop_makes_the_bit_bounce_and_it_still_drills_at_the_hoisting_speed():
    # Lift-offs leave the rock surface where the last blade in contact cut it; a bit coming back down
    # cuts rock, not the air it bounced through, so on average it advances as fast as the string is fed.
    bounce, rop = metrics_of(1.0, t_end=120.0)
    assert 0.05 < bounce < 0.95
    assert abs(rop - INPUTS["hoist.velocity"]) < 0.05 * INPUTS["hoist.velocity"]
