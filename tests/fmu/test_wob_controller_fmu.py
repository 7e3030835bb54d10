"""The WobController FMU (FMI 2.0 and 3.0 Co-Simulation): the WOB law of seed 002,
bit.weight_on_bit = wob.gain·|measured.bit_speed| + wob.floor, sampled every doStep or held on the grid
t0 + n·wob.period. Validity, its variable table, the law sample by sample, sample and hold, state,
errors, and in co-simulation against the DrillString FMU on the seed-002 case: the same closed loop as
the Python WOBLaw component, which removes the stick-slip."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

import drillstring.fmu as dfmu
from drillstring import _core, cosim
from drillstring.reduced_bitlaws import WOBLaw
from tests.helpers.fmu import (VERSIONS, Fmu, expect_error,
                               check_binary_exports_exactly_the_fmi_functions_and_needs_only_the_c_runtime)
from tests.helpers.physics import SALDIVAR_MONDIE, stick_slip_severity

MODEL = "WobController"
OUT = "bit.weight_on_bit"
IN = "measured.bit_speed"


@pytest.fixture(scope="module")
def fmu_model():
    """The FMU of the fmu_files and unpacked fixtures."""
    return MODEL


# --- the FMU as a file -------------------------------------------------------------------------------------
@pytest.mark.parametrize("version", VERSIONS)
def test_validate_fmu_finds_no_problem(fmu_files, version):
    assert validate_fmu(str(fmu_files[version])) == []


@pytest.mark.parametrize("version", VERSIONS)
def test_model_description_is_the_wob_table(unpacked, version):
    _, md = unpacked[version]
    table = _core.wob_variables()
    vars_ = [v for v in md.modelVariables if v.name != "time"]
    assert [v.name for v in vars_] == [t["name"] for t in table]
    assert [v.valueReference for v in vars_] == list(range(1, len(table) + 1))
    for v, t in zip(vars_, table):
        assert v.causality == t["causality"]
        assert v.unit == t["unit"]
        if t["causality"] != "output":
            assert float(v.start) == t["start"]
    by_name = {v.name: v for v in vars_}
    assert by_name[IN].causality == "input" and by_name[IN].unit == "rad/s"
    assert by_name[OUT].causality == "output" and by_name[OUT].unit == "N"
    assert by_name["wob.gain"].unit == "N.s/rad"
    assert by_name["wob.floor"].unit == "N"
    assert by_name["wob.period"].unit == "s"
    assert {n for n, v in by_name.items() if v.causality == "parameter"} == {"wob.gain", "wob.floor", "wob.period"}
    assert md.coSimulation.modelIdentifier == MODEL
    assert [o.variable.name for o in md.outputs] == [OUT]
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate


def test_token_is_shared_by_both_versions_and_differs_from_the_other_models(unpacked):
    assert unpacked[2][1].guid == unpacked[3][1].guid
    assert re.fullmatch(r"\{[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}\}", unpacked[2][1].guid)
    others = {read_model_description(str(dfmu.packaged_fmu(2, m))).guid for m in ("DrillString", "TopDriveController")}
    assert unpacked[2][1].guid not in others


@pytest.mark.parametrize("version", VERSIONS)
def test_binary_exports_exactly_the_fmi_functions_and_needs_only_the_c_runtime(unpacked, version):
    check_binary_exports_exactly_the_fmi_functions_and_needs_only_the_c_runtime(unpacked, version, MODEL)


def test_api_and_cli_export_the_wob_controller(tmp_path):
    from drillstring.cli import main
    assert (MODEL, 2) in dfmu.available() and (MODEL, 3) in dfmu.available()
    target = dfmu.export(tmp_path, fmi_version=2, model=MODEL)  # a directory: <dir>/WobController.fmu
    assert target == tmp_path / "WobController.fmu"
    assert target.read_bytes() == dfmu.packaged_fmu(2, MODEL).read_bytes()
    out = tmp_path / "w3.fmu"
    assert main(["fmu", "export", "--model", MODEL, "--fmi-version", "3", "--output", str(out)]) == 0
    assert read_model_description(str(out)).coSimulation.modelIdentifier == MODEL
    assert "WobController" in dfmu.model_description(3, MODEL)


def test_wob_start_values_of_a_python_law_are_checked():
    law = WOBLaw(gain=2000.0, floor=97347.0, period=0.05)
    assert dfmu.wob_start_values(law) == {"wob.gain": 2000.0, "wob.floor": 97347.0, "wob.period": 0.05}
    assert dfmu.wob_start_values(law, period=0.0)["wob.period"] == 0.0
    assert dfmu.wob_start_values(gain=3.0) == {"wob.gain": 3.0}
    with pytest.raises(ValueError, match=r"wob.gain: must be in \[0, 1000000000\], got -1"):
        dfmu.wob_start_values(gain=-1.0)
    with pytest.raises(ValueError, match=r"wob.floor: must be in \(0, 1000000000\]"):
        dfmu.wob_start_values(floor=0.0)


# --- the law -----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("version", VERSIONS)
def test_output_is_gain_times_abs_bit_speed_plus_floor_at_every_step(unpacked, version):
    rng = np.random.default_rng(version)
    gain, floor = 1500.0 + 1000.0 * rng.random(), 5e4 + 1e5 * rng.random()
    law = WOBLaw(gain, floor)
    f = Fmu(unpacked, version).enter({"wob.gain": gain, "wob.floor": floor})
    assert f.get(OUT) == 0.0  # nothing sampled in initialization mode
    f.fmu.exitInitializationMode()
    assert f.get(OUT) == 0.0  # nor before the first doStep
    speeds = np.concatenate([[0.0, -0.0, 10.0, -10.0, 1e-300], 8.0 * rng.normal(size=300)])
    h = 0.01
    for k, w in enumerate(speeds):
        f.set({IN: w})
        assert f.get(OUT) == (0.0 if k == 0 else law(speeds[k - 1]))  # no direct feedthrough
        f.step(h, t=k * h)
        assert f.get(OUT) == law(w) == gain * abs(w) + floor
        assert f.get(IN) == w
    assert f.get(OUT) >= floor
    f.terminate_and_free()


@pytest.mark.parametrize("version", VERSIONS)
def test_period_samples_and_holds_on_the_start_time_grid(unpacked, version):
    # t0 = 0.3, period 0.05, communication step 0.02 (not a divisor): the FMU samples at the first
    # communication point at or after each instant t0 + n·0.05, with the input set before that doStep.
    t0, period, h = 0.3, 0.05, 0.02
    law = WOBLaw(2000.0, 97347.0, period)
    f = Fmu(unpacked, version).init(dfmu.wob_start_values(law), start=t0)
    core = _core.WobLaw(dfmu.wob_start_values(law), t0)
    rng = np.random.default_rng(7)
    expected, n, changes = 0.0, 0, 0
    for k in range(200):
        t = t0 + k * h
        w = 6.0 + 4.0 * rng.normal()
        f.set({IN: w})
        f.step(h, t=t)
        if t0 + n * period <= t + 1e-12:  # an instant is due: sample w
            expected = law(w)
            changes += 1
            while t0 + n * period <= t + 1e-12:
                n += 1
        assert f.get(OUT) == expected == core.step(t, w)
    assert changes == core.samples == n == math.floor((199 * h) / period + 1e-9) + 1
    f.terminate_and_free()


@pytest.mark.parametrize("version", VERSIONS)
def test_period_of_three_steps_samples_every_third_step_without_drift(unpacked, version):
    # 3,000 doSteps of 10 ms with wob.period = 30 ms: sampled at steps 0, 3, 6, ... to the last one (the
    # instants are t0 + n·period, not an accumulated sum, so no sample is lost or doubled).
    f = Fmu(unpacked, version).init({"wob.gain": 1.0, "wob.floor": 1.0, "wob.period": 0.03})
    h, outs = 0.01, []
    for k in range(3000):
        f.set({IN: float(k)})
        f.step(h, t=k * h)
        outs.append(f.get(OUT))
    assert outs == [float(k - k % 3) + 1.0 for k in range(3000)]
    f.terminate_and_free()


@pytest.mark.parametrize("version", VERSIONS)
def test_variable_communication_steps_hold_between_instants(unpacked, version):
    f = Fmu(unpacked, version).init({"wob.gain": 10.0, "wob.floor": 100.0, "wob.period": 0.1})
    t, seen = 0.0, []
    for h, w in ((0.1, 1.0), (0.05, 2.0), (0.05, 3.0), (0.25, 4.0), (0.01, 5.0), (0.09, 6.0), (0.1, 7.0)):
        f.set({IN: w})
        f.step(h, t=t)
        seen.append(f.get(OUT))
        t += h
    # calls at t = 0, 0.1, 0.15, 0.2, 0.45, 0.46, 0.55; instants 0, 0.1, 0.2, then 0.3 and 0.4 both due at
    # 0.45 (one sample, with the input of that call), 0.5 at 0.55
    assert seen == [110.0, 120.0, 120.0, 140.0, 150.0, 150.0, 170.0]
    f.terminate_and_free()


# --- state -------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("version", VERSIONS)
def test_state_round_trip_direct_and_serialized(unpacked, version):
    params = {"wob.gain": 2000.0, "wob.floor": 97347.0, "wob.period": 0.07}
    f = Fmu(unpacked, version).init(params)
    speeds = np.random.default_rng(11).normal(size=200) * 5.0

    def run(inst, ks):
        out = []
        for k in ks:
            inst.set({IN: speeds[k]})
            inst.step(0.01, t=k * 0.01)
            out.append(inst.get(OUT))
        return out

    run(f, range(103))  # in the middle of a hold (instants every 7 steps)
    s = f.get_state()
    raw = f.serialize(s)
    held = f.get(OUT)
    ref = run(f, range(103, 200))
    assert len(set(ref)) > 5  # it keeps sampling
    f.set_state(s)
    assert f.get(OUT) == held
    assert run(f, range(103, 200)) == ref
    g = Fmu(unpacked, version).init({"wob.gain": 1.0, "wob.floor": 1.0})  # other parameters
    g.set_state(g.deserialize(raw))
    assert g.get(OUT) == held and g.get("wob.gain") == 2000.0 and g.get("wob.period") == 0.07
    assert run(g, range(103, 200)) == ref
    # (fmpy's FMI 2 logger proxy reports to the last instance made: ask g, whose log is the one filled)
    expect_error(g, g.deserialize, bytes(raw[:-3]), match="the serialized FMU state is truncated")
    expect_error(g, g.deserialize, bytes(raw) + b"\0", match="the serialized FMU state has trailing bytes")
    expect_error(g, g.deserialize, b"DSTDCST\0" + bytes(raw[8:]), match="not a serialized WobController FMU state")


@pytest.mark.parametrize("version", VERSIONS)
def test_ten_instances_alive_at_once_match_one_at_a_time(unpacked, version):
    def params(i):
        return {"wob.gain": 100.0 * i, "wob.floor": 1e4 + i, "wob.period": 0.01 * (i % 4)}

    def run(insts, steps=150):
        outs = [[] for _ in insts]
        for k in range(steps):
            for i, inst in enumerate(insts):
                inst.set({IN: math.sin(0.1 * k) * 5.0})
                inst.step(0.01, t=0.01 * k)
                outs[i].append(inst.get(OUT))
        return outs

    alone = []
    for i in range(10):
        inst = Fmu(unpacked, version).init(params(i))
        alone.append(run([inst])[0])
        inst.terminate_and_free()
    insts = [Fmu(unpacked, version).init(params(i)) for i in range(10)]
    assert run(insts) == alone
    for inst in insts:
        inst.terminate_and_free()
    assert len({tuple(o) for o in alone}) == 10


# --- errors ------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("version", VERSIONS)
def test_bad_values_give_error_with_a_logged_message_naming_the_parameter(unpacked, version):
    def fresh():
        return Fmu(unpacked, version)

    for name, value, message in (
            ("wob.gain", -1.0, "wob.gain: must be in [0, 1000000000], got -1"),
            ("wob.gain", math.nan, "wob.gain: must be finite, got nan"),
            ("wob.floor", 0.0, "wob.floor: must be in (0, 1000000000], got 0"),
            ("wob.floor", -97347.0, "wob.floor: must be in (0, 1000000000], got -97347"),
            ("wob.period", -0.01, "wob.period: must be in [0, 3600], got -0.01"),
            ("wob.period", math.inf, "wob.period: must be finite, got inf"),
            (IN, math.nan, "measured.bit_speed: must be finite")):
        f = fresh()
        expect_error(f, f.setr(), [f.vr(name)], [value], match=message)
        # after an Error only Get, Reset, SetFMUstate, Free: Reset brings it back to defaults
        f.fmu.reset()
        f.init({})
        f.set({IN: 2.0})
        f.step(0.01, t=0.0)
        assert f.get(OUT) == 5e4  # the defaults: gain 0, floor 50 kN
    # a parameter in Step Mode, an input NaN in Step Mode, setting the output, a wrong time, a bad step
    f = fresh().init({})
    expect_error(f, f.setr(), [f.vr("wob.gain")], [1.0], match="wob.gain is a fixed parameter")
    f = fresh().init({})
    expect_error(f, f.setr(), [f.vr(IN)], [math.inf], match="measured.bit_speed: must be finite, got inf")
    expect_error(f, f.fmu.doStep, currentCommunicationPoint=0.0, communicationStepSize=0.01,
                 match="not allowed in Error")
    f = fresh().init({})
    expect_error(f, f.setr(), [f.vr(OUT)], [1.0], match="bit.weight_on_bit is an output")
    f = fresh().init({})
    expect_error(f, f.fmu.doStep, currentCommunicationPoint=1.0, communicationStepSize=0.01,
                 match="does not match the FMU's time")
    f = fresh().init({})
    expect_error(f, f.fmu.doStep, currentCommunicationPoint=0.0, communicationStepSize=-0.01,
                 match="communicationStepSize must be finite and > 0")
    f = fresh().init({})
    expect_error(f, f.seti(), [f.vr("wob.gain")], [1], match="is not an " + ("Integer" if version == 2 else "Int32"))
    f = fresh()
    expect_error(f, f.setr(), [99], [1.0], match="unknown value reference 99")


@pytest.mark.parametrize("version", VERSIONS)
def test_wrong_token_refuses_instantiation(unpacked, version):
    with pytest.raises(Exception):
        Fmu(unpacked, version, token="{00000000-0000-0000-0000-000000000000}")


# --- co-simulation against the DrillString FMU: seed 002 -----------------------------------------------------
SEED002_WEIGHT = 97347.0  # the seed's Fig. 5 floor at Ω = 10 rad/s
SEED002_GAIN = 2000.0     # ours (the seed gives no K_w), as in tests/test_cosim_wob_law.py


def seed002_loop(wob, version, order, stop_time=100.0):
    """The seed-002 string (Saldivar–Mondié, topdrive.mode 2, 10 rad/s) with the WOB law fed by the bit
    speed and driving bit.weight_on_bit; ``wob`` is a WOBLaw (a Python component) or ("fmu", start values)."""
    s = cosim.System()
    s.add_fmu("string", dfmu.packaged_fmu(version), {**SALDIVAR_MONDIE, "solver.cell_length": 5.0})
    s.set_input("string.topdrive.speed_command", 10.0)
    if isinstance(wob, WOBLaw):
        s.add_controller("wob", wob, inputs=[IN], output=OUT)
    else:
        s.add_fmu("wob", dfmu.packaged_fmu(version, MODEL), wob[1])
    s.connect("string.bit.speed", f"wob.{IN}")
    s.connect(f"wob.{OUT}", "string.bit.weight_on_bit")
    return s.simulate(stop_time, 0.01, algorithm="gauss-seidel", order=list(order),
                      record=["string.bit.speed", "string.bit.torque", f"wob.{OUT}"])


@pytest.fixture(scope="module")
def python_loops():
    law = WOBLaw(gain=SEED002_GAIN, floor=SEED002_WEIGHT)
    return {order: seed002_loop(law, 3, order) for order in (("string", "wob"), ("wob", "string"))}


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("order", [("string", "wob"), ("wob", "string")])
def test_wob_fmu_removes_the_seed002_stick_slip_as_the_python_law_does(python_loops, version, order):
    law = WOBLaw(gain=SEED002_GAIN, floor=SEED002_WEIGHT)
    res = seed002_loop(("fmu", dfmu.wob_start_values(law)), version, order)
    ref = python_loops[order]
    for name in ("string.bit.speed", "string.bit.torque", f"wob.{OUT}"):
        assert np.array_equal(res[name], ref[name]), (name, np.max(np.abs(res[name] - ref[name])))
    t = np.asarray(res.time)
    w = np.asarray(res["string.bit.speed"])[t > 50.0]
    assert np.all(w > 0.0)
    assert stick_slip_severity(w) < 0.05
    weight = np.asarray(res[f"wob.{OUT}"])[t > 50.0]
    assert np.all(weight >= SEED002_WEIGHT) and np.ptp(weight) < 0.05 * SEED002_WEIGHT


@pytest.mark.parametrize("version", VERSIONS)
def test_wob_fmu_without_gain_keeps_the_seed002_stick_slip(version):
    # K_w = 0: the FMU holds the constant floor, and the string sticks and slips (the law's gain matters).
    res = seed002_loop(("fmu", {"wob.gain": 0.0, "wob.floor": SEED002_WEIGHT}), version, ("wob", "string"))
    t = np.asarray(res.time)
    w = np.asarray(res["string.bit.speed"])[t > 50.0]
    assert stick_slip_severity(w) > 1.0 and np.mean(w == 0.0) > 0.2
    assert np.all(np.asarray(res[f"wob.{OUT}"])[1:] == SEED002_WEIGHT)


def test_system_file_with_the_packaged_wob_controller_equals_the_api(tmp_path):
    # `drillstring cosim system.toml`: [[fmu]] model = "WobController" is the packaged FMU.
    law = WOBLaw(gain=SEED002_GAIN, floor=SEED002_WEIGHT)
    string = {**SALDIVAR_MONDIE, "solver.cell_length": 5.0}
    start = ", ".join(f'"{k}" = {v!r}' for k, v in string.items())
    (tmp_path / "wob.toml").write_text(f"""
[simulation]
stop_time = 10.0
step = 0.01
order = ["wob", "string"]
record = ["string.bit.speed", "string.bit.torque", "wob.bit.weight_on_bit"]
output = "out.csv"

[[fmu]]
name = "string"
model = "DrillString"
fmi_version = 3
start_values = {{ {start} }}

[[fmu]]
name = "wob"
model = "WobController"
fmi_version = 3
start_values = {{ "wob.gain" = {law.gain!r}, "wob.floor" = {law.floor!r} }}

[[connection]]
from = "string.bit.speed"
to = "wob.measured.bit_speed"

[[connection]]
from = "wob.bit.weight_on_bit"
to = "string.bit.weight_on_bit"

[inputs]
"string.topdrive.speed_command" = 10.0
""")
    res = cosim.run_system(tmp_path / "wob.toml")
    ref = seed002_loop(("fmu", dfmu.wob_start_values(law)), 3, ("wob", "string"), stop_time=10.0)
    for name in ("string.bit.speed", "string.bit.torque", f"wob.{OUT}"):
        assert np.array_equal(res[name], ref[name])
    assert np.all(res[f"wob.{OUT}"][1:] >= SEED002_WEIGHT)
    assert (tmp_path / "out.csv").is_file()
