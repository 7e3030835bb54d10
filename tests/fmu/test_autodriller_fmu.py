"""The AutoDriller FMU (FMI 2.0 and 3.0 Co-Simulation): its model description is the core's table with the
issue's names, it samples on the grid t0 + n·period, its state round-trips, bad values give Error with a
logged message, and in co-simulation with the DrillString FMU it is the Python AutoDriller bit for bit, with
or without a top-drive controller; the example system file runs."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import fmpy
from fmpy.validation import validate_fmu

import drillstring.fmu as dfmu
from drillstring import controllers as C, cosim
from drillstring.autodriller import MEASUREMENTS, AutoDriller, autodriller_variables
from tests.helpers import fmu as fmu_helpers
from tests.helpers.fmu import VERSIONS, expect_error

MODEL = "AutoDriller"
OUT = "hoist.velocity"
EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "cosim" / "autodriller_soft_torque.toml"



@pytest.fixture(scope="module")
def fmu_model():
    return MODEL


@pytest.fixture(scope="module")
def files(fmu_files):
    return fmu_files


class Fmu(fmu_helpers.Fmu):
    """The shared driver, the instance named as in the example system."""

    def __init__(self, unpacked, version, token=None):
        super().__init__(unpacked, version, name="driller", token=token)


# --- the FMU as a file -------------------------------------------------------------------------------------
@pytest.mark.parametrize("version", VERSIONS)
def test_validate_fmu_finds_no_problem(files, version):
    assert validate_fmu(str(files[version])) == []


@pytest.mark.parametrize("version", VERSIONS)
def test_model_description_is_the_autodriller_table_with_the_issues_names(unpacked, version):
    _, md = unpacked[version]
    table = autodriller_variables()
    vars_ = [v for v in md.modelVariables if v.name != "time"]
    assert [v.name for v in vars_] == [t["name"] for t in table]
    assert [v.valueReference for v in vars_] == list(range(1, len(table) + 1))
    for v, t in zip(vars_, table):
        assert v.causality == t["causality"]
        if t["type"] == "Real":
            assert v.unit == (t["unit"] or None)
        if t["causality"] != "output":
            assert float(v.start) == t["start"]
    by = {v.name: v for v in vars_}
    inputs = [n for n, v in by.items() if v.causality == "input"]
    assert inputs == list(MEASUREMENTS)
    assert inputs[:5] == ["setpoint.weight_on_bit", "setpoint.rate_of_penetration", "measured.hook_load",
                          "measured.torque", "measured.bit_depth"]
    assert by[OUT].causality == "output" and by[OUT].unit == "m/s"
    for name in ("autodriller.mode", "autodriller.torque_limit", "autodriller.off_bottom_hook_load",
                 "autodriller.sample_period", "autodriller.wob_kp", "autodriller.wob_ki",
                 "autodriller.max_velocity", "autodriller.min_velocity", "autodriller.max_acceleration"):
        assert by[name].causality == "parameter", name
    assert by["autodriller.mode"].type == ("Integer" if version == 2 else "Int32")
    assert by["autodriller.torque_limit"].unit == "N.m"


def test_token_is_shared_by_both_versions_and_differs_from_the_other_models(unpacked):
    assert unpacked[2][1].guid == unpacked[3][1].guid
    others = {fmpy.read_model_description(str(dfmu.packaged_fmu(2, m))).guid for m in dfmu.MODELS if m != MODEL}
    assert unpacked[2][1].guid not in others


@pytest.mark.parametrize("version", VERSIONS)
def test_binary_exports_exactly_the_fmi_functions_and_needs_only_the_c_runtime(unpacked, version):
    fmu_helpers.check_binary_exports_exactly_the_fmi_functions_and_needs_only_the_c_runtime(unpacked, version, MODEL)


def test_cli_exports_the_autodriller(tmp_path):
    out = tmp_path / "AutoDriller.fmu"
    subprocess.run([sys.executable, "-m", "drillstring", "fmu", "export", "--model", MODEL, "--fmi-version", "3",
                    "--output", str(out)], check=True, capture_output=True, text=True)
    assert out.read_bytes() == dfmu.packaged_fmu(3, MODEL).read_bytes()


# --- the controller sample by sample ------------------------------------------------------------------------
def measurements(k):
    return {"setpoint.weight_on_bit": 4e4, "setpoint.rate_of_penetration": 0.0,
            "measured.hook_load": 1e6 - 3e4 * (1.0 + math.sin(0.05 * k)),
            "measured.torque": 5e3 + 1e3 * math.cos(0.1 * k),
            "measured.bit_depth": 1e-3 * k, "measured.weight_on_bit": 0.0}


@pytest.mark.parametrize("version", VERSIONS)
def test_fmu_is_the_python_autodriller_on_the_start_time_grid(unpacked, version):
    params = {"autodriller.sample_period": 0.07, "autodriller.torque_limit": 5.5e3, "autodriller.filter_time": 0.3}
    start = 2.0
    f = Fmu(unpacked, version).init(params, start=start)
    assert f.get(OUT) == 0.0  # before the first doStep
    py = AutoDriller(params, start_time=start)
    h = 0.02
    outs = []
    for k in range(300):
        t = start + k * h
        f.set(measurements(k))
        f.step(h, t=t)
        assert f.get(OUT) == py.step(t, measurements(k))
        outs.append(f.get(OUT))
    assert len(set(outs)) > 50 and py.samples == math.floor(299 * h / 0.07 + 1e-9) + 1
    f.terminate_and_free()


@pytest.mark.parametrize("version", VERSIONS)
def test_state_round_trip_direct_and_serialized(unpacked, version):
    params = {"autodriller.sample_period": 0.05, "autodriller.torque_limit": 5.5e3}
    f = Fmu(unpacked, version).init(params)

    def run(inst, ks):
        out = []
        for k in ks:
            inst.set(measurements(k))
            inst.step(0.02, t=k * 0.02)
            out.append((inst.get(OUT), inst.get("autodriller.weight_on_bit")))
        return out

    run(f, range(103))
    s = f.get_state()
    raw = f.serialize(s)
    held = f.get(OUT)
    ref = run(f, range(103, 250))
    f.set_state(s)
    assert f.get(OUT) == held
    assert run(f, range(103, 250)) == ref
    g = Fmu(unpacked, version).init({})  # other parameters
    g.set_state(g.deserialize(raw))
    assert g.get(OUT) == held and g.get("autodriller.sample_period") == 0.05
    assert run(g, range(103, 250)) == ref
    expect_error(g, g.deserialize, bytes(raw[:-3]), match="the serialized FMU state is truncated")
    expect_error(g, g.deserialize, bytes(raw) + b"\0", match="the serialized FMU state has trailing bytes")
    expect_error(g, g.deserialize, b"DSWOBCS\0" + bytes(raw[8:]), match="not a serialized AutoDriller FMU state")


# --- errors ------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("version", VERSIONS)
def test_bad_values_give_error_with_a_logged_message_naming_the_parameter(unpacked, version):
    for name, value, message in (
            ("autodriller.sample_period", 0.0, "autodriller.sample_period: must be in (0, 3600], got 0"),
            ("autodriller.sample_period", math.nan, "autodriller.sample_period: must be finite, got nan"),
            ("autodriller.torque_limit", -1.0, "autodriller.torque_limit: must be in [0, 1000000000], got -1"),
            ("autodriller.off_bottom_hook_load", math.inf, "autodriller.off_bottom_hook_load: must be finite"),
            ("autodriller.wob_kp", 0.0, "autodriller.wob_kp: must be in (0, 1], got 0"),
            ("autodriller.max_acceleration", -0.1, "autodriller.max_acceleration: must be in [0, 1000]"),
            ("measured.hook_load", math.nan, "measured.hook_load: must be finite")):
        f = Fmu(unpacked, version)
        expect_error(f, f.setr(), [f.vr(name)], [value], match=message)
        f.fmu.reset()  # after an Error: Reset brings it back to the defaults
        f.init({})
        f.set(measurements(0))
        f.step(0.1, t=0.0)
        assert f.get(OUT) > 0.0  # WOB below its set-point: the block starts down
        f.terminate_and_free()
    f = Fmu(unpacked, version)
    expect_error(f, f.seti(), [f.vr("autodriller.mode")], [2], match="autodriller.mode: must be in [0, 1], got 2")
    f = Fmu(unpacked, version).enter({"autodriller.min_velocity": 0.05})  # above max_velocity 0.02
    expect_error(f, f.fmu.exitInitializationMode, match="autodriller.min_velocity: must be at most")
    f = Fmu(unpacked, version).init({})  # (each error leaves its instance in Error: a fresh one each)
    expect_error(f, f.setr(), [f.vr("autodriller.torque_limit")], [1.0], match="is a fixed parameter")
    f = Fmu(unpacked, version).init({})
    expect_error(f, f.setr(), [f.vr(OUT)], [1.0], match="hoist.velocity is an output")
    f = Fmu(unpacked, version).init({})
    expect_error(f, f.fmu.doStep, currentCommunicationPoint=1.0, communicationStepSize=0.1,
                 match="does not match the FMU's time")


# --- in co-simulation ----------------------------------------------------------------------------------------
STRING = {"axial.enabled": 1, "bit.model": 2, "topdrive.mode": 1, "initial.speed": math.pi, "solver.cell_length": 50.0}


def system(version, driller, topdrive=None):
    s = cosim.System()
    start = dict(STRING)
    if topdrive is not None:
        start["topdrive.mode"] = 0
    s.add_fmu("string", dfmu.packaged_fmu(version), start)
    if isinstance(driller, AutoDriller):
        s.add_autodriller("driller", driller)
    else:
        s.add_fmu("driller", dfmu.packaged_fmu(version, MODEL), driller)
    s.connect_autodriller("string", "driller")
    s.set_input("driller.setpoint.weight_on_bit", 50e3)
    order = ["driller", "string"]
    if topdrive is not None:
        s.add_controller("td", topdrive)
        s.connect_topdrive("string", "td")
        s.set_input("td.setpoint.speed", math.pi)
        order = ["td", "driller", "string"]
    else:
        s.set_input("string.topdrive.speed_command", math.pi)
    return s, order


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("with_topdrive", [False, True])
def test_fmu_equals_the_python_autodriller_bit_for_bit_in_the_same_closed_loop(version, with_topdrive):
    driller = AutoDriller.for_string(STRING)
    make_td = (lambda: C.SoftTorque.for_string({**STRING, "topdrive.mode": 0}, sample_period=0.02)) \
        if with_topdrive else (lambda: None)
    record = ["string.bit.weight", "string.hook.load", "string.bit.speed", "driller.hoist.velocity"]
    runs = []
    for d in (driller.fmu_start_values(), driller.copy()):
        s, order = system(version, d, make_td())
        runs.append(s.simulate(40.0, 0.02, order=order, record=record))
    fmu_run, py_run = runs
    for name in record:
        np.testing.assert_array_equal(fmu_run[name], py_run[name])
    assert np.ptp(fmu_run["driller.hoist.velocity"]) > 1e-3  # it moved the block
    assert fmu_run["string.bit.weight"].max() > 0.0


def test_example_system_file_loads_and_its_first_minute_closes_both_loops():
    system, sim = cosim.load_system(EXAMPLE)
    assert set(system.components) == {"string", "td", "driller"}
    assert sim["stop_time"] == 300.0  # the full run (about 20 s) is examples/autodriller.py; here a minute
    res = system.simulate(60.0, sim["step"], order=sim["order"], record=sim["record"])
    late = res.time > 40.0
    assert 0.5 * 50e3 < res["string.bit.weight"][late].mean() < 2.0 * 50e3
    assert res["driller.hoist.velocity"].max() > 0.0
    assert abs(res["string.topdrive.speed"][late].mean() - math.pi) < 0.05 * math.pi


def test_system_file_with_a_python_autodriller_equals_the_packaged_fmu(tmp_path):
    start = ", ".join(f'"{k}" = {v!r}' for k, v in STRING.items())

    def write(name, driller):
        path = tmp_path / f"{name}.toml"
        path.write_text(f"""
[simulation]
stop_time = 20.0
step = 0.02
order = ["driller", "string"]
record = ["string.bit.weight", "driller.hoist.velocity"]

[[fmu]]
name = "string"
model = "DrillString"
start_values = {{ {start} }}

{driller}

[[autodriller_loop]]
string = "string"
autodriller = "driller"

[inputs]
"string.topdrive.speed_command" = 3.141592653589793
"driller.setpoint.weight_on_bit" = 50000.0
""")
        return path

    python = write("python",
                   '[[controller]]\nname = "driller"\ntype = "AutoDriller"\nparameters = { torque_limit = 6000.0 }')
    packaged = write("packaged", '[[fmu]]\nname = "driller"\nmodel = "AutoDriller"\n'
                     'start_values = { "autodriller.torque_limit" = 6000.0 }')
    a, b = cosim.run_system(python), cosim.run_system(packaged)
    for name in ("string.bit.weight", "driller.hoist.velocity"):
        np.testing.assert_array_equal(a[name], b[name])
    assert b["driller.hoist.velocity"].max() > 0.0
    bad = write("bad",
                '[[controller]]\nname = "driller"\ntype = "AutoDriller"\nparameters = { sample_period = -1.0 }')
    with pytest.raises(ValueError, match=r"autodriller\.sample_period: must be in \(0, 3600\]"):
        cosim.load_system(bad)
