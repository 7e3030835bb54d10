"""drillstring.cosim: our fixed-step master against fmpy's simulate_fmu (a Python controller in
step_finished), Jacobi against Gauss-Seidel (exactly one step of lag), FMI 2 and 3 mixed, the system
file and CLI, and the clean stop on an FMU error."""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

import drillstring as ds
import drillstring.fmu as dfmu
from drillstring import controllers as C
from drillstring import cosim

P = {"topdrive.mode": 0, "pipe.length": 1000.0, "bha.length": 0.0, "solver.cell_length": 25.0,
     "bit.inertia": 100.0, "well.inclination": 0.3, "side_friction.transition_speed": 0.05}
SETPOINT = ([0.0, 2.0], [0.0, 6.0])
H = 2 * ds.Simulator(P).dt


def system(controller, version=2, ctrl_version=None):
    s = cosim.System()
    s.add_fmu("string", dfmu.packaged_fmu(version), P)
    if ctrl_version is None:
        s.add_controller("ctrl", controller)
    else:
        s.add_fmu("ctrl", dfmu.packaged_fmu(ctrl_version, "TopDriveController"), controller.fmu_start_values())
    s.connect_topdrive("string", "ctrl")
    s.set_input("ctrl.setpoint.speed", SETPOINT)
    return s


class OneStepLate:
    """Returns the torque its controller computed at the previous call (what a Jacobi master applies)."""

    def __init__(self, c):
        self.c, self.prev = c, 0.0

    def step(self, t, m):
        u, self.prev = self.prev, self.c.step(t, m)
        return u


@pytest.mark.parametrize("version", (2, 3))
def test_gauss_seidel_equals_fmpy_simulate_fmu_with_the_controller_in_step_finished(version):
    ctrl = C.SoftTorque.for_string(P, sample_period=H)
    ours = system(ctrl.copy(), version).simulate(10.0, H, order=["ctrl", "string"],
                                                 record=["string.bit.speed", "string.topdrive.torque"])
    path = str(dfmu.packaged_fmu(version))
    vr = {v.name: v.valueReference for v in read_model_description(path).modelVariables}
    sp = C.schedule(SETPOINT, "setpoint")
    mine = ctrl.copy()
    mine.step(0.0, {"setpoint.speed": sp(0.0), "measured.speed": 0.0, "measured.torque": 0.0})  # u(0) = 0

    def step_finished(t, recorder):
        f = recorder.fmu
        get = f.getReal if version == 2 else f.getFloat64
        put = f.setReal if version == 2 else f.setFloat64
        w, tau = get([vr["topdrive.speed"], vr["topdrive.torque"]])
        put([vr["topdrive.motor_torque"]], [mine.step(t, {"setpoint.speed": sp(t), "measured.speed": w,
                                                          "measured.torque": tau})])
        return True

    ref = simulate_fmu(path, stop_time=10.0, output_interval=H, start_values=P,
                       output=["bit.speed", "topdrive.torque"], step_finished=step_finished)
    n = min(len(ref), len(ours.time))
    assert n > 600
    assert np.allclose(ref["time"][:n], ours.time[:n], rtol=0, atol=1e-9)
    assert np.array_equal(ref["bit.speed"][:n], ours["string.bit.speed"][:n])
    assert np.array_equal(ref["topdrive.torque"][:n], ours["string.topdrive.torque"][:n])
    assert np.ptp(ours["string.bit.speed"]) > 3.0


def test_jacobi_is_gauss_seidel_with_every_connection_one_step_late():
    ctrl = C.SoftTorque.for_string(P, sample_period=H)
    jac = system(ctrl.copy()).simulate(10.0, H, algorithm="jacobi", record=["string.bit.speed"])
    late = system(OneStepLate(ctrl.copy())).simulate(10.0, H, order=["ctrl", "string"], record=["string.bit.speed"])
    gs = system(ctrl.copy()).simulate(10.0, H, order=["ctrl", "string"], record=["string.bit.speed"])
    assert np.array_equal(jac["string.bit.speed"], late["string.bit.speed"])
    diff = np.max(np.abs(jac["string.bit.speed"] - gs["string.bit.speed"]))
    assert 0.0 < diff < 0.5  # the lag changes the answer, a little
    # order matters for Gauss-Seidel: string first, the string takes the controller's previous torque and
    # the controller samples the string's outputs of the end of the step
    sg = system(ctrl.copy()).simulate(10.0, H, order=["string", "ctrl"], record=["string.bit.speed"])
    assert not np.array_equal(sg["string.bit.speed"], jac["string.bit.speed"])
    assert not np.array_equal(sg["string.bit.speed"], gs["string.bit.speed"])


def test_fmi2_and_fmi3_mixed_give_the_same_answer():
    ctrl = C.ZTorque.for_string(P, sample_period=H, lowpass_frequency=5.0)
    a = system(ctrl, 2, ctrl_version=2).simulate(5.0, H, order=["ctrl", "string"], record=["string.bit.speed"])
    b = system(ctrl, 3, ctrl_version=2).simulate(5.0, H, order=["ctrl", "string"], record=["string.bit.speed"])
    c = system(ctrl.copy(), 2).simulate(5.0, H, order=["ctrl", "string"], record=["string.bit.speed"])
    assert np.array_equal(a["string.bit.speed"], b["string.bit.speed"])
    assert np.array_equal(a["string.bit.speed"], c["string.bit.speed"])


def test_an_fmu_error_stops_the_run_with_its_message():
    s = cosim.System()
    s.add_fmu("string", dfmu.packaged_fmu(2), {**P, "bit.inertia": 100.0})
    s.add_fmu("ctrl", dfmu.packaged_fmu(3, "TopDriveController"), {"controller.type": 1})  # no tuning frequency
    s.connect_topdrive("string", "ctrl")
    with pytest.raises(cosim.CosimError, match=r"ctrl: exitInitializationMode returned Error at t = 0 s: .*"
                                               r"controller.tuning_frequency: must be > 0"):
        s.simulate(1.0, 0.01)
    s = cosim.System()
    s.add_fmu("string", dfmu.packaged_fmu(2), P)
    s.add_controller("ctrl", lambda t, m: float("nan") if t > 0.5 else 0.0)
    s.connect_topdrive("string", "ctrl")
    with pytest.raises(cosim.CosimError, match="ctrl: step returned a non-finite output at t = 0.5"):
        s.simulate(1.0, 0.01)
    s = cosim.System()
    s.add_fmu("string", dfmu.packaged_fmu(2), P)
    s.add_controller("ctrl", lambda t, m: 1e4)
    s.connect_topdrive("string", "ctrl")
    s.components["string"].start_values["topdrive.motor_torque"] = float("inf")
    with pytest.raises(cosim.CosimError, match="string: set topdrive.motor_torque = inf returned Error"):
        s.simulate(1.0, 0.01)


def test_wiring_errors_name_what_is_wrong():
    s = cosim.System()
    s.add_fmu("string", dfmu.packaged_fmu(2), P)
    s.add_controller("ctrl", C.StiffPI.for_string(P))
    with pytest.raises(ValueError, match="no component 'strin'"):
        s.connect("strin.topdrive.speed", "ctrl.measured.speed")
    with pytest.raises(ValueError, match="'topdrive.sped' is not an output of string"):
        s.connect("string.topdrive.sped", "ctrl.measured.speed")
    s.connect("string.topdrive.speed", "ctrl.measured.speed")
    with pytest.raises(ValueError, match="connected already"):
        s.connect("string.topdrive.torque", "ctrl.measured.speed")
    with pytest.raises(ValueError, match="exists already"):
        s.add_controller("ctrl", C.StiffPI.for_string(P))
    with pytest.raises(ValueError, match="no '.'"):
        s.add_controller("a.b", C.StiffPI.for_string(P))
    with pytest.raises(ValueError, match="algorithm"):
        s.simulate(1.0, 0.01, algorithm="newton")
    with pytest.raises(ValueError, match="no variable 'pipe.lenght'"):
        cosim.System().add_fmu("s", dfmu.packaged_fmu(2), {"pipe.lenght": 1.0})


def test_progress_is_reported_and_can_stop_the_run():
    seen = []
    res = system(C.StiffPI.for_string(P)).simulate(2.0, 0.01, progress=lambda f: seen.append(f) or f < 0.5)
    assert res.stopped_early and 0.4 < res.time[-1] < 1.1
    assert seen and all(0 < f <= 1 for f in seen)


SYSTEM = """
[simulation]
stop_time = 3.0
step = 0.01
algorithm = "gauss-seidel"
order = ["ctrl", "string"]
record = ["string.bit.speed", "string.topdrive.torque", "ctrl.motor_torque"]
output = "out.csv"

[[fmu]]
name = "string"
model = "DrillString"
fmi_version = 3
start_values = { "topdrive.mode" = 0, "pipe.length" = 1000.0, "bha.length" = 0.0, "solver.cell_length" = 25.0 }

[[controller]]
name = "ctrl"
type = "SoftTorque"
for_string = "string"
parameters = { sample_period = 0.01 }

[[topdrive_loop]]
string = "string"
controller = "ctrl"

[inputs]
"ctrl.setpoint.speed" = { times = [0.0, 1.0], values = [0.0, 5.0] }
"""


def test_system_file_and_cli(tmp_path):
    from drillstring.cli import main
    f = tmp_path / "system.toml"
    f.write_text(SYSTEM)
    res = cosim.run_system(f)
    lines = (tmp_path / "out.csv").read_text().splitlines()
    assert lines[0] == "time,string.bit.speed,string.topdrive.torque,ctrl.motor_torque"
    assert len(lines) == len(res.time) + 1 == 302
    assert res["string.bit.speed"][-1] > 3.0
    assert main(["cosim", str(f), "--quiet", "--output", str(tmp_path / "cli.csv")]) == 0
    assert np.allclose(np.loadtxt(tmp_path / "cli.csv", delimiter=",", skiprows=1)[:, 1], res["string.bit.speed"])
    bad = tmp_path / "bad.toml"
    bad.write_text(SYSTEM.replace('type = "SoftTorque"', 'type = "Soft"'))
    assert main(["cosim", str(bad), "--quiet"]) == 2
