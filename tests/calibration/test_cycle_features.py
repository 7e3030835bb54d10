"""Stick-slip cycle features on records whose answers are known exactly: a sawtooth wound up from a trough
to a break-away peak and dropped back, and the drive realisations the calibrator runs."""

import numpy as np
import pytest

from drillstring.calibration import features as feat
from drillstring.calibration.calibrate import _changing, build_problem, drive_resolution
from drillstring.data import Channel, RigData

DT = 0.2  # s, a 5 Hz record


def sawtooth(peaks, troughs, rise=20.0, fall=2.0, dt=DT):
    """Wind up linearly from each trough to the next peak in ``rise`` s, then drop to the next trough in
    ``fall`` s; starts at ``troughs[0]``. Returns (t, x)."""
    t, x = [0.0], [troughs[0]]
    for p, tr in zip(peaks, troughs[1:]):
        for a, b, d in ((x[-1], p, rise), (p, tr, fall)):
            n = int(round(d / dt))
            x.extend(a + (b - a) * np.arange(1, n + 1) / n)
            t.extend(t[-1] + dt * np.arange(1, n + 1))
    return np.array(t), np.array(x)


def test_slips_find_each_break_away_peak_and_the_trough_after_it():
    peaks = [40e3, 38e3, 40e3, 39e3]
    troughs = [8e3, 9e3, 8.5e3, 8e3, 9e3]
    t, x = sawtooth(peaks, troughs)
    p, tp, tr = feat.slips(t, x, 17e3, 30e3)
    # the 1-s running mean takes a little off a sharp peak and adds a little to a sharp trough
    assert p.size == 4 and np.allclose(p, peaks, rtol=0.02) and np.all(np.diff(tp) > 0)
    # a trough counts once the torque has risen above the upper level again: the last fall has none
    assert tr.size == 3 and np.allclose(tr, troughs[1:4], rtol=0.1)


def test_a_ripple_between_the_slip_levels_is_not_a_slip():
    t = np.arange(0.0, 200.0, DT)
    x = 23e3 + 1.5e3 * np.sin(2 * np.pi * t / 3.0)  # steady rotation with chatter
    assert feat.slips(t, x, 17e3, 30e3)[0].size == 0
    assert feat.slip_levels(t, x) is None  # and the segment is not a stick-slip one


def test_cycle_features_on_a_regular_sawtooth_are_its_peak_its_trough_and_its_mean():
    t, x = sawtooth([40e3] * 8, [8e3] * 9)
    levels = feat.slip_levels(t, x)
    assert levels is not None
    s = feat.running_mean(t, x, feat.PEAK_SMOOTHING)
    values, errors = feat.cycle_features([(t, x)], *levels, reference=40e3)
    p = feat.slips(t, x, *levels)[0]
    assert values["breakaway"] == pytest.approx(p.max(), rel=1e-12)  # every peak is the same
    assert values["breakaway"] == pytest.approx(s.max(), rel=1e-12)
    # whole cycles of a sawtooth from 8 to 40 kN.m, 20 s up and 2 s down: the mean of the two ramps
    assert values["cycle_mean"] == pytest.approx(24e3, rel=0.01)
    assert values["slip_trough"] == pytest.approx(8e3, rel=0.1)
    assert errors["breakaway"] == pytest.approx(0.0, abs=1e-6)


def test_the_slip_map_reads_the_trough_at_the_reference_peak():
    # the trough after a slip falls linearly with the peak it slipped from: trough = 8 - 0.9 (peak - 38)
    rng = np.random.default_rng(3)
    peaks = rng.uniform(33e3, 40e3, 12)
    troughs = 8e3 - 0.9 * (peaks - 38e3)
    t, x = sawtooth(peaks, np.concatenate([[8e3], troughs]), rise=20.0, fall=6.0)
    levels = feat.slip_levels(t, x)
    values, _ = feat.cycle_features([(t, x)], *levels, reference=38e3)
    assert values["slip_trough"] == pytest.approx(8e3, rel=0.03)
    # the break-away torque is the mean of the upper half of the peaks (premature slips left out)
    p = np.sort(feat.slips(t, x, *levels)[0])
    assert values["breakaway"] == pytest.approx(np.mean(p[p.size // 2:]), rel=1e-12)


def test_runs_that_do_not_stick_and_slip_are_left_out_of_the_pool():
    t, x = sawtooth([40e3] * 8, [8e3] * 9)
    steady = np.full_like(t, 23e3)
    levels = feat.slip_levels(t, x)
    alone, _ = feat.cycle_features([(t, x)], *levels, reference=40e3)
    pooled, _ = feat.cycle_features([(t, steady), (t, x)], *levels, reference=40e3)
    assert pooled == alone
    none, _ = feat.cycle_features([(t, steady)], *levels, reference=40e3)
    assert all(np.isnan(v) for v in none.values())


def test_a_fading_transient_is_not_a_limit_cycle():
    t = np.arange(0.0, 40.0, DT)
    fading = 23e3 + 2e3 * np.exp(-t / 15.0) * np.sin(2 * np.pi * t / 7.5)
    sustained = 23e3 + 2e3 * np.sin(2 * np.pi * t / 7.5)
    assert not feat.limit_cycle(t, fading) and feat.limit_cycle(t, sustained)


def test_a_start_up_ripple_below_the_break_away_is_not_its_peak():
    # a wind-up with a dip of 5 % of a small torque early on, then the break-away at 28 kN.m
    t = np.arange(0.0, 30.0, DT)
    x = np.interp(t, [0, 5, 6, 12, 13, 30], [0, 8e3, 7.6e3, 28e3, 20e3, 23e3])
    assert feat.breakaway_peak(t, x) == pytest.approx(feat.running_mean(t, x, 1.0).max(), rel=1e-12)


def test_drive_realisations_dither_only_where_the_drive_changes():
    t = np.arange(0.0, 60.0, DT)
    rpm = np.round(np.interp(t, [0, 15, 60], [0, 120, 120]) * 2) / 2  # quantised to 0.5 rpm
    speed = rpm * np.pi / 30
    changing = _changing(speed)
    assert changing[t > 16].sum() == 0 and changing[(t > 0.5) & (t < 14.5)].all()
    assert drive_resolution(speed) == pytest.approx(0.25 * np.pi / 30, rel=1e-9)  # half the 0.5 rpm step
    torque = Channel("topdrive.torque", t, np.full(t.size, 2e4), unit="N.m")
    data = RigData([Channel("topdrive.speed", t, speed, unit="rad/s"), torque])
    problem = build_problem(None, data, ["topdrive.speed"], ["topdrive.torque"], (0.0, 60.0), "features", None,
                            0.002, realisations=3)
    assert problem.realisation(0) is data  # the measured drive itself
    for k in (1, 2):
        d = problem.realisation(k)["topdrive.speed"].values - speed
        assert np.all(d[t > 16] == 0.0) and np.all(np.abs(d) <= problem.dither["topdrive.speed"])
        assert np.any(d != 0.0)
    a, b = (problem.realisation(k)["topdrive.speed"].values for k in (1, 1))
    assert np.array_equal(a, b)  # the same realisation for every candidate
