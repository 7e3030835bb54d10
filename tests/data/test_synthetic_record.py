"""The shipped synthetic rig record: the defects docs/estimation.md promises, and remade bit for bit by its script."""

import importlib.util

import numpy as np

from drillstring import data as dsd
from tests.helpers.rig_records import EXAMPLE

COLUMNS = {"SRPM": "topdrive.speed", "STOR": "topdrive.torque", "HKLD": "hook.load", "DRPM": "bit.speed"}


def test_record_has_5_hz_surface_channels_a_gap_and_a_1_hz_downhole_channel():
    rig = dsd.load_csv(EXAMPLE / "record.csv", columns=COLUMNS)
    for name in ("topdrive.speed", "topdrive.torque", "hook.load"):
        ch = rig[name]
        assert abs(ch.median_interval - 0.2) < 0.01
        [(a, b)] = ch.gaps()
        assert a < 60.0 and b > 62.0 and b - a < 2.5
    assert not np.array_equal(rig["topdrive.torque"].time[:100], rig["topdrive.speed"].time[:100])  # own stamps
    assert rig["bit.speed"].median_interval == 1.0
    steps = np.diff(np.unique(np.round(rig["topdrive.speed"].values / dsd.to_si([0.5], "rpm", "rad/s")[0][0], 9)))
    assert np.allclose(steps, np.round(steps))  # speeds on the 0.5 rpm grid
    assert rig["topdrive.speed"].time[0] >= 0.2 - 0.02  # logged 0.2 s late, with ±20 ms of jitter


def test_the_script_remakes_the_shipped_files(tmp_path):
    spec = importlib.util.spec_from_file_location("make_record", EXAMPLE / "make_record.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    import drillstring as ds

    made = mod.make(ds.load_case(EXAMPLE / "truth.toml"), tmp_path / "record.csv")
    assert made.read_bytes() == (EXAMPLE / "record.csv").read_bytes()
    band = mod.make(mod.stick_band(ds.load_case(EXAMPLE / "truth.toml")), tmp_path / "record_stick_band.csv")
    assert band.read_bytes() == (EXAMPLE / "record_stick_band.csv").read_bytes()
    start = ds.load_case(EXAMPLE / "start_stick_band.toml")  # the stick-band start differs only in its guesses
    truth = mod.stick_band(ds.load_case(EXAMPLE / "truth.toml"))
    differ = {k for k in truth.parameters if truth.parameters[k] != start.parameters.get(k)}
    assert differ == {"side_friction.static_coefficient", "side_friction.dynamic_coefficient", "damping.viscous"}
