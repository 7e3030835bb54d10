"""An external-like controller FMU of our own (tests/cosim/fmus/controller3.c: a Boolean enable, an Int32
P/PI mode and a Float32 torque output) wired to the DrillString FMU gives the same closed loop as the
same controller written in Python."""

from __future__ import annotations

import numpy as np
import drillstring as ds
import drillstring.fmu as dfmu
from drillstring import cosim

P = {"topdrive.mode": 0, "pipe.length": 1000.0, "bha.length": 0.0, "solver.cell_length": 25.0,
     "bit.inertia": 100.0, "well.inclination": 0.3}
H = 2 * ds.Simulator(P).dt
KP, KI = 2000.0, 800.0
ENABLE_AT, PI_AT = 0.5, 2.0
RECORD = ["string.topdrive.speed", "string.bit.speed", "string.topdrive.torque", "ctrl.motor_torque"]


class PythonController:
    """What controller3.c computes, in Python: off until enabled, then P (mode 0) or PI (mode 1), output
    rounded to float32."""

    def __init__(self):
        self.integral = 0.0

    def step(self, t, m):
        e = m["setpoint.speed"] - m["measured.speed"]
        if not m["enable"]:
            self.integral, u = 0.0, 0.0
        elif m["mode"] == 1:
            self.integral += e * H
            u = KP * e + KI * self.integral
        else:
            u = KP * e
        return float(np.float32(u))


def closed_loop(controller_fmu=None):
    """The string driven by the controller FMU at ``controller_fmu``, or by the Python one without it."""
    s = cosim.System()
    s.add_fmu("string", dfmu.packaged_fmu(3), P)
    if controller_fmu is not None:
        s.add_fmu("ctrl", controller_fmu, {"kp": KP, "ki": KI})
        s.set_input("ctrl.enable", ([0.0, ENABLE_AT], [False, True]))  # held from each time on
        s.set_input("ctrl.mode", ([0.0, PI_AT], [0, 1]))
    else:
        s.add_controller("ctrl", PythonController(), inputs=["measured.speed", "setpoint.speed", "enable", "mode"])
        s.set_input("ctrl.enable", lambda t: 1.0 if t >= ENABLE_AT else 0.0)
        s.set_input("ctrl.mode", lambda t: 1.0 if t >= PI_AT else 0.0)
    s.set_input("ctrl.setpoint.speed", ([0.0, 1.0], [0.0, 6.0]))
    s.connect("string.topdrive.speed", "ctrl.measured.speed")
    s.connect("ctrl.motor_torque", "string.topdrive.motor_torque")  # Float32 → Float64, exact
    return s.simulate(250 * H, H, order=["ctrl", "string"], record=RECORD)


def test_the_typed_controller_fmu_gives_the_python_controllers_closed_loop(test_fmu):
    fmu, py = closed_loop(test_fmu("controller3")), closed_loop()
    np.testing.assert_array_equal(fmu.time, py.time)
    for name in RECORD:
        np.testing.assert_array_equal(fmu[name], py[name], err_msg=name)
    torque = fmu["ctrl.motor_torque"]
    assert np.all(torque[fmu.time <= ENABLE_AT] == 0.0) and np.any(torque != 0.0)  # off until enabled
    assert np.all(torque == torque.astype(np.float32))  # a Float32 output
    assert fmu["string.topdrive.speed"][-1] > 1.0  # the loop drives the string
