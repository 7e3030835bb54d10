"""A Python controller exported as an FMI 3 FMU by pythonfmu3."""

from __future__ import annotations

import numpy as np
import pytest
from fmpy.validation import validate_fmu

import drillstring.fmu as dfmu
from drillstring import cosim
from drillstring.controllers_pythonfmu import export_python_controller

P = {"topdrive.mode": 0, "pipe.length": 1000.0, "bha.length": 0.0, "solver.cell_length": 25.0,
     "bit.inertia": 100.0, "well.inclination": 0.3, "side_friction.transition_speed": 0.05}

MODULE = '''
P = {P!r}


class Mine:
    """A hand-written PI with a dead-band, not one of drillstring's."""

    def __init__(self):
        self.integral = 0.0

    def step(self, t, m):
        e = m["setpoint.speed"] - m["measured.speed"]
        e = 0.0 if abs(e) < 0.05 else e
        self.integral += 800.0 * 0.01 * e
        return 3000.0 * e + self.integral


def make_controller():
    return Mine()
'''


def test_python_controller_fmu_equals_the_python_controller(tmp_path):
    src = tmp_path / "mine.py"
    src.write_text(MODULE.format(P=P))
    fmu = export_python_controller(src, tmp_path / "Mine.fmu")
    assert validate_fmu(str(fmu)) == []
    namespace = {}
    exec(compile(src.read_text(), str(src), "exec"), namespace)
    out = {}
    for kind in ("fmu", "python"):
        s = cosim.System()
        s.add_fmu("string", dfmu.packaged_fmu(3), P)
        if kind == "fmu":
            s.add_fmu("ctrl", fmu)
        else:
            s.add_controller("ctrl", namespace["make_controller"]())
        s.connect_topdrive("string", "ctrl")
        s.set_input("ctrl.setpoint.speed", ([0.0, 2.0], [0.0, 6.0]))
        out[kind] = s.simulate(5.0, 0.01, order=["ctrl", "string"], record=["string.bit.speed"])
    assert np.array_equal(out["fmu"]["string.bit.speed"], out["python"]["string.bit.speed"])
    assert np.ptp(out["python"]["string.bit.speed"]) > 3.0


def test_export_needs_make_controller(tmp_path):
    src = tmp_path / "empty.py"
    src.write_text("x = 1\n")
    with pytest.raises(ValueError, match="must define make_controller"):
        export_python_controller(src, tmp_path / "x.fmu")
