"""An independent importer and master: the FMI 2.0 FMU under libcosim (the Open Simulation Platform's
co-simulation library, via libcosimpy from PyPI) agrees with fmpy."""

from __future__ import annotations

import numpy as np
import fmpy
import pytest
from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimManipulator import CosimManipulator
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

import drillstring.fmu as dfmu
from drillstring import _core

OUTPUTS = [v["name"] for v in _core.variable_table() if v["causality"] == "output"]
PARAMS = {"topdrive.mode": 1, "pipe.length": 1200.0, "bha.length": 150.0, "well.inclination": 0.5,
          "side_friction.transition_speed": 0.01, "bit.model": 1, "bit.inertia": 80.0}
INPUTS = {"topdrive.speed_command": 4.0, "bit.weight_on_bit": 4.0e4}


@pytest.fixture(scope="module")
def fmu2(tmp_path_factory):
    return dfmu.export(tmp_path_factory.mktemp("cosim") / "DrillString.fmu", fmi_version=2)


def run_libcosim(path, step, t_end, change_at=None, new_speed=None):
    """Runs the FMU alone in a libcosim execution; the outputs after every step (and the times)."""
    log_output_level(CosimLogLevel.ERROR)
    ns = int(round(step * 1e9))
    ex = CosimExecution.from_step_size(step_size=ns)
    local = CosimLocalSlave(fmu_path=str(path), instance_name="drillstring")  # keep it referenced
    slave = ex.add_local_slave(local_slave=local)
    assert slave >= 0
    variables = {v.name.decode(): v for v in ex.slave_variables(slave)}
    for name, value in {**PARAMS, **INPUTS}.items():
        v = variables[name]
        if CosimVariableType(v.type) == CosimVariableType.INTEGER:
            assert ex.integer_initial_value(slave, v.reference, int(value)), name
        else:
            assert ex.real_initial_value(slave, v.reference, float(value)), name
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer=observer)
    manipulator = CosimManipulator.create_override()
    ex.add_manipulator(manipulator=manipulator)
    refs = [variables[n].reference for n in OUTPUTS]
    rows, times = [], []
    n = int(round(t_end / step))
    for k in range(n):
        if change_at is not None and k == int(round(change_at / step)):
            manipulator.slave_real_values(slave, [variables["topdrive.speed_command"].reference], [new_speed])
        assert ex.step(1), f"libcosim step {k} failed"
        rows.append(observer.last_real_values(slave, refs))
        times.append(ex.status().current_time * 1e-9)
    assert int(ex.status().error_code) == 0
    return np.array(times), np.array(rows)


def run_fmpy(path, step, t_end, change_at=None, new_speed=None):
    inputs = None
    if change_at is not None:
        dtype = [("time", np.float64), ("topdrive.speed_command", np.float64)]
        inputs = np.array([(0.0, INPUTS["topdrive.speed_command"]), (change_at, INPUTS["topdrive.speed_command"]),
                           (change_at, new_speed), (t_end, new_speed)], dtype=dtype)
    res = fmpy.simulate_fmu(str(path), start_values={**PARAMS, **INPUTS}, stop_time=t_end, output_interval=step,
                            output=OUTPUTS, input=inputs)
    return res["time"][1:], np.array([[r[n] for n in OUTPUTS] for r in res[1:]])


@pytest.mark.parametrize("step", [0.01, 0.007])
def test_libcosim_runs_the_fmi2_fmu_and_agrees_with_fmpy(fmu2, step):
    t_end = 2.1
    t_cosim, cosim = run_libcosim(fmu2, step, t_end)
    t_fmpy, ref = run_fmpy(fmu2, step, t_end)
    n = min(len(t_cosim), len(t_fmpy))
    assert n >= int(t_end / step) - 1
    assert np.allclose(t_cosim[:n], t_fmpy[:n], rtol=0, atol=1e-9)
    scale = np.maximum(np.max(np.abs(ref), axis=0), 1.0)
    assert np.all(np.max(np.abs(cosim[:n] - ref[:n]), axis=0) <= 1e-9 * scale)
    assert np.max(np.abs(cosim[:, OUTPUTS.index("bit.speed")])) > 0.05  # the bit has started to turn


def test_libcosim_input_change_through_a_manipulator(fmu2):
    """An input overridden during the run in libcosim acts as the same input event in fmpy."""
    t_cosim, cosim = run_libcosim(fmu2, 0.01, 1.5, change_at=0.8, new_speed=7.0)
    t_fmpy, ref = run_fmpy(fmu2, 0.01, 1.5, change_at=0.8, new_speed=7.0)
    n = min(len(t_cosim), len(t_fmpy))
    scale = np.maximum(np.max(np.abs(ref), axis=0), 1.0)
    assert np.all(np.max(np.abs(cosim[:n] - ref[:n]), axis=0) <= 1e-9 * scale)
    assert cosim[-1, OUTPUTS.index("topdrive.speed")] == pytest.approx(7.0)
