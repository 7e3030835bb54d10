"""The pieces every result, file reader and exporter of the package shares: the time-series base of the three
result classes, the TOML reader with its unknown-key check, and the atomic file writer."""

import os

import numpy as np
import pytest

import drillstring as ds
from drillstring.atomic import write_atomically, write_text_atomically
from drillstring.controllers import ClosedLoopResult
from drillstring.cosim import CosimResult
from drillstring.timeseries import TimeSeries
from drillstring.tomlfile import check_keys, read_toml


def test_the_three_result_classes_share_the_time_series_base():
    for cls in (ds.Result, ClosedLoopResult, CosimResult):
        assert issubclass(cls, TimeSeries)


def test_result_csv_reads_back_the_same_doubles(tmp_path):
    res = ds.simulate({"topdrive.mode": 1}, t_end=0.5, output_interval=0.01, inputs={"topdrive.speed_command": 10.0})
    back = ds.Result.from_csv(res.to_csv(tmp_path / "r.csv"))
    assert back.names == res.names
    assert np.array_equal(back.time, res.time)
    for name in res.names:
        assert np.array_equal(back[name], res[name]), name


def test_closed_loop_and_cosim_results_write_the_same_csv_layout(tmp_path):
    t = np.array([0.0, 0.1, 0.2])
    third = 1.0 / 3.0
    loop = ClosedLoopResult(t, {"setpoint.speed": t * 0 + 1.0, "motor_torque": t + third}, dt=0.01, wall_time=0.0)
    co = CosimResult(t, {"string.bit.speed": t + third}, "jacobi", 0.1, 0.0)
    for res, header in ((loop, "time,setpoint.speed,motor_torque"), (co, "time,string.bit.speed")):
        lines = res.to_csv(tmp_path / "x.csv").read_text().splitlines()
        assert lines[0] == header and len(lines) == 4
        assert float(lines[2].split(",")[-1]) == res[res.names[-1]][1]  # 17 digits: exact
    assert loop.units["motor_torque"] == "N.m" and loop.units["time"] == "s"
    assert "motor_torque" in loop and list(loop) == loop.names


def test_unknown_columns_are_key_errors_that_name_the_closest(tmp_path):
    loop = ClosedLoopResult([0.0], {"motor_torque": [1.0]}, dt=0.01, wall_time=0.0)
    with pytest.raises(KeyError, match="motor_torqe.*did you mean 'motor_torque'"):
        loop["motor_torqe"]
    co = CosimResult([0.0], {"string.bit.speed": [1.0]}, "jacobi", 0.1, 0.0)
    with pytest.raises(KeyError, match="'string.bit.sped' was not recorded"):
        co["string.bit.sped"]


def test_to_dataframe_is_indexed_by_time_with_units():
    loop = ClosedLoopResult([0.0, 0.5], {"motor_torque": [1.0, 2.0]}, dt=0.01, wall_time=0.0)
    df = loop.to_dataframe()
    assert df.index.name == "time" and list(df.columns) == ["motor_torque"]
    assert df["motor_torque"].iloc[1] == 2.0 and df.attrs["units"]["motor_torque"] == "N.m"


def test_a_toml_syntax_error_names_the_file_and_the_line(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('[case]\nname = "x"\nt_end = = 1\n')
    with pytest.raises(ValueError, match=r"bad\.toml: not valid TOML \(.*line 3") as info:
        read_toml(path)
    assert str(path) in str(info.value)
    with pytest.raises(ValueError, match="no such sweep file"):
        read_toml(tmp_path / "nope.toml", "sweep file")


def test_unknown_keys_name_the_full_path_the_allowed_keys_and_the_closest():
    with pytest.raises(ValueError, match=r"unknown key 'sweep\.axes\[0\]\.vaules' \(allowed: name, values; "
                                         r"did you mean 'values'\?\)"):
        check_keys({"name": "x", "vaules": [1]}, ("name", "values"), "sweep.axes[0].")
    with pytest.raises(ValueError, match=r"unknown table 'imputs' .*did you mean 'inputs'"):
        check_keys({"imputs": {}}, ("case", "inputs"), "", "table")
    with pytest.raises(ValueError, match="case: must be a table"):
        check_keys(3, ("name",), "case.")


def test_a_failed_atomic_write_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "out" / "file.txt"
    write_text_atomically(target, "old")

    def broken(tmp):
        with open(tmp, "w") as f:
            f.write("half")
        raise OSError("disk full")

    with pytest.raises(OSError, match="disk full"):
        write_atomically(target, broken)
    assert target.read_text() == "old"
    assert sorted(p.name for p in target.parent.iterdir()) == ["file.txt"]


def test_an_atomic_write_gives_the_permissions_of_a_new_file(tmp_path):
    reference = tmp_path / "plain.txt"
    reference.write_text("x")
    made = write_text_atomically(tmp_path / "atomic.txt", "x")
    assert os.stat(made).st_mode == os.stat(reference).st_mode
