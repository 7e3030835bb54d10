"""The TopDriveController FMU (FMI 2.0 and 3.0 Co-Simulation): validity, its variable table, identity
with the Python controllers sample by sample and in closed loop with the DrillString FMU, state,
strictness and error messages."""

from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

import drillstring as ds
import drillstring.fmu as dfmu
from drillstring import controllers as C
from drillstring import cosim
from tests.helpers.fmu import (VERSIONS, Fmu, expect_error,
                               check_binary_exports_exactly_the_fmi_functions_and_needs_only_the_c_runtime)

MODEL = "TopDriveController"
ZETA = ds.sections_of()[0]["impedance"]


@pytest.fixture(scope="module")
def fmu_model():
    """The FMU of the fmu_files and unpacked fixtures."""
    return MODEL


@pytest.mark.parametrize("version", VERSIONS)
def test_validate_fmu_finds_no_problem(fmu_files, version):
    assert validate_fmu(str(fmu_files[version])) == []


@pytest.mark.parametrize("version", VERSIONS)
def test_model_description_is_the_controller_table(unpacked, version):
    _, md = unpacked[version]
    table = C.controller_variables()
    vars_ = [v for v in md.modelVariables if v.name != "time"]
    assert [v.name for v in vars_] == [t["name"] for t in table]
    assert [v.valueReference for v in vars_] == list(range(1, len(table) + 1))
    for v, t in zip(vars_, table):
        assert v.causality == t["causality"]
        if t["causality"] != "output":
            assert float(v.start) == t["start"]
    names = {v.name for v in vars_}
    for n in ("setpoint.speed", "measured.speed", "measured.torque", "motor_torque", "controller.type",
              "controller.pipe_impedance", "controller.topdrive_inertia", "controller.tuning_frequency",
              "controller.kp", "controller.ki", "controller.lowpass_frequency", "controller.highpass_frequency",
              "controller.measurement_delay", "controller.torque_limit", "controller.sample_period"):
        assert n in names
    assert md.coSimulation.modelIdentifier == MODEL
    assert {o.variable.name for o in md.outputs} == {"motor_torque", "controller.speed_command"}


@pytest.mark.parametrize("version", VERSIONS)
def test_binary_exports_exactly_the_fmi_functions_and_needs_only_the_c_runtime(unpacked, version):
    check_binary_exports_exactly_the_fmi_functions_and_needs_only_the_c_runtime(unpacked, version, MODEL)


def test_cli_exports_the_controller(tmp_path):
    from drillstring.cli import main
    out = tmp_path / "c.fmu"
    assert main(["fmu", "export", "--model", MODEL, "--fmi-version", "3", "--output", str(out)]) == 0
    assert read_model_description(str(out)).coSimulation.modelIdentifier == MODEL


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("kind", [0, 1, 2])
def test_fmu_equals_the_python_controller_sample_by_sample(unpacked, version, kind):
    params = {"controller.type": kind, "controller.tuning_frequency": 0.3, "controller.sample_period": 0.01,
              "controller.lowpass_frequency": 4.0, "controller.measurement_delay": 0.03,
              "controller.torque_limit": 4e4}
    py = C.from_parameters(params)
    f = Fmu(unpacked, version).init(params)
    rng = np.random.default_rng(kind)
    h = 0.004  # communication step below the sample period: the FMU samples at the first point after each instant
    for k in range(400):
        t = k * h
        m = {"setpoint.speed": 5.0 + rng.normal(), "measured.speed": 5.0 + rng.normal(),
             "measured.torque": 1e4 + 1e3 * rng.normal()}
        f.set(m)
        f.step(h, t=t)
        assert f.get("motor_torque") == py.step(t, m)
        assert f.get("controller.speed_command") == py.speed_command


@pytest.mark.parametrize("version", VERSIONS)
def test_closed_loop_fmu_controller_equals_python_controller_and_in_process_loop(version):
    P = {"topdrive.mode": 0, "pipe.length": 1000.0, "bha.length": 0.0, "solver.cell_length": 25.0,
         "bit.inertia": 100.0, "well.inclination": 0.3, "side_friction.transition_speed": 0.05}
    h = 2 * ds.Simulator(P).dt
    ctrl = C.SoftTorque.for_string(P, sample_period=h)
    out = {}
    for kind in ("python", "fmu"):
        s = cosim.System()
        s.add_fmu("string", dfmu.packaged_fmu(version), P)
        if kind == "python":
            s.add_controller("ctrl", ctrl.copy())
        else:
            s.add_fmu("ctrl", dfmu.packaged_fmu(version, MODEL), ctrl.fmu_start_values())
        s.connect_topdrive("string", "ctrl")
        s.set_input("ctrl.setpoint.speed", ([0.0, 2.0], [0.0, 6.0]))
        out[kind] = s.simulate(8.0, h, order=["ctrl", "string"], record=["string.bit.speed", "string.topdrive.torque"])
    assert np.array_equal(out["python"]["string.bit.speed"], out["fmu"]["string.bit.speed"])
    assert np.array_equal(out["python"]["string.topdrive.torque"], out["fmu"]["string.topdrive.torque"])
    assert np.ptp(out["fmu"]["string.bit.speed"]) > 1.0  # something happened
    cl = C.closed_loop(ctrl.copy(), P, t_end=8.0, setpoint=([0.0, 2.0], [0.0, 6.0]), communication_step=h,
                       side_friction_profile=None)
    n = min(len(cl.time), len(out["fmu"].time))
    assert np.allclose(cl.time[:n], out["fmu"].time[:n], rtol=0, atol=1e-9)
    assert np.allclose(cl["bit.speed"][:n], out["fmu"]["string.bit.speed"][:n], rtol=1e-12, atol=1e-10)


@pytest.mark.parametrize("version", VERSIONS)
def test_state_round_trip_direct_and_serialized(unpacked, version):
    params = {"controller.type": 2, "controller.measurement_delay": 0.05, "controller.lowpass_frequency": 3.0}
    f = Fmu(unpacked, version).init(params)
    rng = np.random.default_rng(3)
    data = rng.normal(size=(200, 3)) * [1, 1, 1e3]

    def run(inst, ks):
        out = []
        for k in ks:
            inst.set(dict(zip(("setpoint.speed", "measured.speed", "measured.torque"), data[k])))
            inst.step(0.01, t=k * 0.01)
            out.append(inst.get("motor_torque"))
        return out

    run(f, range(100))
    s = f.get_state()
    raw = f.serialize(s)
    ref = run(f, range(100, 200))
    f.set_state(s)
    assert run(f, range(100, 200)) == ref
    g = Fmu(unpacked, version).init({})  # another instance with other parameters
    g.set_state(g.deserialize(raw))
    assert run(g, range(100, 200)) == ref
    with pytest.raises(FMICallException):
        f.deserialize(bytes(raw[:-3]))


@pytest.mark.parametrize("version", VERSIONS)
def test_errors_are_logged_with_the_parameter_and_range(unpacked, version):
    vr = {v.name: v.valueReference for v in unpacked[version][1].modelVariables}
    f = Fmu(unpacked, version)
    expect_error(f, f.setr(), [vr["controller.kp"]], [-1.0], match="controller.kp: must be in [0, 1000000000000], got -1")
    f = Fmu(unpacked, version)
    expect_error(f, f.seti(), [vr["controller.type"]], [5], match="controller.type: must be in [0, 2], got 5")
    f = Fmu(unpacked, version)
    expect_error(f, f.setr(), [vr["controller.sample_period"]], [0.0],
                 match="controller.sample_period: must be in (0, 10]")
    # a combination is checked at exitInitializationMode
    f = Fmu(unpacked, version).enter({"controller.type": 1})
    expect_error(f, f.fmu.exitInitializationMode, match="controller.tuning_frequency: must be > 0 for controller.type 1")
    # after an Error only Get, Reset, SetFMUstate, Free: doStep refused, Reset brings it back
    expect_error(f, f.fmu.doStep, currentCommunicationPoint=0.0, communicationStepSize=0.01, match="not allowed in Error")
    f.fmu.reset()
    f.init({"controller.type": 1, "controller.tuning_frequency": 0.2})
    f.step(0.01, t=0.0)
    # a parameter in step mode, a wrong time, a bad step, a non-finite input, setting an output
    f = Fmu(unpacked, version).init({})
    expect_error(f, f.setr(), [vr["controller.kp"]], [1.0], match="controller.kp is a fixed parameter")
    f = Fmu(unpacked, version).init({})
    expect_error(f, f.fmu.doStep, currentCommunicationPoint=1.0, communicationStepSize=0.01,
                 match="does not match the FMU's time")
    f = Fmu(unpacked, version).init({})
    expect_error(f, f.fmu.doStep, currentCommunicationPoint=0.0, communicationStepSize=-0.01,
                 match="communicationStepSize must be finite and > 0")
    f = Fmu(unpacked, version).init({})
    expect_error(f, f.setr(), [vr["measured.torque"]], [math.nan], match="measured.torque: must be finite")
    f = Fmu(unpacked, version).init({})
    expect_error(f, f.setr(), [vr["motor_torque"]], [1.0], match="motor_torque is an output")


@pytest.mark.parametrize("version", VERSIONS)
def test_wrong_token_refuses_instantiation(unpacked, version):
    with pytest.raises(Exception):
        Fmu(unpacked, version, token="{00000000-0000-0000-0000-000000000000}")


@pytest.mark.parametrize("version", VERSIONS)
def test_fifty_controller_instances_alive_at_once_match_one_at_a_time(unpacked, version):
    # Different types and impedances; the same measured signals fed to all, interleaved step by step.
    def params(i):
        return {"controller.type": i % 3, "controller.pipe_impedance": 250.0 + 5.0 * i,
                "controller.topdrive_inertia": 1500.0 + 20.0 * i, "controller.tuning_frequency": 0.2 + 0.01 * i}

    def inputs(k):
        t = 0.01 * k
        return {"setpoint.speed": min(t, 1.0) * 6.0, "measured.speed": 5.0 + math.sin(3.0 * t),
                "measured.torque": 8000.0 + 500.0 * math.cos(1.7 * t)}

    def run_alone(i, steps=200):
        inst = Fmu(unpacked, version).init(params(i))
        out = []
        for k in range(steps):
            inst.set(inputs(k))
            inst.step(0.01, t=0.01 * k)
            out.append(inst.get("motor_torque"))
        inst.fmu.terminate()
        inst.fmu.freeInstance()
        return out

    alone = [run_alone(i) for i in range(50)]
    insts = [Fmu(unpacked, version).init(params(i)) for i in range(50)]
    together = [[] for _ in insts]
    for k in range(200):
        for i, inst in enumerate(insts):
            inst.set(inputs(k))
            inst.step(0.01, t=0.01 * k)
            together[i].append(inst.get("motor_torque"))
    for inst in insts:
        inst.fmu.terminate()
        inst.fmu.freeInstance()
    assert together == alone
    assert len({tuple(o) for o in alone}) == 50  # the instances really differ
