"""Result: indexing by name, units, CSV round trip, profiles, summary."""

import csv

import numpy as np
import pandas as pd  # installed with the test extras (xarray needs it); optional for the package
import pytest

import drillstring as ds


@pytest.fixture(scope="module")
def result():
    params = {"topdrive.mode": 1, "bit.model": 1, "pipe.length": 1000.0, "bha.length": 100.0,
              "bit.inertia": 50.0, "solver.cell_length": 25.0}
    inputs = {"topdrive.speed_command": ([0.0, 2.0], [0.0, 5.0]), "bit.weight_on_bit": 50e3}
    return ds.simulate(params, t_end=6.0, output_interval=0.02, inputs=inputs, profile_times=[1.0, 3.0, 5.0])


def test_indexing_by_name(result):
    assert result.time[0] == 0.0 and result.time[-1] == pytest.approx(6.0)
    assert np.allclose(np.diff(result.time), 0.02)
    assert result.names == ds.input_names() + ds.output_names()
    for name in result.names:
        assert result[name].shape == result.time.shape
        assert name in result
    assert result["time"] is result.time
    assert result.units["bit.speed"] == "rad/s" and result.units["time"] == "s"
    # The prescribed top speed follows the (times, values) schedule.
    assert np.interp(1.0, result.time, result["topdrive.speed"]) == pytest.approx(2.5, abs=0.02)
    assert result["topdrive.speed"][-1] == pytest.approx(5.0)
    with pytest.raises(KeyError, match="bit.sped"):
        result["bit.sped"]


def test_run_metadata(result):
    sim = ds.Simulator(result.parameters)
    assert result.dt == sim.dt > 0
    assert result.cells == result.grid["segments"] == 44
    assert result.parameters["bit.inertia"] == 50.0
    assert result.parameters["material.density"] == ds.defaults()["material.density"]
    assert result.wall_time >= 0


def test_profiles_have_the_grid_shape(result):
    p = result.profiles
    assert p.speed.shape == p.torque.shape == (3, len(p.depth))
    assert p.depth[0] == 0.0 and p.depth[-1] == pytest.approx(1100.0)
    # Profiles are taken at the last step at or before each requested time.
    assert np.all(p.times <= np.array([1.0, 3.0, 5.0]) + 1e-12)
    assert np.all(np.array([1.0, 3.0, 5.0]) - p.times < result.dt + 1e-12)
    # The profile's end points are the top and bit speeds at that time.
    assert p.speed[-1, 0] == pytest.approx(5.0)
    assert ds.simulate(t_end=0.1).profiles is None


def test_csv_round_trip(result, tmp_path):
    path = result.to_csv(tmp_path / "ts.csv")
    with path.open() as f:
        header = next(csv.reader(f))
    assert header == ["time"] + result.names  # plain public names, no units in the header
    back = ds.Result.from_csv(path)
    assert back.names == result.names
    np.testing.assert_allclose(back.time, result.time, rtol=1e-11, atol=1e-12)
    for name in result.names:
        np.testing.assert_allclose(back[name], result[name], rtol=1e-10, atol=1e-9 * max(1.0, np.abs(result[name]).max()))
    assert back.summary()["stick_slip_severity"] == pytest.approx(result.summary()["stick_slip_severity"], rel=1e-9)


def test_csv_with_unknown_column_is_rejected(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("time,bit.speedy\n0,1\n")
    with pytest.raises(ValueError, match="bit.speedy"):
        ds.Result.from_csv(bad)


def test_summary_uses_the_window(result):
    w = result["bit.speed"]
    full = result.summary()
    assert full["stick_slip_severity"] == pytest.approx((w.max() - w.min()) / (2 * w.mean()))
    late = result.summary((3.0, 6.0))
    m = result.time >= 3.0 - 1e-12
    assert late["window"] == [3.0, 6.0] and late["samples"] == int(m.sum())
    assert late["stick_slip_severity"] == pytest.approx(ds.metrics.stick_slip_severity(w[m]))
    assert late["bit_speed_mean_rpm"] == pytest.approx(ds.metrics.rpm(w[m].mean()))
    assert late["dt"] == result.dt and late["cells"] == result.cells
    with pytest.raises(ValueError, match="window"):
        result.summary((10.0, 20.0))


def test_dataframe_is_optional(result):
    df = result.to_dataframe()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == result.names
    np.testing.assert_array_equal(df["bit.speed"].to_numpy(), result["bit.speed"])
