"""RigData.resample: hold and linear on exact signals, the anti-alias window mean, gaps left empty."""

import numpy as np
import pytest

from drillstring.data import Channel, RigData


def rig(*channels):
    return RigData(list(channels))


def test_zero_order_hold_and_linear_on_a_ramp():
    c = Channel("x", [0.0, 1.0, 2.0], [0.0, 10.0, 20.0])
    r = rig(c)
    t = np.array([0.0, 0.5, 1.0, 1.5, 2.0])
    np.testing.assert_array_equal(r.resample(0.5, "zoh").time, t)
    np.testing.assert_array_equal(r.resample(0.5, "zoh")["x"], [0, 0, 10, 10, 20])
    np.testing.assert_allclose(r.resample(0.5, "linear")["x"], [0, 5, 10, 15, 20])


def test_asynchronous_channels_share_one_time_base_outside_their_span_nan():
    a = Channel("a", [0.0, 1.0, 2.0, 3.0], [1.0, 1.0, 1.0, 1.0])
    b = Channel("b", [1.5, 2.5], [5.0, 7.0])
    out = rig(a, b).resample(0.5, "linear")
    np.testing.assert_array_equal(out.time, np.arange(0.0, 3.01, 0.5))
    assert np.isnan(out["b"][:3]).all() and np.isnan(out["b"][-1])
    np.testing.assert_allclose(out["b"][3:6], [5.0, 6.0, 7.0])
    filled = rig(a, b).resample(0.5, "linear", fill=True)
    np.testing.assert_allclose(filled["b"], [5, 5, 5, 5, 6, 7, 7])


def test_downsampling_averages_over_each_interval_so_a_fast_sine_does_not_alias():
    # 5 Hz samples of a 1 Hz sine on an offset: resampled every 2 s, a plain pick would return
    # arbitrary points of the sine; the window mean over whole periods returns the offset.
    t = np.arange(0.0, 20.0001, 0.2)
    c = Channel("x", t, 3.0 + np.sin(2 * np.pi * 1.0 * t))
    out = rig(c).resample(2.0, "linear", start=2.1, end=18.1)
    np.testing.assert_allclose(out["x"], 3.0, atol=2e-2)
    picked = rig(c).resample(2.0, "linear", start=2.1, end=18.1, anti_alias=False)
    # a plain pick of every 2nd second lands on the same phase each time: the sine aliases onto a false offset
    # (halfway between the samples at 2.0 s and 2.2 s of the linear interpolant)
    np.testing.assert_allclose(picked["x"], 3.0 + 0.5 * np.sin(2 * np.pi * 0.2))


def test_window_mean_of_a_linear_signal_is_exact():
    t = np.array([0.0, 0.3, 1.1, 2.0, 2.2, 4.0])  # uneven stamps
    c = Channel("x", t, 2.0 * t + 1.0)
    out = rig(c).resample(1.0, "linear", start=1.0, end=3.0)
    np.testing.assert_allclose(out["x"], 2.0 * out.time + 1.0, rtol=1e-12)


def test_gaps_are_nan_unless_filled():
    t = np.concatenate([np.arange(0.0, 5.01, 0.2), np.arange(8.0, 10.01, 0.2)])
    c = Channel("x", t, np.ones_like(t))
    out = rig(c).resample(0.5, "zoh")
    inside = (out.time > 5.0) & (out.time < 8.0)
    assert np.isnan(out["x"][inside]).all() and not np.isnan(out["x"][~inside]).any()
    assert not np.isnan(rig(c).resample(0.5, "zoh", fill=True)["x"]).any()


@pytest.mark.parametrize("kwargs, message", [
    ({"dt": 0.0}, r"dt: must be a finite number > 0"),
    ({"dt": 1.0, "method": "cubic"}, r"method: must be one of zoh, linear"),
    ({"dt": 1.0, "names": ["nope"]}, r"no channel 'nope'"),
])
def test_bad_resample_arguments_are_named(kwargs, message):
    with pytest.raises((ValueError, KeyError), match=message):
        rig(Channel("x", [0.0, 1.0], [0.0, 1.0])).resample(**kwargs)


def test_channel_rejects_unsorted_stamps():
    with pytest.raises(ValueError, match=r"x: time stamps must be finite and strictly increasing"):
        Channel("x", [0.0, 2.0, 1.0], [1.0, 2.0, 3.0])
