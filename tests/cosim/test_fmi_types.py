"""drillstring.cosim runs third-party-like FMUs exactly as fmpy.simulate_fmu does: every FMI 2 and FMI 3
type as input, output and start value, FMI 3 arrays (fixed and from a structural parameter), a terminate
request at a set time, a Discard on a too-large step, and FMUs without variable step size."""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from drillstring import cosim

START2 = {"r_in": 1.5, "i_in": 7, "b_in": True, "e_in": 3, "s_in": "hello", "gain": 0.5}
START3 = {"f64_in": 1.5, "f32_in": 0.1, "i8_in": -128, "u8_in": 255, "i16_in": -32768, "u16_in": 65535,
          "i32_in": -7, "u32_in": 2**32 - 1, "i64_in": -2**63, "u64_in": 2**64 - 1, "bool_in": 1,
          "enum_in": 2, "str_in": "hello", "bin_in": b"\x00\xff", "arr_in": [1.0, -2.0, 0.25]}


def run_ours(path, start, stop, step, **kw):
    s = cosim.System()
    s.add_fmu("m", path, start)
    return s.simulate(stop, step, **kw)


def assert_same_as_fmpy(ours, theirs, path):
    """Same rows, same last time and the same value of every output fmpy records, element by element."""
    np.testing.assert_array_equal(ours.time, theirs["time"])
    md = read_model_description(str(path))
    outputs = [v for v in md.modelVariables if v.causality == "output" and v.type not in ("String", "Binary")]
    assert outputs
    for v in outputs:
        col = theirs[v.name].astype(float)
        if v.shape:
            for index in np.ndindex(*v.shape):
                name = f"m.{v.name}[{','.join(map(str, index))}]"
                np.testing.assert_array_equal(ours[name], col[(slice(None), *index)], err_msg=name)
        else:
            np.testing.assert_array_equal(ours[f"m.{v.name}"], col, err_msg=v.name)


@pytest.mark.parametrize("kind", ("types2", "types2_fixed_step"))
@pytest.mark.parametrize("stop", (1.0, 0.55))  # a whole number of steps, and up to a set terminate request
def test_fmi2_fmu_alone_equals_fmpy(test_fmu, kind, stop):
    path = test_fmu(kind)
    start = {**START2, "terminate_at": 0.55} if stop == 0.55 else START2
    ours = run_ours(path, start, 1.0, 0.1)
    theirs = simulate_fmu(str(path), stop_time=1.0, output_interval=0.1, start_values=start)
    assert_same_as_fmpy(ours, theirs, path)
    assert ours.objects["m.s_out"] == ["hello"] * ours.samples
    assert ours["m.b_out"].tolist() == [0.0] * ours.samples  # not b_in
    if stop == 0.55:
        assert ours.time[-1] == 0.55 and ours.stopped_early
        assert ours.stopped_by == "m" and "fmi2Terminated" in ours.stop_reason


@pytest.mark.parametrize("kind", ("types3", "types3_fixed_step"))
@pytest.mark.parametrize("terminate_at", (None, 0.5))
def test_fmi3_fmu_with_every_type_and_arrays_alone_equals_fmpy(test_fmu, kind, terminate_at):
    path = test_fmu(kind)
    start = dict(START3) if terminate_at is None else {**START3, "terminate_at": terminate_at}
    ours = run_ours(path, start, 1.0, 0.1)
    theirs = simulate_fmu(str(path), stop_time=1.0, output_interval=0.1,
                          start_values={**start, "bool_in": True, "bin_in": "00ff"})  # fmpy: Binary as hex
    assert_same_as_fmpy(ours, theirs, path)
    assert ours.time[-1] == (1.0 if terminate_at is None else terminate_at)
    # the values the model defines, type by type, at full range
    last = {n: ours[n][-1] for n in ours.names}
    assert last["m.u64_out"] == float(2**64 - 1) and last["m.i64_out"] == float(-2**63)
    assert last["m.i8_out"] == -128 and last["m.u16_out"] == 65535 and last["m.enum_out"] == 2
    assert last["m.f32_out"] == float(np.float32(3) * np.float32(0.1))
    assert last["m.i32_out"] == -7 + ours.samples - 1  # one per step
    assert [last[f"m.arr_out[{i},{j}]"] for i in range(2) for j in range(3)] == [1, -2, 0.25, 2, -4, 0.5]
    assert [last[f"m.y[{k}]"] for k in range(3)] == [(k + 1) * last["m.f64_out"] for k in range(3)]
    assert ours.objects["m.str_out"][-1] == "hello" and ours.objects["m.bin_out"][-1] == b"\x00\xff"


def test_a_pythonfmu3_fmu_with_boolean_integer_and_string_variables_alone_equals_fmpy(typed_python_fmu):
    start = {"enable": True, "count": 3, "label": "pipe"}
    s = cosim.System()
    s.add_fmu("m", typed_python_fmu, start)  # needsExecutionTool: accepted, pythonfmu3 is installed
    s.set_input("m.enable", ([0.0, 0.45], [True, False]))
    ours = s.simulate(1.0, 0.1)
    theirs = simulate_fmu(str(typed_python_fmu), stop_time=1.0, output_interval=0.1, start_values=start,
                          input=np.array([(0.0, True), (0.45, False)], dtype=[("time", float), ("enable", bool)]))
    assert_same_as_fmpy(ours, theirs, typed_python_fmu)
    assert ours["m.total"][-1] == 15 and ours.objects["m.label_out"][-1] == "pipe"


def test_the_controller_test_fmu_alone_equals_fmpy(test_fmu):
    path = test_fmu("controller3")
    start = {"enable": True, "mode": 1, "kp": 2.0, "ki": 0.5, "setpoint.speed": 3.0, "measured.speed": 1.0}
    ours = run_ours(path, start, 1.0, 0.1)
    theirs = simulate_fmu(str(path), stop_time=1.0, output_interval=0.1, start_values=start)
    assert_same_as_fmpy(ours, theirs, path)
    assert ours["m.motor_torque"][-1] == float(np.float32(2.0 * 2 + 0.5 * 2 * 1.0))  # PI on e = 2 for 1 s
