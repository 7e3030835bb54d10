"""Rig data loading: CSV and LAS 2.0 into SI per channel; stamps, gaps and NaN reported; bad files named by line and column."""

import math

import numpy as np
import pytest

from drillstring import data as dsd

RPM = 2.0 * math.pi / 60.0  # rad/s per rpm, by definition
LBF = 0.45359237 * 9.80665  # N per lbf, by definition (avoirdupois pound x standard gravity)
FT = 0.3048  # m per ft, by definition


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


ASYNC_CSV = """\
# a rig export: surface channels at their own stamps, a downhole channel at others
TIME [s],SRPM [rpm],STOR [kN.m],HKLD [klbf],DRPM [rpm]
0.0,0,0.5,100,
0.1,,,,10
0.2,60,,101,
0.4,60.5,2.5,,
1.0,61,3.0,102,nan
1.4,,,,20
"""


def test_csv_asynchronous_channels_load_into_si_exactly(tmp_path):
    rig = dsd.load_csv(write(tmp_path, "rig.csv", ASYNC_CSV),
                       columns={"SRPM": "topdrive.speed", "STOR": "topdrive.torque", "HKLD": "hook.load"})
    assert rig.names == ["topdrive.speed", "topdrive.torque", "hook.load", "DRPM"]
    sp, tq, hk, dh = (rig[n] for n in rig.names)
    np.testing.assert_array_equal(sp.time, [0.0, 0.2, 0.4, 1.0])
    np.testing.assert_allclose(sp.values, np.array([0, 60, 60.5, 61]) * RPM, rtol=1e-15)
    np.testing.assert_array_equal(tq.time, [0.0, 0.4, 1.0])
    np.testing.assert_allclose(tq.values, [500.0, 2500.0, 3000.0], rtol=1e-15)
    np.testing.assert_allclose(hk.values, np.array([100, 101, 102]) * 1e3 * LBF, rtol=1e-14)
    assert (sp.unit, tq.unit, hk.unit) == ("rad/s", "N.m", "N")
    # the unmapped downhole channel goes to SI base units; its NaN sample is dropped and reported
    np.testing.assert_array_equal(dh.time, [0.1, 1.4])
    np.testing.assert_allclose(dh.values, np.array([10, 20]) * RPM, rtol=1e-15)
    assert any("DRPM" in m and "1 NaN" in m for m in rig.issues)


def test_units_given_as_options_override_the_header(tmp_path):
    p = write(tmp_path, "rig.csv", "t [min],STOR,SRPM [rpm]\n0,1,0\n0.5,2,1\n")
    rig = dsd.load_csv(p, columns={"STOR": "topdrive.torque"}, units={"STOR": "ft.lbf", "SRPM": "rad/s"})
    np.testing.assert_allclose(rig["topdrive.torque"].time, [0.0, 30.0])
    np.testing.assert_allclose(rig["topdrive.torque"].values, np.array([1.0, 2.0]) * FT * LBF, rtol=1e-14)
    np.testing.assert_allclose(rig["SRPM"].values, [0.0, 1.0])


def test_a_column_without_a_unit_is_si_only_for_table_names(tmp_path):
    p = write(tmp_path, "rig.csv", "time,topdrive.torque\n0,1\n1,2\n")
    assert dsd.load_csv(p)["topdrive.torque"].unit == "N.m"
    q = write(tmp_path, "rig2.csv", "time,STOR\n0,1\n1,2\n")
    with pytest.raises(dsd.DataError, match=r"rig2.csv:1:2: column 'STOR' has no unit"):
        dsd.load_csv(q)


def test_rigdata_csv_round_trip_is_exact(tmp_path):
    rig = dsd.load_csv(write(tmp_path, "rig.csv", ASYNC_CSV), columns={"SRPM": "topdrive.speed"})
    back = dsd.load_csv(rig.to_csv(tmp_path / "back.csv", fmt="%.17g"))
    assert back.names == rig.names
    for n in rig.names:
        np.testing.assert_array_equal(back[n].time, rig[n].time)
        np.testing.assert_array_equal(back[n].values, rig[n].values)


def test_out_of_order_repeated_stamps_and_gaps_are_reported(tmp_path):
    rows = "\n".join(f"{t},{v}" for t, v in [(0, 1), (1, 2), (3, 4), (2, 3), (3, 5), (4, 6), (5, 7), (20, 8), (21, 9)])
    rig = dsd.load_csv(write(tmp_path, "rig.csv", "time [s],topdrive.torque [N.m]\n" + rows + "\n"))
    ch = rig["topdrive.torque"]
    np.testing.assert_array_equal(ch.time, [0, 1, 2, 3, 4, 5, 20, 21])
    np.testing.assert_array_equal(ch.values, [1, 2, 3, 5, 6, 7, 8, 9])  # the last of the two t = 3 samples
    text = " | ".join(rig.issues)
    assert "1 time stamps out of order" in text and "1 repeated time stamps" in text
    assert "gap of 15 s between t = 5 s and 20 s" in text
    assert ch.gaps() == [(5.0, 20.0)]


def test_iso_date_times_become_seconds_after_the_first(tmp_path):
    p = write(tmp_path, "rig.csv", "TIME,STOR [kN.m]\n2021-11-16T10:00:00,1\n2021-11-16T10:00:00.2,2\n"
                                   "2021-11-16T10:01:00,3\n")
    np.testing.assert_allclose(dsd.load_csv(p)["STOR"].time, [0.0, 0.2, 60.0], atol=1e-9)


@pytest.mark.parametrize("text, message", [
    ("time [s],STOR [kN.m]\n0,1\n1,x\n", r"rig.csv:3:2 \(column 'STOR'\): cannot read 'x' as a number"),
    ("time [s],STOR [kN.m]\n0,1\n1,2,3\n", r"rig.csv:3: 3 cells, but the header has 2 columns"),
    ("time [s],STOR [kN.m]\n0,1\n,2\n", r"rig.csv:3:1 \(column 'time'\): empty time stamp"),
    ("time [s],STOR [furlong.m]\n0,1\n", r"rig.csv:1:2 \(column 'STOR'\): unknown unit 'furlong.m'|cannot be converted"),
    ("time [s],STOR [klb]\n0,1\n", r"rig.csv:1:2 \(column 'STOR'\): unit 'klb' .* cannot be converted to N.m"),
    ("time [s],STOR [kN.m],STOR [kN.m]\n0,1,1\n", r"rig.csv:1:3: column 'STOR' appears twice"),
    ("# only a comment\n", r"rig.csv: no header line"),
])
def test_malformed_csv_names_file_line_and_column(tmp_path, text, message):
    with pytest.raises(dsd.DataError, match=message):
        dsd.load_csv(write(tmp_path, "rig.csv", text), columns={"STOR": "topdrive.torque"} if "STOR" in text else None)


def test_unknown_column_in_the_map_is_an_error(tmp_path):
    with pytest.raises(dsd.DataError, match=r"no column 'SRPM' in the header"):
        dsd.load_csv(write(tmp_path, "rig.csv", "time [s],STOR [kN.m]\n0,1\n"), columns={"SRPM": "topdrive.speed"})


def las_text(index_line, index_unit, rows, null="-999.25"):
    return f"""~Version Information
 VERS.   2.0 : CWLS LOG ASCII STANDARD - VERSION 2.0
 WRAP.   NO  : One line per depth step
~Well Information
 STRT.{index_unit} {rows[0][0]} : START
 STOP.{index_unit} {rows[-1][0]} : STOP
 STEP.{index_unit} 0 : STEP
 NULL.   {null} : NULL VALUE
 WELL.   SYNTHETIC : WELL
~Curve Information
 {index_line}
 SRPM.RPM  : surface rpm
 STOR.KN.M : surface torque
~A
""" + "\n".join(" ".join(str(x) for x in r) for r in rows) + "\n"


def test_time_indexed_las_loads_into_si(tmp_path):
    p = write(tmp_path, "rig.las", las_text("TIME.S : time", "S", [(0.0, 0, 1.0), (0.2, 60, -999.25), (0.4, 61, 3.0)]))
    rig = dsd.load(p, columns={"SRPM": "topdrive.speed", "STOR": "topdrive.torque"})
    assert rig.index == "time"
    np.testing.assert_allclose(rig["topdrive.speed"].values, np.array([0, 60, 61]) * RPM, rtol=1e-15)
    np.testing.assert_array_equal(rig["topdrive.torque"].time, [0.0, 0.4])  # the NULL sample is dropped
    np.testing.assert_allclose(rig["topdrive.torque"].values, [1000.0, 3000.0], rtol=1e-15)
    assert any("STOR" in m and "NaN" in m for m in rig.issues)


def test_depth_indexed_las_gives_depth_in_metres(tmp_path):
    p = write(tmp_path, "log.las", las_text("DEPT.FT : depth", "FT", [(1000, 60, 10), (1001, 61, 11)]))
    rig = dsd.load_las(p)
    assert rig.index == "depth"
    np.testing.assert_allclose(rig["SRPM"].time, np.array([1000.0, 1001.0]) * FT, rtol=1e-15)


def test_malformed_las_names_line_and_column(tmp_path):
    text = las_text("TIME.S : time", "S", [(0.0, 0, 1.0), (0.2, "abc", 2.0)])
    line = text.splitlines().index("0.2 abc 2.0") + 1
    with pytest.raises(dsd.DataError, match=rf"rig.las:{line}:2: cannot read 'abc' as a number"):
        dsd.load_las(write(tmp_path, "rig.las", text))
    short = las_text("TIME.S : time", "S", [(0.0, 0, 1.0), (0.2, 2.0)])
    with pytest.raises(dsd.DataError, match=r"rig.las:\d+: 2 values, but the ~C section defines 3 curves"):
        dsd.load_las(write(tmp_path, "rig.las", short))
