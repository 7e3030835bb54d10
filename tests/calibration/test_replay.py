"""Replay: the model driven by a measured top-drive speed gives back the measured torque to the noise level."""

import json

import numpy as np
import pytest

import drillstring as ds
from drillstring.calibration.replay import drive_setup
from drillstring.data import Channel, RigData
from tests.helpers.rig_records import record


def test_replaying_a_simulated_record_gives_back_its_torque_to_the_noise_level():
    case, rig = record("plateaus")
    rep = ds.replay(case, rig, drive="topdrive.speed", compare=["topdrive.torque", "bit.speed"], window=(30.0, 110.0))
    c = rep["topdrive.torque"]
    truth = case.run()
    noise = np.sqrt(np.mean((c.measured - np.interp(c.time, truth.time, truth["topdrive.torque"])) ** 2))
    assert 0.008 < noise / np.mean(c.measured) < 0.012  # the record's 1 % torque noise
    # measured = truth + noise, simulated = truth driven by the 0.5-rpm-quantised, jittered speed
    assert c.rms < 1.6 * noise
    for label, feats in rep.features_measured["topdrive.torque"].items():
        assert rep.features_simulated["topdrive.torque"][label]["mean"] == pytest.approx(feats["mean"], rel=2e-3)
    assert rep["bit.speed"].rms < 0.05 * np.mean(rep["bit.speed"].measured)


def test_replay_writes_csv_json_and_the_overlay(tmp_path):
    case, rig = record("plateaus")
    rep = ds.replay(case, rig, compare="topdrive.torque", window=(0.0, 40.0))
    files = rep.write(tmp_path)
    assert set(files) == {"csv", "json", "figure"} and (tmp_path / "replay.png").stat().st_size > 10_000
    rows = (tmp_path / "replay.csv").read_text().splitlines()
    assert rows[0] == "channel,time [s],measured,simulated,unit"
    assert len(rows) - 1 == rep["topdrive.torque"].time.size
    doc = json.loads((tmp_path / "replay.json").read_text())
    assert doc["compare"]["topdrive.torque"]["unit"] == "N.m" and doc["window"] == [0.0, 40.0]
    assert set(doc["stick_slip_severity"]) == {"simulated", "measured"}


def test_drive_channels_become_the_matching_inputs_and_mode():
    t = np.array([0.0, 1.0, 2.0])
    rig = RigData([Channel("topdrive.speed", t, [0.0, 1.0, 1.0], "rad/s"),
                   Channel("topdrive.motor_torque", t, [0.0, 5.0, 5.0], "N.m"),
                   Channel("bit.weight_on_bit", t, [0.0, 1e4, 1e4], "N")])
    params, inputs = drive_setup(rig, ["topdrive.speed", "bit.weight_on_bit"])
    assert params == {"topdrive.mode": 1} and set(inputs) == {"topdrive.speed_command", "bit.weight_on_bit"}
    params, inputs = drive_setup(rig, "topdrive.motor_torque")
    assert params == {"topdrive.mode": 0} and set(inputs) == {"topdrive.motor_torque"}
    with pytest.raises(ValueError, match="cannot both drive the model"):
        drive_setup(rig, ["topdrive.speed", "topdrive.motor_torque"])


@pytest.mark.parametrize("kwargs, message", [
    ({"drive": "topdrive.torque"}, r"drive: the data has no channel 'topdrive.torque'|'topdrive.torque' is output"),
    ({"drive": "bit.torque"}, r"drive: the data has no channel 'bit.torque'"),
    ({"compare": "topdrive.speed_command"}, r"compare: 'topdrive.speed_command' is input; only outputs"),
    ({"compare": "bit.torque"}, r"compare: the data has no channel 'bit.torque'"),
    ({"window": (500.0, 600.0)}, r"window: \(500, 600\) s does not overlap the record"),
])
def test_bad_replay_arguments_are_named(kwargs, message):
    case, rig = record("plateaus")
    with pytest.raises(ValueError, match=message):
        ds.replay(case, rig, **kwargs)


def test_a_measured_output_cannot_drive():
    case, rig = record("plateaus")
    with pytest.raises(ValueError, match=r"drive: 'topdrive.torque' is output; a drive channel must be"):
        ds.replay(case, rig, drive="topdrive.torque")
