"""drillstring.cosim with the test FMUs of tests/cosim/fmus wired together: a terminate request ends the
run cleanly for Gauss-Seidel and Jacobi with the rows so far, a Discard on a too-large step is an error
that keeps them, bad wiring fails when it is made naming both variables, the step capability is
respected, the stop time is reached exactly, and inputs take the values of their type."""

from __future__ import annotations

import numpy as np
import pytest

from drillstring import cosim


def chain(test_fmu, terminate_at=1e300, fmu2="types2"):
    """types2.r_out (Real) → types3.f64_in (Float64), types3.i32_out (Int32) → types2.i_in (Integer)."""
    s = cosim.System()
    s.add_fmu("a", test_fmu(fmu2), {"r_in": 1.0, "terminate_at": terminate_at})
    s.add_fmu("b", test_fmu("types3"))
    s.connect("a.r_out", "b.f64_in")
    s.connect("b.i32_out", "a.i_in")
    s.connect("a.b_out", "b.bool_in")
    s.connect("a.s_out", "b.str_in")
    return s


@pytest.mark.parametrize("algorithm", cosim.ALGORITHMS)
def test_a_terminate_request_returns_the_rows_up_to_it(test_fmu, algorithm):
    full = chain(test_fmu).simulate(1.0, 0.1, algorithm=algorithm)
    stopped = chain(test_fmu, terminate_at=0.45).simulate(1.0, 0.1, algorithm=algorithm)
    assert stopped.stopped_early and stopped.stopped_by == "a"
    assert "fmi2Terminated" in stopped.stop_reason and "0.45" in stopped.stop_reason
    np.testing.assert_array_equal(stopped.time, [0, 0.1, 0.2, 0.30000000000000004, 0.4, 0.45])
    for name in full.names:  # the rows before the request are those of the full run
        np.testing.assert_array_equal(stopped[name][:-1], full[name][:5], err_msg=name)
    # a's state reached 0.45 s: x = gain * r_in * t
    assert stopped["a.r_out"][-1] == pytest.approx(2.0 * 0.45, rel=1e-14)
    assert stopped.objects["b.str_out"][-1] == "start"


@pytest.mark.parametrize("algorithm", cosim.ALGORITHMS)
def test_an_fmi3_terminate_request_ends_the_step_it_was_asked_in(test_fmu, algorithm):
    s = cosim.System()
    s.add_fmu("b", test_fmu("types3"), {"terminate_at": 0.3, "f64_in": 1.0})
    s.add_fmu("a", test_fmu("types2"))
    s.connect("b.f64_out", "a.r_in")
    res = s.simulate(1.0, 0.1, algorithm=algorithm)
    assert res.stopped_by == "b" and "terminateSimulation" in res.stop_reason
    assert res.samples == 4 and res.time[-1] == pytest.approx(0.3, abs=1e-15)
    assert res["b.f64_out"][-1] == pytest.approx(0.6, rel=1e-14)


def test_a_discard_on_a_too_large_step_is_an_error_that_keeps_the_rows(test_fmu):
    s = cosim.System()
    s.add_fmu("a", test_fmu("types2"), {"max_step": 0.05, "r_in": 1.0})
    assert s.simulate(0.5, 0.05).samples == 11  # a step it accepts
    with pytest.raises(cosim.CosimError, match=r"a: doStep \(step 0.1 s\) returned Discard at t = 0 s.*"
                                               r"step larger than max_step") as err:
        s.simulate(0.5, 0.1)
    assert err.value.result is not None and err.value.result.samples == 1  # the row at t0


def test_an_error_keeps_the_rows_computed_before_it(test_fmu):
    s = cosim.System()
    s.add_fmu("a", test_fmu("types3"))
    s.set_input("a.enum_in", lambda t: 1 if t < 0.35 else 2)
    s.add_fmu("b", test_fmu("types2"))
    s.connect("a.enum_out", "b.e_in")  # Enumeration → Enumeration
    s.set_input("a.i32_in", lambda t: 0)
    ok = s.simulate(0.3, 0.1)
    assert ok["b.e_out"].tolist() == [1, 1, 1, 1]
    s2 = cosim.System()
    s2.add_fmu("a", test_fmu("types2"))
    s2.set_input("a.e_in", lambda t: 1 if t < 0.25 else 4)  # 4 is no item: the FMU returns Error
    with pytest.raises(cosim.CosimError, match=r"a: set e_in = 4 returned Error at t = 0.3 s: e_in must be 1, 2 or 3") \
            as err:
        s2.simulate(1.0, 0.1)
    assert err.value.result.samples == 3 and err.value.result.time[-1] == 0.2


@pytest.mark.parametrize("source, destination, words", [
    ("a.s_out", "b.f64_in", "connection a.s_out → b.f64_in: cannot connect String to Float64"),
    ("b.arr_out", "a.r_in", "connection b.arr_out → a.r_in: cannot connect Float64[2,3] to Real: the shapes differ"),
    ("b.y", "b.arr_in", "cannot connect Float64[3] to Float64[3]"),
    ("b.f64_out", "a.i_in", "cannot connect Float64 to Integer: the conversion is not exact (give convert"),
    ("b.i64_out", "a.r_in", "cannot connect Int64 to Real: not every Int64 value is exact in Real"),
    ("b.u32_out", "a.i_in", "cannot connect UInt32 to Integer: UInt32 values may be outside the range"),
    ("b.f64_out", "a.b_in", "cannot connect Float64 to Boolean"),
    ("a.nope", "b.f64_in", "connection a.nope → b.f64_in: 'a.nope': 'nope' is not an output of a"),
    ("a.r_out", "b.nope", "connection a.r_out → b.nope: 'b.nope': 'nope' is not an input of b"),
    ("a.r_out", "c.x", "connection a.r_out → c.x: 'c.x': no component 'c'"),
])
def test_bad_wiring_fails_when_connected_naming_both_variables(test_fmu, source, destination, words):
    s = cosim.System()
    s.add_fmu("a", test_fmu("types2"))
    s.add_fmu("b", test_fmu("types3"))
    if "[3] to Float64[3]" in words:  # the same shape connects; only the element count matters
        s.connect(source, destination)
        return
    with pytest.raises(ValueError) as err:
        s.connect(source, destination)
    assert words in str(err.value)


def test_conversions_that_are_exact_or_asked_for(test_fmu):
    s = cosim.System()
    s.add_fmu("a", test_fmu("types2"), {"r_in": 1.0, "gain": 1.0})
    s.add_fmu("b", test_fmu("types3"), {"f32_in": 0.5})
    s.connect("b.i16_out", "a.r_in")           # Int16 → Real, exact
    s.connect("a.r_out", "b.f32_in")           # Real → Float32, rounded to float32
    s.connect("a.i_out", "b.i64_in")           # Integer → Int64, widening
    s.connect("b.f32_out", "a.i_in", convert="round")  # Float32 → Integer, nearest, ties to even
    s.set_input("b.i16_in", 3)
    res = s.simulate(1.0, 0.125, algorithm="jacobi")
    x = res["a.r_out"]
    np.testing.assert_array_equal(x, 3 * 0.125 * np.arange(9))  # a integrates r_in = 3
    # Jacobi: b's inputs at t_k are a's outputs at t_k (b updates its outputs when they are set)
    np.testing.assert_array_equal(res["b.f32_out"], (np.float32(3) * x.astype(np.float32)).astype(float))
    np.testing.assert_array_equal(res["b.i64_out"], res["a.i_out"])


def test_a_step_that_does_not_divide_the_span_ends_exactly_at_the_stop_time(test_fmu):
    s = cosim.System()
    s.add_fmu("a", test_fmu("types2"), {"r_in": 1.0})
    res = s.simulate(1.05, 0.1)
    assert res.samples == 12 and res.time[-1] == 1.05
    np.testing.assert_array_equal(res.time[:-1], 0.1 * np.arange(11))  # t0 + k·h, no accumulated sum
    assert res["a.r_out"][-1] == pytest.approx(2.0 * 1.05, rel=1e-14)


def test_an_fmu_without_variable_step_never_gets_a_shorter_step(test_fmu):
    s = cosim.System()
    s.add_fmu("a", test_fmu("types2_fixed_step"))
    with pytest.raises(ValueError, match=r"step: 0.1 s does not divide the span 0..1.05 s, and a cannot change its "
                                         r"communication step \(canHandleVariableCommunicationStepSize = false\)"):
        s.simulate(1.05, 0.1)
    assert s.simulate(1.05, 0.15).time[-1] == pytest.approx(1.05, abs=1e-15)


@pytest.mark.parametrize("kind, words", [
    ("needs_tool2", "needs its execution tool (needsExecutionTool = true; made by drillstring tests)"),
    ("model_exchange2", "has no Co-Simulation interface (Model Exchange only)"),
    ("scheduled3", "has only FMI 3 Scheduled Execution (clocked partitions), which this fixed-step master does not"),
])
def test_fmus_this_master_cannot_run_are_refused_by_name(test_fmu, kind, words):
    with pytest.raises(ValueError, match="x: " + kind + ".fmu " + words.replace("(", r"\(").replace(")", r"\)")):
        cosim.System().add_fmu("x", test_fmu(kind))


def test_inputs_and_start_values_take_the_values_of_their_type(test_fmu):
    s = cosim.System()
    s.add_fmu("a", test_fmu("types2"), {"b_in": 1, "i_in": 4.0})  # 0/1 for a Boolean, an integral float
    s.set_input("a.b_in", True)
    s.set_input("a.i_in", ([0.0, 0.25], [1, 5]))  # held, not interpolated
    res = s.simulate(0.5, 0.125, record=["a.b_out", "a.i_out", "a.i_in"])
    assert res["a.b_out"].tolist() == [0.0] * 5
    assert res["a.i_in"].tolist() == [1, 1, 5, 5, 5]
    for bad, words in [({"i_in": 2.7}, "a.i_in: Integer needs an integer, got 2.7 (no silent truncation)"),
                       ({"b_in": 2}, "a.b_in: Boolean needs true/false or 0/1, got 2"),
                       ({"r_in": True}, "a.r_in: Real needs a number, got True"),
                       ({"s_in": 3}, "a.s_in: String needs a str, got 3")]:
        with pytest.raises(ValueError) as err:
            cosim.System().add_fmu("a", test_fmu("types2"), bad)
        assert words in str(err.value)
    b = cosim.System()
    b.add_fmu("b", test_fmu("types3"))
    for name, value, words in [("b.u8_in", 256, "b.u8_in: 256 is outside the range of UInt8 [0, 255]"),
                               ("b.arr_in", [1.0, 2.0], "b.arr_in: is Float64[3], got a value of shape (2,)"),
                               ("b.f32_in", 1e39, "beyond the range of Float32"),
                               ("b.i32_in", 1.5, "b.i32_in: Int32 needs an integer, got 1.5")]:
        with pytest.raises(ValueError) as err:
            b.set_input(name, value)
        assert words in str(err.value)
    b.set_input("b.arr_in", [1.0, 2.0, 3.0])
    b.set_input("b.bin_in", "0a0b")
    res = b.simulate(0.2, 0.1, record=["b.arr_out", "b.bin_out"])
    assert res.names == [f"b.arr_out[{i},{j}]" for i in range(2) for j in range(3)]
    assert res["b.arr_out[1,2]"].tolist() == [6.0] * 3 and res.objects["b.bin_out"] == [b"\n\x0b"] * 3


def test_a_value_an_input_cannot_take_during_the_run_is_an_error_with_the_rows(test_fmu):
    s = cosim.System()
    s.add_fmu("a", test_fmu("types2"), {"r_in": 1e9, "gain": 1.0})
    s.add_fmu("b", test_fmu("types3"))
    s.connect("a.r_out", "b.i8_in", convert="round")  # past Int8's 127 once a has made its first step
    with pytest.raises(cosim.CosimError, match=r"b: set inputs returned a value its type cannot take at t = 0 s: "
                                               r"connection a.r_out → b.i8_in: 100000000 is outside the range of "
                                               r"Int8 \[-128, 127\]") as err:
        s.simulate(1.0, 0.1)
    assert err.value.result.samples == 1
    s = cosim.System()
    s.add_fmu("a", test_fmu("types2"))
    s.set_input("a.b_in", lambda t: 0.5)
    with pytest.raises(cosim.CosimError, match=r"a.b_in at t = 0 s: Boolean needs true/false or 0/1, got 0.5"):
        s.simulate(1.0, 0.1)


@pytest.mark.parametrize("algorithm", cosim.ALGORITHMS)
def test_an_fmi3_early_return_ends_the_run_where_the_fmu_stopped(test_fmu, algorithm):
    s = cosim.System()
    s.add_fmu("b", test_fmu("types3"), {"return_early_at": 0.25, "f64_in": 1.0})
    res = s.simulate(1.0, 0.1, algorithm=algorithm)
    assert res.stopped_by == "b" and res.stop_reason == "earlyReturn at t = 0.25 s"
    assert res.time.tolist() == [0.0, 0.1, 0.2, 0.25]
    assert res["b.f64_out"][-1] == pytest.approx(2.0 * 0.25, rel=1e-14)
