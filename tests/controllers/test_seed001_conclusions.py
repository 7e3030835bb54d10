"""Seed 001's conclusions on an off-bottom side-friction case (examples/off_bottom_aarsnes_shor.toml, run
with the top drive as an inertia under each controller instead of a prescribed speed).

Reproduced: stick-slip persists under stiff speed control; ZTorque (with torque measurement) removes
the sticking; the tuned PI (SoftTorque) reduces it. Not reproduced on this case: the tuned PI making
stick-slip *worse* when μ_d/μ_s < 0.8 (here it reduces it at 0.5, 0.7 and 0.9 alike) — see the report
of issue 4; the case was tuned for stiff control (its numbers are ours, not the seed's).
"""

from __future__ import annotations

import math

import pytest

import drillstring as ds
from drillstring import controllers as C


@pytest.fixture
def case(examples_dir):
    return ds.load_case(examples_dir / "off_bottom_aarsnes_shor.toml")


def run(case, cls, ratio):
    p = dict(case.parameters)
    p["topdrive.mode"] = 0
    p["side_friction.dynamic_coefficient"] = ratio * p["side_friction.static_coefficient"]
    c = cls.for_string(p, sample_period=0.01)
    w = ds.metrics.rad_per_s(40.0)
    res = C.closed_loop(c, p, t_end=240.0, setpoint=([0.0, 10.0], [0.0, w]), communication_step=0.01)
    s = res.summary((160.0, 240.0))
    assert s["bit_speed_mean"] == pytest.approx(w, rel=0.1)  # every controller holds 40 RPM on average
    return s


# μ_d/μ_s = 0.5 is left out here: under the ramp law the stiff-controlled case is bistable (a decaying oscillation at 10, 5 and
# 1.25 m cells, sustained stick-slip at 2.5 m on the one-sublattice scheme of docs/numerics.md), so which
# attractor a run reaches depends on the grid, not on the controller; the next test takes that ratio under
# the seeds' own stick-band law.
@pytest.mark.parametrize("ratio", [0.9])
def test_stiff_keeps_stick_slip_ztorque_removes_it_tuned_pi_reduces_it(case, ratio):
    stiff = run(case, C.StiffPI, ratio)
    soft = run(case, C.SoftTorque, ratio)
    ztorque = run(case, C.ZTorque, ratio)
    assert stiff["stick_slip_severity"] > 1.0 and stiff["bit_stuck_fraction"] > 0.2
    assert ztorque["bit_stuck_fraction"] == 0.0 and ztorque["stick_slip_severity"] < 0.5
    assert soft["bit_stuck_fraction"] == 0.0 and soft["stick_slip_severity"] < 0.5 * stiff["stick_slip_severity"]
    assert not math.isnan(soft["stick_slip_severity"])


def test_under_the_seeds_stick_band_law_stiff_control_sticks_and_both_tuned_drives_remove_it(case):
    # Seed 001's own friction law (side_friction.model 1: set-valued in [-F_c, F_c] below ω_c) at
    # μ_d/μ_s = 0.5, where the ramp law above is bistable: stiff speed control keeps a stick-slip cycle
    # (on 10 and 5 m cells alike), SoftTorque and ZTorque run the bit without sticking.
    p = dict(case.parameters)
    p.update({"topdrive.mode": 0, "side_friction.model": 1,
              "side_friction.dynamic_coefficient": 0.5 * p["side_friction.static_coefficient"]})
    w = ds.metrics.rad_per_s(40.0)
    summary = {}
    for cls in (C.StiffPI, C.SoftTorque, C.ZTorque):
        res = C.closed_loop(cls.for_string(p, sample_period=0.01), p, t_end=240.0,
                            setpoint=([0.0, 10.0], [0.0, w]), communication_step=0.01)
        summary[cls.__name__] = res.summary((160.0, 240.0))
    assert summary["StiffPI"]["bit_stuck_fraction"] > 0.05 and summary["StiffPI"]["stick_slip_severity"] > 1.0
    for name in ("SoftTorque", "ZTorque"):
        assert summary[name]["bit_stuck_fraction"] == 0.0 and summary[name]["stick_slip_severity"] < 0.5, name
        assert summary[name]["bit_speed_mean"] == pytest.approx(w, rel=0.05), name
