"""The DrillString FMU (FMI 2.0 and 3.0 Co-Simulation), tested on the FMUs exported from the installed
package: validity, agreement with the Python API, time handling, state, strictness, many instances.

Instances are driven call by call through fmpy's low-level classes (FMU2Slave / FMU3Slave), with the
FMU's log captured; whole runs go through fmpy.simulate_fmu.
"""

from __future__ import annotations

import ctypes
import math
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

import drillstring
import drillstring.fmu as dfmu
from drillstring import _core
from tests.helpers.fmu import (OUTPUTS, VERSIONS, Fmu, expect_error,
                               check_binary_exports_exactly_the_fmi_functions_and_needs_only_the_c_runtime)

TABLE = _core.variable_table()

# A short string with side friction, so runs are fast but every part of the physics is active.
BASE = {"pipe.length": 1200.0, "bha.length": 150.0, "well.inclination": 0.5,
        "side_friction.transition_speed": 0.01}
MODES = {
    0: ({"topdrive.mode": 0}, {"topdrive.motor_torque": 9000.0}),
    1: ({"topdrive.mode": 1}, {"topdrive.speed_command": 4.0}),
    2: ({"topdrive.mode": 2, "topdrive.coupling_damping": 3.0e4}, {"topdrive.speed_command": 4.0}),
}
BITS = {
    0: ({"bit.model": 0}, {}),
    1: ({"bit.model": 1, "bit.inertia": 80.0}, {"bit.weight_on_bit": 4.0e4}),
}


def case(mode=1, bit=1, **extra):
    params = {**BASE, **MODES[mode][0], **BITS[bit][0]}
    inputs = {**MODES[mode][1], **BITS[bit][1]}
    params.update({k: v for k, v in extra.items()})
    return params, inputs


def close(a, b, rel=1e-11):
    """Equal to round-off, relative to the size of the signal."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = max(np.max(np.abs(b)) if b.size else 0.0, 1.0)
    return np.max(np.abs(a - b)) <= rel * scale


# --- the package and the description --------------------------------------------------------------
@pytest.mark.parametrize("version", VERSIONS)
def test_fmpy_validate_fmu_finds_no_problem(fmu_files, version):
    assert validate_fmu(str(fmu_files[version])) == []


@pytest.mark.parametrize("version", VERSIONS)
def test_model_description_is_the_variable_table(unpacked, version):
    _, md = unpacked[version]
    assert md.fmiVersion == ("2.0" if version == 2 else "3.0")
    assert md.coSimulation.modelIdentifier == "DrillString"
    assert md.modelExchange is None
    cs = md.coSimulation
    assert cs.canHandleVariableCommunicationStepSize and cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert not cs.needsExecutionTool and not cs.canBeInstantiatedOnlyOncePerProcess
    by_name = {v.name: v for v in md.modelVariables}
    for row in TABLE:
        v = by_name[row["name"]]
        assert v.valueReference == row["value_reference"]
        assert v.causality == row["causality"]
        assert (v.unit or "") == (row["unit"] if row["type"] == "Real" else "")
        if row["causality"] in ("parameter", "input"):
            assert float(v.start) == row["start"], row["name"]
    extra = set(by_name) - {r["name"] for r in TABLE}
    assert extra == ({"case.file"} if version == 2 else {"case.file", "time"})
    assert by_name["case.file"].type == "String" and by_name["case.file"].causality == "parameter"
    if version == 3:
        assert by_name["time"].valueReference == 0 and by_name["time"].causality == "independent"
    units = {u.name for u in md.unitDefinitions}
    assert {r["unit"] for r in TABLE if r["unit"]} <= units
    assert {u.variable.name for u in md.outputs} == set(OUTPUTS)
    assert all(u.dependencies == [] for u in md.outputs)  # declared: no direct feedthrough
    assert {u.variable.name for u in md.initialUnknowns} == set(OUTPUTS)


def test_both_versions_share_the_token_and_the_api_exports_both(unpacked, fmu_files, tmp_path):
    assert unpacked[2][1].guid == unpacked[3][1].guid
    assert set(dfmu.available()) == {("DrillString", 2), ("DrillString", 3), ("TopDriveController", 2),
                                     ("TopDriveController", 3), ("WobController", 2), ("WobController", 3),
                                     ("AutoDriller", 2), ("AutoDriller", 3)}
    assert "<fmiModelDescription" in dfmu.model_description(3)
    target = dfmu.export(tmp_path, fmi_version=3)  # a directory: <dir>/DrillString.fmu
    assert target == tmp_path / "DrillString.fmu"
    assert target.read_bytes() == Path(fmu_files[3]).read_bytes()
    with pytest.raises(FileExistsError):
        dfmu.export(target, fmi_version=2, overwrite=False)
    with pytest.raises(ValueError, match="fmi_version"):
        dfmu.export(tmp_path / "x.fmu", fmi_version=1)
    with pytest.raises(ValueError, match="unknown model"):
        dfmu.export(tmp_path / "x.fmu", model="NoSuchModel")


def test_cli_exports_an_fmu_that_validates(tmp_path):
    for version in VERSIONS:
        out = tmp_path / "sub" / f"DS{version}.fmu"
        proc = subprocess.run([sys.executable, "-m", "drillstring.cli", "fmu", "export", "--fmi-version",
                               str(version), "--output", str(out)], capture_output=True, text=True)
        assert proc.returncode == 0, proc.stderr
        assert "wrote" in proc.stdout and out.is_file()
        assert validate_fmu(str(out)) == []
        with zipfile.ZipFile(out) as z:
            names = set(z.namelist())
        platform = "linux64" if version == 2 else "x86_64-linux"
        assert {"modelDescription.xml", f"binaries/{platform}/DrillString.so"} <= names
    proc = subprocess.run([sys.executable, "-m", "drillstring.cli", "fmu", "export", "--fmi-version", "4",
                           "--output", str(tmp_path / "x.fmu")], capture_output=True, text=True)
    assert proc.returncode == 2 and "invalid choice" in proc.stderr


@pytest.mark.parametrize("version", VERSIONS)
def test_binary_exports_only_fmi_functions_and_needs_only_the_c_runtime(unpacked, version):
    check_binary_exports_exactly_the_fmi_functions_and_needs_only_the_c_runtime(unpacked, version, "DrillString")


# --- whole runs: fmpy.simulate_fmu and the Python API ---------------------------------------------
@pytest.mark.parametrize("version", VERSIONS)
def test_simulate_fmu_runs_with_the_default_experiment(fmu_files, version):
    res = simulate_fmu(str(fmu_files[version]), start_values={"topdrive.mode": 1, "topdrive.speed_command": 10.0},
                       stop_time=2.0, output=OUTPUTS)
    assert res["time"][-1] == pytest.approx(2.0)
    assert len(res) > 500
    for name in OUTPUTS:
        assert np.all(np.isfinite(res[name])), name
    assert res["topdrive.speed"][-1] == pytest.approx(10.0)


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("mode", sorted(MODES))
@pytest.mark.parametrize("bit", sorted(BITS))
def test_fmu_agrees_with_drillstring_simulate(fmu_files, version, mode, bit):
    params, inputs = case(mode, bit)
    t_end, interval = 3.0, 0.01  # the interval is not a multiple of the internal step
    res = simulate_fmu(str(fmu_files[version]), start_values={**params, **inputs}, stop_time=t_end,
                       output_interval=interval, output=OUTPUTS)
    ref = drillstring.simulate(params, t_end=t_end, output_interval=interval, inputs=inputs)
    assert np.allclose(res["time"], ref.time, rtol=0, atol=1e-12)
    assert np.max(np.abs(res["bit.speed"])) > 0.1  # the bit moves: the comparison means something
    for name in OUTPUTS:
        assert close(res[name], ref[name]), (name, np.max(np.abs(res[name] - ref[name])))


@pytest.mark.parametrize("version", VERSIONS)
def test_fmu_follows_changing_inputs_like_the_core_stepwise(unpacked, version):
    """Inputs set at each communication point hold over the internal steps that end in that step."""
    params, _ = case(1, 1)
    core = _core.Core(params)
    dt = core.dt
    h = 4 * dt  # communication points on the internal grid: the outputs are the core's, exactly
    inst = Fmu(unpacked, version).init(params, {"topdrive.speed_command": 0.0, "bit.weight_on_bit": 0.0})
    rng = np.random.default_rng(7)
    for k in range(300):
        u = {"topdrive.speed_command": float(rng.uniform(0, 8)), "bit.weight_on_bit": float(rng.uniform(0, 6e4))}
        inst.set(u)
        for name, value in u.items():
            core.set_input(name, value)
        inst.step(h, t=k * h)
        inst.time = (k + 1) * h
        core.advance_to((k + 1) * h)
        got = inst.outputs()
        want = [core.get(n) for n in OUTPUTS]
        assert got == want, k
    inst.free()


@pytest.mark.parametrize("version", VERSIONS)
def test_outputs_have_no_direct_feedthrough(unpacked, version):
    """As declared (Outputs dependencies=""): setting an input changes no output before the next doStep."""
    params, inputs = case(0, 1)
    inst = Fmu(unpacked, version).init(params, inputs)
    inst.run(33, 0.007)  # between internal steps: the outputs are interpolated
    before = inst.outputs()
    inst.set({"topdrive.motor_torque": 20000.0, "bit.weight_on_bit": 0.0})
    assert inst.outputs() == before
    inst.step(0.007)
    assert inst.outputs() != before
    inst.free()


def bits(values):
    return np.asarray(values, dtype=np.float64).view(np.uint64)


@pytest.mark.parametrize("version", VERSIONS)
def test_any_outputs_read_in_any_order_are_those_of_reading_all(unpacked, version):
    """The FMU computes the outputs that sum over the string only once asked for: reading a few outputs, a
    sum for the first time, or all of them in another order gives the same bits as reading every output at
    every point, also after an input change in a step shorter than dt (step n's outputs keep the inputs it
    was stepped with) and across get/set state."""
    params, inputs = case(0, 1)  # motor torque: the top's side friction and the energy depend on the input
    h = 0.001  # shorter than dt: most doSteps take no internal step
    dt = _core.Core(params).dt
    every = Fmu(unpacked, version).init(params, inputs)
    some = Fmu(unpacked, version).init(params, inputs)
    names = every.output_names
    summed = ["side_friction.torque", "string.stuck_fraction", "string.energy", "axial.energy"]
    ends = [n for n in names if n not in summed]
    rng = np.random.default_rng(3)
    saved = None
    first_reads = []  # where each sum is read for the first time
    for k in range(900):
        changed = k % 3 == 1
        if changed:
            u = {"topdrive.motor_torque": 9000.0 + 3000.0 * math.sin(0.05 * k)}
            every.set(u)
            some.set(u)
        internal_step = math.floor((k + 1) * h / dt + 1e-9) > math.floor(k * h / dt + 1e-9)
        every.step(h, t=k * h)
        some.step(h, t=k * h)
        want = dict(zip(names, every.outputs()))
        if k >= 300 and len(first_reads) < len(summed):
            # A sum read for the first time right after a step that changed the input without an internal
            # step, the step's other outputs having been read before the change.
            pick = [summed[len(first_reads)]] if changed and not internal_step else [ends[k % len(ends)]]
            if pick[0] in summed:
                first_reads.append(k)
        elif k < 300:
            pick = list(rng.choice(ends, size=int(rng.integers(1, 4)), replace=False))
        else:
            pick = list(rng.permutation(names)[: int(rng.integers(1, len(names) + 1))])
        got = some.get_many(pick)
        assert np.array_equal(bits(got), bits([want[n] for n in pick])), (k, pick)
        if k == 500:
            saved = (every.get_state(), some.get_state())
        if k == 700:
            every.set_state(saved[0])
            some.set_state(saved[1])
            assert np.array_equal(bits(some.get_many(names[::-1])), bits(every.outputs()[::-1]))
            every.time = some.time = 501 * h
            for j in range(501, 701):
                every.step(h, t=j * h)
                some.step(h, t=j * h)
            assert np.array_equal(bits(some.outputs()), bits(every.outputs()))
    assert len(first_reads) == len(summed) and first_reads[-1] < 500, first_reads
    for s in saved:
        every.free_state(s)
    every.free(), some.free()


# --- time -----------------------------------------------------------------------------------------
@pytest.mark.parametrize("version", VERSIONS)
def test_communication_steps_of_1_7_and_100_ms_agree_at_common_times(unpacked, version):
    params, inputs = case(1, 1)
    common = [0.7, 1.4, 2.1]
    results = {}
    for h in (0.001, 0.007, 0.1):
        inst = Fmu(unpacked, version).init(params, inputs)
        rows = {}
        n = int(round(common[-1] / h))
        for k in range(n):
            t = k * h
            if abs(t - 1.4) < 1e-9:  # an input change at a common time
                inst.set({"topdrive.speed_command": 6.0})
            inst.step(h, t=t)
            inst.time = (k + 1) * h
            for tc in common:
                if abs((k + 1) * h - tc) < 1e-9:
                    rows[tc] = np.array(inst.outputs())
        inst.free()
        results[h] = rows
    for tc in common:
        ref = results[0.1][tc]
        for h in (0.001, 0.007):
            assert close(results[h][tc], ref, rel=1e-9), (h, tc, results[h][tc] - ref)
    # ... and agree with the Python API at those times.
    core = _core.Core(params)
    for name, value in inputs.items():
        core.set_input(name, value)
    ref = core.run(1.4, 0.7, inputs=inputs)
    for j, tc in enumerate(common[:2]):
        assert close(results[0.007][tc], [ref[n][j + 1] for n in OUTPUTS], rel=1e-9)


@pytest.mark.parametrize("version", VERSIONS)
def test_many_small_steps_do_not_drift(unpacked, version):
    """10,000 steps of 0.3 ms (not a multiple of dt) end where one step of 3 s ends."""
    params, inputs = case(1, 0)
    a = Fmu(unpacked, version).init(params, inputs)
    b = Fmu(unpacked, version).init(params, inputs)
    for k in range(10000):
        a.step(3e-4, t=k * 3e-4)
    b.step(3.0, t=0.0)
    assert close(a.outputs(), b.outputs(), rel=1e-9)
    if version == 3:
        assert a.fmu.getFloat64([0])[0] == pytest.approx(3.0, abs=1e-12)
    a.free(), b.free()


@pytest.mark.parametrize("version", VERSIONS)
def test_outputs_in_initialization_mode_and_after_terminate(unpacked, version):
    params, inputs = case(1, 0, **{"initial.speed": 2.5})
    inst = Fmu(unpacked, version)
    inst.set(params)
    inst.enter()
    inst.set(inputs)
    at_init = inst.get_many(["topdrive.speed", "bit.speed", "topdrive.torque"])  # InitialUnknowns
    assert at_init == [2.5, 2.5, 0.0]
    inst.fmu.exitInitializationMode()
    assert inst.get_many(["topdrive.speed", "bit.speed", "topdrive.torque"]) == at_init
    inst.run(10, 0.01)
    last = inst.outputs()
    inst.fmu.terminate()
    assert inst.outputs() == last  # the final values stay readable
    expect_error(inst, inst.fmu.doStep, inst.time, 0.01, match="not allowed in Terminated")
    inst.free()


# --- state ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("version", VERSIONS)
def test_state_round_trip_direct_serialized_and_into_a_second_instance(unpacked, version):
    params, inputs = case(1, 1)
    h, n1, n2 = 0.007, 71, 60  # t1 = 0.497 lies between internal steps
    inst = Fmu(unpacked, version).init(params, inputs)
    inst.run(n1, h)
    at_t1 = inst.outputs()
    state = inst.get_state()
    a = inst.run(n2, h, start_index=n1)

    inst.set_state(state)
    assert inst.outputs() == at_t1
    b = inst.run(n2, h, start_index=n1)
    assert np.array_equal(a, b)

    blob = inst.serialize(state)
    assert isinstance(blob, bytes) and len(blob) > 100
    restored = inst.deserialize(blob)
    inst.set_state(restored)
    assert inst.outputs() == at_t1
    c = inst.run(n2, h, start_index=n1)
    assert np.array_equal(a, c)

    # A second instance, built with other parameters and already stepping: the state carries everything.
    other = Fmu(unpacked, version, name="other").init({"pipe.length": 3000.0, "topdrive.mode": 2}, {})
    other.step(0.05)
    s2 = other.deserialize(blob)
    other.set_state(s2)
    assert other.outputs() == at_t1
    d = other.run(n2, h, start_index=n1)
    assert np.array_equal(a, d)
    assert other.get("pipe.length") == params["pipe.length"]

    for s in (state, restored):
        inst.free_state(s)
    other.free_state(s2)
    inst.free(), other.free()


@pytest.mark.parametrize("version", VERSIONS)
def test_state_taken_before_an_input_change_replays_it(unpacked, version):
    params, inputs = case(0, 1)
    inst = Fmu(unpacked, version).init(params, inputs)
    inst.run(40, 0.01)
    s = inst.get_state()
    inst.set({"topdrive.motor_torque": 12000.0})
    a = inst.run(50, 0.01, start_index=40)
    inst.set_state(s)
    assert inst.get("topdrive.motor_torque") == 9000.0  # inputs are part of the state
    inst.set({"topdrive.motor_torque": 12000.0})
    b = inst.run(50, 0.01, start_index=40)
    assert np.array_equal(a, b)
    inst.free_state(s)
    inst.free()


# --- strictness -----------------------------------------------------------------------------------
def _instantiate_fails(unpacked, version, token):
    with pytest.raises(Exception, match="instantiate"):
        Fmu(unpacked, version, token=token)


@pytest.mark.parametrize("version", VERSIONS)
def test_bad_input_gives_error_and_a_message_and_the_process_carries_on(unpacked, version, tmp_path):
    params, inputs = case(1, 1)
    set_real = "setReal" if version == 2 else "setFloat64"

    # A wrong GUID / instantiation token: no instance.
    _instantiate_fails(unpacked, version, "{00000000-0000-0000-0000-000000000000}")

    inst = Fmu(unpacked, version)
    vr = {n: v.valueReference for n, v in inst.vars.items()}

    def fresh():
        inst.reset()
        return inst

    # Calls in the wrong state.
    expect_error(inst, inst.fmu.doStep, 0.0, 0.01, match="not allowed in Instantiated")
    fresh()
    expect_error(inst, inst.fmu.exitInitializationMode, match="not allowed in Instantiated")
    fresh()
    if version == 2:
        expect_error(inst, inst.fmu.getReal, [vr["bit.speed"]], match="not allowed in Instantiated")
        fresh()
    else:
        expect_error(inst, inst.fmu.getFloat64, [vr["bit.speed"]], match="outputs are computed from initialization")
        fresh()
    # Invalid parameter values at the set: named, with the range.
    expect_error(inst, getattr(inst.fmu, set_real), [vr["pipe.length"]], [-5.0], match="pipe.length")
    fresh()
    expect_error(inst, getattr(inst.fmu, set_real), [vr["material.density"]], [math.nan], match="material.density")
    fresh()
    expect_error(inst, inst.set, {"topdrive.mode": 7}, match="topdrive.mode")
    fresh()
    # ... and at initialisation, when only the combination is wrong.
    inst.set({"pipe.inner_diameter": 0.2})
    inst.enter()
    expect_error(inst, inst.fmu.exitInitializationMode, match="pipe.inner_diameter")
    fresh()
    # Unknown value references, wrong types, outputs.
    expect_error(inst, getattr(inst.fmu, set_real), [777], [1.0], match="unknown value reference 777")
    fresh()
    expect_error(inst, getattr(inst.fmu, set_real), [vr["topdrive.mode"]], [1.0], match="topdrive.mode")
    fresh()
    expect_error(inst, getattr(inst.fmu, set_real), [vr["bit.speed"]], [1.0], match="bit.speed is an output")
    fresh()
    # A case file that is missing or malformed.
    inst.set({"case.file": str(tmp_path / "missing.toml")})
    inst.enter()
    expect_error(inst, inst.fmu.exitInitializationMode, match="case.file")
    fresh()
    bad = tmp_path / "bad.toml"
    bad.write_text('[[sections]]\nname = "pipe"\nlength = 1000.0\nouter_diameter = 0.127\n'
                   'inner_diameter = 0.1\nlength = 5.0\n')
    inst.set({"case.file": str(bad)})
    inst.enter()
    expect_error(inst, inst.fmu.exitInitializationMode, match="line 6: duplicate key 'length'")
    fresh()

    # In Step Mode: NaN/inf inputs, negative weight on bit, parameters, time, steps.
    def stepping(stop=None):
        fresh()
        inst.init(params, inputs, stop=stop)
        inst.step(0.01)
        return inst

    stepping()
    expect_error(inst, getattr(inst.fmu, set_real), [vr["topdrive.speed_command"]], [math.nan],
                 match="topdrive.speed_command")
    stepping()
    expect_error(inst, getattr(inst.fmu, set_real), [vr["topdrive.motor_torque"]], [math.inf],
                 match="topdrive.motor_torque")
    stepping()
    expect_error(inst, getattr(inst.fmu, set_real), [vr["bit.weight_on_bit"]], [-1.0], match="bit.weight_on_bit")
    stepping()
    expect_error(inst, getattr(inst.fmu, set_real), [vr["pipe.length"]], [900.0], match="fixed parameter")
    stepping()
    expect_error(inst, inst.fmu.doStep, 0.5, 0.01, match="does not match the FMU's time")
    stepping()
    expect_error(inst, inst.fmu.doStep, inst.time, 0.0, match="communicationStepSize")
    stepping()
    expect_error(inst, inst.fmu.doStep, inst.time, -0.01, match="communicationStepSize")
    stepping()
    expect_error(inst, inst.fmu.doStep, inst.time, math.nan, match="communicationStepSize")
    stepping(stop=0.05)
    inst.step(0.04)  # exactly to the stop time
    expect_error(inst, inst.fmu.doStep, inst.time, 0.01, match="passes the stop time")
    # After an error the instance refuses to go on until reset (or a restored state) ...
    expect_error(inst, inst.fmu.doStep, inst.time, 0.01, match="not allowed in Error")
    # ... a garbage state is refused ...
    expect_error(inst, inst.deserialize, b"not a state", match="bad magic")
    # ... and after reset everything works again, in the same process.
    stepping()
    inst.run(20, 0.01, start_index=1, t0=0.0)
    assert all(np.isfinite(inst.outputs()))
    inst.free()


def test_fmi3_unsupported_functions_log_why(unpacked):
    inst = Fmu(unpacked, 3).init(*case(1, 0))
    f = inst.fmu
    expect_error(inst, f.enterEventMode, match="hasEventMode is false")
    inst.reset()
    inst.init(*case(1, 0))
    expect_error(inst, f.enterConfigurationMode, match="no structural parameters")
    inst.reset()
    expect_error(inst, f.getBoolean, [15], match="(topdrive.mode) is not a variable of type Boolean")
    inst.reset()
    expect_error(inst, f.getInt64, [15], match="is not a variable of type Int64")
    inst.reset()
    inst.init(*case(1, 0))
    expect_error(inst, f.getOutputDerivatives, [4], [1], match="maxOutputDerivativeOrder is 0")
    inst.reset()
    # Functions fmpy does not wrap, called directly.
    lib = ctypes.CDLL(str(Path(unpacked[3][0]) / "binaries" / "x86_64-linux" / "DrillString.so"))
    for name in ("fmi3EnterEventMode", "fmi3EvaluateDiscreteStates", "fmi3EnterContinuousTimeMode",
                 "fmi3ExitConfigurationMode", "fmi3EnterStepMode"):
        fn = getattr(lib, name)
        fn.restype, fn.argtypes = ctypes.c_int, [ctypes.c_void_p]
        before = len(inst.errors())
        assert fn(ctypes.c_void_p(inst.fmu.component)) == 3, name
        assert any("not supported" in m for m in inst.errors()[before:]), name
        inst.reset()
    # Model Exchange / Scheduled Execution instantiation: NULL, with the reason logged.
    messages = []

    @ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p)
    def log(env, status, category, message):
        messages.append(message.decode())

    lib.fmi3InstantiateModelExchange.restype = ctypes.c_void_p
    lib.fmi3InstantiateModelExchange.argtypes = [ctypes.c_char_p] * 3 + [ctypes.c_bool] * 2 + [ctypes.c_void_p,
                                                                                                 type(log)]
    assert not lib.fmi3InstantiateModelExchange(b"me", inst.md.guid.encode(), None, False, False, None, log)
    assert any("Co-Simulation only" in m for m in messages)
    inst.free()


@pytest.mark.parametrize("version", VERSIONS)
def test_logging_categories_follow_set_debug_logging(unpacked, version):
    params, inputs = case(1, 0)
    quiet = Fmu(unpacked, version, logging_on=False).init(params, inputs)
    assert not [m for s, c, m in quiet.logs if c == "logEvents"]
    expect_error(quiet, quiet.fmu.doStep, 5.0, 0.01, match="does not match")  # errors are logged anyway
    quiet.free()

    loud = Fmu(unpacked, version, logging_on=True).init(params, inputs)
    events = [m for s, c, m in loud.logs if c == "logEvents"]
    assert any("initialised" in m and "dt =" in m for m in events), events
    calls = [m for s, c, m in loud.logs if c == "logCalls"]
    assert any("ExitInitializationMode" in m for m in calls)
    loud.fmu.setDebugLogging(False, ["logCalls"])
    n = len(loud.logs)
    loud.step(0.01)
    assert len(loud.logs) == n
    loud.fmu.setDebugLogging(False, ["logStatusError"])
    with pytest.raises(FMICallException):
        loud.fmu.doStep(9.0, 0.01)
    assert len(loud.logs) == n  # switched off: not logged
    loud.fmu.reset()
    loud.fmu.setDebugLogging(True, ["logNoSuchThing"])  # Warning (fmpy raises from Error on), with the reason
    assert any(c == "logStatusWarning" and "logNoSuchThing" in m for s, c, m in loud.logs[n:])
    loud.free()


# --- the case file --------------------------------------------------------------------------------
THREE_SECTIONS = """\
# A case file as drillstring simulate reads it; the FMU takes the geometry only.
[case]
name = "three sections"
t_end = 3.0
analysis_window = [1.0, 3.0]

[parameters]
"topdrive.mode" = 1

[inputs]
"topdrive.speed_command" = { times = [0.0, 1.0], values = [0.0, 4.0] }

[[sections]]
name = "drill pipe"
length = 900.0
outer_diameter = 0.127
inner_diameter = 0.10861

[[sections]]
name = 'heavy-weight'
length = 1_50.0              # underscores are TOML
outer_diameter = 0.127
inner_diameter = 0.0762
density = 7.85e3

[[sections]]
name = "collars"
length = 120
outer_diameter = 0.1715
inner_diameter = 0.0714
shear_modulus = 79.3e9

[side_friction_profile]
depth = [0.0, 600.0, 1170.0]
static = [2.0, 4.0, 12.0]
dynamic = [1.5, 3.0, 10.0]
"""

SECTIONS = [
    {"name": "drill pipe", "length": 900.0, "outer_diameter": 0.127, "inner_diameter": 0.10861},
    {"name": "heavy-weight", "length": 150.0, "outer_diameter": 0.127, "inner_diameter": 0.0762, "density": 7850.0},
    {"name": "collars", "length": 120.0, "outer_diameter": 0.1715, "inner_diameter": 0.0714, "shear_modulus": 79.3e9},
]
PROFILE = {"depth": [0.0, 600.0, 1170.0], "static": [2.0, 4.0, 12.0], "dynamic": [1.5, 3.0, 10.0]}


def _with_resource(fmu: Path, target: Path, name: str, text: str) -> Path:
    with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            dst.writestr(item, src.read(item.filename))
        dst.writestr(f"resources/{name}", text)
    return target


@pytest.mark.parametrize("version", VERSIONS)
def test_case_file_sections_override_the_geometry(fmu_files, version, tmp_path):
    params = {"topdrive.mode": 1, "bit.model": 1, "bit.inertia": 50.0, "well.inclination": 0.4}
    inputs = {"topdrive.speed_command": 4.0, "bit.weight_on_bit": 3e4}
    ref = _core.Core(params, SECTIONS, PROFILE).run(2.0, 0.01, inputs=inputs)
    assert _core.Core(params, SECTIONS).grid()["segments"] != _core.Core(params).grid()["segments"]

    case_file = tmp_path / "three.toml"
    case_file.write_text(THREE_SECTIONS)
    absolute = simulate_fmu(str(fmu_files[version]), start_values={**params, **inputs, "case.file": str(case_file)},
                            stop_time=2.0, output_interval=0.01, output=OUTPUTS)
    packed = _with_resource(fmu_files[version], tmp_path / "with_case.fmu", "cases/three.toml", THREE_SECTIONS)
    relative = simulate_fmu(str(packed), start_values={**params, **inputs, "case.file": "cases/three.toml"},
                            stop_time=2.0, output_interval=0.01, output=OUTPUTS)
    for res in (absolute, relative):
        for name in OUTPUTS:
            assert close(res[name], ref[name]), name
    assert np.max(np.abs(ref["bit.speed"])) > 0.1


GOOD_TOML = [
    # CRLF, a byte order mark, comments everywhere, quoted and dotted keys, literal and multi-line strings,
    # hex integers, nested arrays and inline tables in the tables the FMU ignores.
    "\ufeff# comment\r\n[case]\r\nname = 'x' # trailing\r\ndescription = \"\"\"\r\nline one\r\nline two\"\"\"\r\n"
    "[[sections]]\r\nname = \"a\\u00e9\"\r\nlength = 1000.0\r\nouter_diameter = 0.127\r\ninner_diameter = 0.1\r\n",
    "[parameters]\n\"topdrive.mode\" = 1\nsome.dotted.key = 0x1F\nflags = [[1, 2], [\"a\", 'b'],]\n"
    "[inputs]\n\"bit.weight_on_bit\" = { times = [0.0, 1.0], values = [0, 1e4] }\n"
    "[[sections]]\nlength = 1_000\nouter_diameter = 1.27e-1\ninner_diameter = +0.1\n",
    "[[ sections ]]\n  name = '''pipe'''\n  length=1000.0\n  outer_diameter=0.127\n  inner_diameter=0.1\n"
    "  density = 7850\n[[sections]] # second\nlength = 200.0\nouter_diameter = 0.1715\ninner_diameter = 0.0714\n",
]

BAD_TOML = [
    ("[[sections]]\nlength 1000.0\n", "line 2: expected '=' after the key 'length'"),
    ("[case]\nname = \"unterminated\n", "line 2: unterminated string"),
    ("[case]\nwhen = 1979-05-27\n", "line 2: dates and times are not supported"),
    ("[side_friction_profile]\ndepth=[0.0]\nstatic=[1.0]\ndynamic=[1.0]\n[side_friction_profile]\n",
     "line 5: [side_friction_profile]: table defined twice"),
    ("[[sections]]\nname = \"p\"\nouter_diameter = 0.127\ninner_diameter = 0.1\n", "sections[0]: missing 'length'"),
    ("[[sections]]\nlength = 1.0\nouter_diameter = 0.127\ninner_diameter = 0.1\ncolour = 'red'\n",
     "line 5: sections[0]: unknown key 'colour'"),
    ("[[sections]]\nname = 3\nlength = 1.0\nouter_diameter = 0.127\ninner_diameter = 0.1\n",
     "sections[0].name: must be a string"),
    ("[[sections]]\nlength = '1000'\nouter_diameter = 0.127\ninner_diameter = 0.1\n",
     "line 2: sections[0].length: '1000' has no unit (write a plain number for SI, m, or a number with a unit)"),
    ("[case]\nt_end = 3.0 4.0\n", "line 2: expected the end of the line"),
    ("[case]\nt_end = 0900\n", "leading zeros"),
    ("[inputs]\nx = { times = [0.0],\n values = [1.0] }\n", "an inline table must be on one line"),
    ("sections = [{ length = 1.0, outer_diameter = 0.1, inner_diameter = 0.0 }]\n",
     "write each section as an [[sections]] table"),
    ("[[sections]]\nlength = 1000.0\nouter_diameter = 0.127\ninner_diameter = 0.2\n",
     "sections[0].inner_diameter"),  # parsed fine; the core names the bad value
    ("[[sections]]\nlength = nan\nouter_diameter = 0.127\ninner_diameter = 0.1\n", "sections[0].length"),
]


def _init_with_case(unpacked, tmp_path, text, name="case.toml"):
    path = tmp_path / name
    path.write_bytes(text.encode("utf-8"))
    inst = Fmu(unpacked, 3)
    inst.set({"topdrive.mode": 1, "case.file": str(path)})
    inst.enter()
    inst.set({"topdrive.speed_command": 3.0})
    try:
        inst.fmu.exitInitializationMode()
        return inst, None
    except FMICallException:
        return inst, inst.errors()


@pytest.mark.parametrize("index", range(len(GOOD_TOML)))
def test_case_file_reader_reads_what_tomllib_reads(unpacked, tmp_path, index):
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # the package's own dependency on older Pythons (pyproject.toml)
        import tomli as tomllib
    text = GOOD_TOML[index]
    inst, errors = _init_with_case(unpacked, tmp_path, text)
    assert errors is None, errors
    doc = tomllib.loads(text.lstrip("\ufeff"))
    core = _core.Core({"topdrive.mode": 1}, doc["sections"])
    ref = core.run(0.5, 0.05, inputs={"topdrive.speed_command": 3.0})
    rows = inst.run(10, 0.05)
    for j, name in enumerate(OUTPUTS):
        assert close(rows[:, j], ref[name][1:]), name
    inst.free()


@pytest.mark.parametrize("text,message", BAD_TOML)
def test_case_file_reader_rejects_with_the_line_and_the_reason(unpacked, tmp_path, text, message):
    inst, errors = _init_with_case(unpacked, tmp_path, text)
    assert errors is not None, "accepted a bad case file"
    assert any("case.file" in m and message in m for m in errors), errors
    inst.free()


EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.toml"))


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_fmu_reads_every_example_case_as_the_python_package_does(fmu_files, path):
    """The FMU's reader accepts the real case files; with the case's parameters and its inputs held at
    their final values, FMU (geometry and well from case.file) and core (from drillstring.load_case) agree."""
    case_ = drillstring.load_case(path)
    inputs = {k: (v["values"][-1] if isinstance(v, dict) else v) for k, v in case_.inputs.items()}
    sections = [s.to_dict() for s in case_.sections] if case_.sections else None
    well = drillstring.well.core_well(case_.well)  # the [well] table (survey, intervals) in the core's units
    ref = _core.Core(case_.parameters, sections, case_.side_friction_profile, well=well).run(1.0, 0.01, inputs=inputs)
    res = simulate_fmu(str(fmu_files[3]), start_values={**case_.parameters, **inputs, "case.file": str(path)},
                       stop_time=1.0, output_interval=0.01, output=OUTPUTS)
    for name in OUTPUTS:
        assert close(res[name], ref[name]), name


def test_relative_case_file_without_resources_is_an_error_naming_it(unpacked, tmp_path):
    """FMI 3 allows a NULL resourcePath; then a relative case.file cannot be found."""
    unzipdir, md = unpacked[3]
    lib = ctypes.CDLL(str(Path(unzipdir) / "binaries" / "x86_64-linux" / "DrillString.so"))
    messages = []

    @ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p)
    def log(env, status, category, message):
        messages.append(message.decode())

    lib.fmi3InstantiateCoSimulation.restype = ctypes.c_void_p
    lib.fmi3InstantiateCoSimulation.argtypes = [ctypes.c_char_p] * 3 + [ctypes.c_bool] * 4 + [
        ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p, type(log), ctypes.c_void_p]
    inst = lib.fmi3InstantiateCoSimulation(b"nores", md.guid.encode(), None, False, False, False, False, None, 0,
                                           None, log, None)
    assert inst
    vr = (ctypes.c_uint32 * 1)(1000)
    value = (ctypes.c_char_p * 1)(b"cases/three.toml")
    lib.fmi3SetString.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p, ctypes.c_size_t]
    assert lib.fmi3SetString(inst, vr, 1, value, 1) == 0
    lib.fmi3EnterInitializationMode.argtypes = [ctypes.c_void_p, ctypes.c_bool, ctypes.c_double, ctypes.c_double,
                                                ctypes.c_bool, ctypes.c_double]
    assert lib.fmi3EnterInitializationMode(inst, False, 0.0, 0.0, False, 0.0) == 0
    lib.fmi3ExitInitializationMode.argtypes = [ctypes.c_void_p]
    assert lib.fmi3ExitInitializationMode(inst) == 3
    assert any("case.file" in m and "resources location" in m for m in messages), messages
    lib.fmi3FreeInstance.argtypes = [ctypes.c_void_p]
    lib.fmi3FreeInstance(inst)


# --- many instances -------------------------------------------------------------------------------
@pytest.mark.parametrize("version", VERSIONS)
def test_fifty_instances_alive_at_once_match_one_at_a_time(unpacked, version):
    def setup(i):
        params, inputs = case(1 + i % 2, i % 2, **{"pipe.length": 700.0 + 23.0 * i})
        inputs = {k: v * (1.0 + 0.01 * i) for k, v in inputs.items()}
        return params, inputs

    h, n = 0.013, 60
    alone = []
    for i in range(50):
        inst = Fmu(unpacked, version, name=f"alone{i}").init(*setup(i))
        alone.append(inst.run(n, h))
        inst.free()
    together = [Fmu(unpacked, version, name=f"ds{i}").init(*setup(i)) for i in range(50)]
    rows = [[] for _ in range(50)]
    for k in range(n):
        for i, inst in enumerate(together):  # interleaved: any shared state would show
            inst.step(h, t=k * h)
            rows[i].append(inst.outputs())
    for i, inst in enumerate(together):
        assert np.array_equal(np.array(rows[i]), alone[i]), i
        inst.free()
    assert len({a[-1][OUTPUTS.index("topdrive.torque")] for a in alone}) == 50  # really 50 different cases


@pytest.mark.parametrize("version", VERSIONS)
def test_a_case_file_header_of_50000_dotted_parts_is_refused_at_once(unpacked, version, tmp_path):
    """The case-file reader was quadratic in the parts of a table header (25 s in exitInitializationMode for
    50,000 parts); a header or dotted key has at most 64 parts, each step of its path costs its own part."""
    import time

    deep = tmp_path / "deep.toml"
    deep.write_text("[" + ".".join(f"p{i}" for i in range(50_000)) + "]\nx = 1\n")
    ok = tmp_path / "ok.toml"
    ok.write_text("[" + ".".join(f"p{i}" for i in range(60)) + "]\nx = 1\n")
    inst = Fmu(unpacked, version)
    inst.set({**case(1, 0)[0], "case.file": str(deep)})
    inst.enter()
    t0 = time.perf_counter()
    expect_error(inst, inst.fmu.exitInitializationMode, match="more than 64 parts")
    assert time.perf_counter() - t0 < 2.0
    inst.reset()
    inst.set({**case(1, 0)[0], "case.file": str(ok)})  # deep but allowed: read, its table ignored
    inst.enter()
    inst.fmu.exitInitializationMode()
    inst.free()
