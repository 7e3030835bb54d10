"""Stick-slip metrics and unit conversions."""

import math

import numpy as np
import pytest

from drillstring import metrics


def test_rpm_conversions():
    assert metrics.rpm(2 * math.pi) == pytest.approx(60.0)
    assert metrics.rad_per_s(60.0) == pytest.approx(2 * math.pi)
    x = np.array([0.0, 1.0, 10.0])
    np.testing.assert_allclose(metrics.rad_per_s(metrics.rpm(x)), x)
    assert isinstance(metrics.rpm(1.0), float)


def test_severity_is_half_range_over_mean():
    t = np.linspace(0.0, 10.0, 2001)
    steady = np.full_like(t, 10.0)
    assert metrics.stick_slip_severity(steady) == 0.0
    wave = 10.0 + 4.0 * np.sin(2 * np.pi * t)
    assert metrics.stick_slip_severity(wave) == pytest.approx(0.4, rel=1e-3)
    # Full stick-slip: the bit stops (min 0) and peaks at three times its mean.
    stick_slip = np.where(np.sin(2 * np.pi * t) > 0, 30.0 * np.sin(2 * np.pi * t), 0.0)
    sev = metrics.stick_slip_severity(stick_slip)
    assert sev == pytest.approx(30.0 / (2 * stick_slip.mean()))
    assert sev > 1.0
    assert math.isnan(metrics.stick_slip_severity(np.zeros(10)))
    with pytest.raises(ValueError):
        metrics.stick_slip_severity([])
    with pytest.raises(ValueError):
        metrics.stick_slip_severity([1.0, math.nan])


def test_stuck_fraction():
    assert metrics.stuck_fraction([0.0, 0.0, 1.0, 2.0]) == 0.5
    assert metrics.stuck_fraction([0.0005, 1.0]) == 0.5  # within the default 1e-3 rad/s
    assert metrics.stuck_fraction([0.0005, 1.0], threshold=0.0) == 0.0
    with pytest.raises(ValueError):
        metrics.stuck_fraction([1.0], threshold=-1.0)
