"""The example cases show what their descriptions claim (each runs in well under a second)."""

import pytest

import drillstring as ds


def summary_of(examples_dir, name):
    case = ds.load_case(examples_dir / f"{name}.toml")
    return case.run().summary(case.analysis_window)


def test_saldivar_mondie_sticks_and_slips_and_both_mitigations_work(examples_dir):
    base = summary_of(examples_dir, "saldivar_mondie")
    low_wob = summary_of(examples_dir, "saldivar_mondie_low_wob")
    fast = summary_of(examples_dir, "saldivar_mondie_fast")
    # Seed 002, Fig. 2: full stick-slip at W = 97,347 N, Omega = 10 rad/s (the bit stops every cycle).
    assert base["stick_slip_severity"] > 1.0
    assert base["bit_stuck_fraction"] > 0.2
    # Figs. 3 and 4: lowering W or doubling Omega removes it after the start-up.
    for mitigated in (low_wob, fast):
        assert mitigated["bit_stuck_fraction"] == 0.0
        assert mitigated["stick_slip_severity"] < 0.1 * base["stick_slip_severity"]


def test_off_bottom_case_sticks_without_a_bit_law(examples_dir):
    case = ds.load_case(examples_dir / "off_bottom_aarsnes_shor.toml")
    assert case.parameters["bit.model"] == 0
    assert case.parameters["side_friction.dynamic_coefficient"] < 0.8 * case.parameters[
        "side_friction.static_coefficient"]
    res = case.run()
    s = res.summary(case.analysis_window)
    assert s["stick_slip_severity"] > 1.0
    assert s["bit_stuck_fraction"] > 0.05
    assert s["bit_torque_max"] == 0.0  # off bottom: the rock does nothing
    assert s["topdrive_speed_mean_rpm"] == pytest.approx(40.0, rel=1e-6)


def test_default_case_drills_smoothly_at_its_operating_point(examples_dir):
    s = summary_of(examples_dir, "default_2500m")
    assert s["bit_stuck_fraction"] == 0.0
    assert s["stick_slip_severity"] < 0.2
    assert s["bit_speed_mean_rpm"] == pytest.approx(120.0, rel=0.01)
    assert s["bit_torque_mean"] == pytest.approx(100e3 * 0.108 * 0.5, rel=0.01)  # W·R_b·mu_c at speed
