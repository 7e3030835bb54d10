"""`drillstring replay` and `drillstring calibrate` on the shipped synthetic record; user errors in one line, exit 2."""

import argparse
import json

import pytest

from drillstring.cli.calibration import add_calibrate_parser, add_replay_parser
from tests.helpers.rig_records import EXAMPLE

MAP = "SRPM=topdrive.speed,STOR=topdrive.torque,HKLD=hook.load,DRPM=bit.speed"
DELAY = "topdrive.speed=0.2,topdrive.torque=0.2,hook.load=0.2"


def run(argv):
    parser = argparse.ArgumentParser(prog="drillstring")
    sub = parser.add_subparsers(dest="command", required=True)
    add_replay_parser(sub)
    add_calibrate_parser(sub)
    args = parser.parse_args([str(a) for a in argv])
    return args.func(args)


def test_replay_command_writes_its_files(tmp_path, capsys):
    rc = run(["replay", EXAMPLE / "truth.toml", EXAMPLE / "record_plateaus.csv", "--map", MAP, "--delay", DELAY,
              "--compare", "topdrive.torque,bit.speed", "--window", "30,110", "--out", tmp_path])
    assert rc == 0
    assert {p.name for p in tmp_path.iterdir()} == {"replay.csv", "replay.json", "replay.png"}
    doc = json.loads((tmp_path / "replay.json").read_text())
    assert doc["compare"]["topdrive.torque"]["rms_relative"] < 0.02
    assert "topdrive.torque: rms misfit" in capsys.readouterr().out


def test_calibrate_command_fits_the_shipped_record(tmp_path, capsys):
    rc = run(["calibrate", EXAMPLE / "start.toml", EXAMPLE / "record_plateaus.csv", "--map", MAP, "--delay", DELAY,
              "--fit", "side_friction.dynamic_coefficient=0.1:0.4", "--window", "30,110", "--serial",
              "--profile-points", "3", "--out", tmp_path])
    assert rc == 0
    assert {"calibration.json", "fitted_case.toml", "fit.png", "misfit.png"} <= {p.name for p in tmp_path.iterdir()}
    doc = json.loads((tmp_path / "calibration.json").read_text())
    fit = doc["fitted"]["side_friction.dynamic_coefficient"]
    assert fit["value"] == pytest.approx(0.225, rel=0.03) and (fit["lower"], fit["upper"]) == (0.1, 0.4)
    out = capsys.readouterr()
    assert "side_friction.dynamic_coefficient = 0.22" in out.out and "calibrate: evaluation" in out.err


@pytest.mark.parametrize("extra, message", [
    (["--fit", "side_friction.dynamic_coefficent"], "unknown parameter 'side_friction.dynamic_coefficent'"),
    (["--fit", "side_friction.dynamic_coefficient=0.1"], "--fit side_friction.dynamic_coefficient: bounds are LO:HI"),
    (["--fit", "side_friction.dynamic_coefficient", "--window", "30"], "--window expects T0,T1"),
    (["--fit", "side_friction.dynamic_coefficient", "--map", "SRPM"], "--map expects NAME=VALUE"),
    (["--fit", "side_friction.dynamic_coefficient", "--delay", "nope=0.2"], "no channel 'nope'"),
    (["--fit", "side_friction.dynamic_coefficient", "--target", "bit.torque"], "target: the data has no channel"),
])
def test_calibrate_user_errors_are_one_line_with_exit_code_2(tmp_path, capsys, extra, message):
    rc = run(["calibrate", EXAMPLE / "start.toml", EXAMPLE / "record_plateaus.csv", "--map", MAP, "--serial",
              "--out", tmp_path] + extra)
    err = capsys.readouterr().err
    assert rc == 2 and err.startswith("drillstring: error: ") and message in err and err.count("\n") == 1


def test_bad_files_are_user_errors(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("TIME [s],STOR [kN.m]\n0,1\n0.2,oops\n")
    assert run(["replay", EXAMPLE / "truth.toml", bad, "--out", tmp_path / "o"]) == 2
    assert "bad.csv:3:2 (column 'STOR'): cannot read 'oops' as a number" in capsys.readouterr().err
    assert run(["replay", tmp_path / "none.toml", bad, "--out", tmp_path / "o"]) == 2
    assert "no such case file" in capsys.readouterr().err
