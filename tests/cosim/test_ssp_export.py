"""SSP export (SSD 1.0 + SSV + FMI 2 FMUs) run by fmpy's SSP master, against our Jacobi master."""

from __future__ import annotations

import zipfile

import numpy as np
import pytest

import drillstring as ds
import drillstring.fmu as dfmu
from drillstring import controllers as C
from drillstring import cosim, ssp
from drillstring.cosim import ssp as cosim_ssp

P = {"topdrive.mode": 0, "pipe.length": 1000.0, "bha.length": 0.0, "solver.cell_length": 25.0,
     "bit.inertia": 100.0, "well.inclination": 0.3, "side_friction.transition_speed": 0.05}


def test_fmpy_ssp_master_equals_our_jacobi_master(tmp_path):
    h = 2 * ds.Simulator(P).dt
    ctrl = C.SoftTorque.for_string(P, sample_period=h)
    path = ssp.export_ssp(tmp_path / "system.ssp", P, ctrl)
    with zipfile.ZipFile(path) as z:
        assert set(z.namelist()) == {"SystemStructure.ssd", "resources/parameters.ssv",
                                     "resources/DrillString.fmu", "resources/TopDriveController.fmu"}
        assert 'name="ctrl.controller.tuning_frequency"' in z.read("resources/parameters.ssv").decode()
    stop = h * round(5.0 / h)  # fmpy's SSP master makes whole steps only (past a stop time they do not divide)
    res = ssp.simulate(path, stop_time=stop, step=h, setpoint=([0.0, 2.0], [0.0, 6.0]))  # schema-validated SSD
    s = cosim.System()
    s.add_fmu("string", dfmu.packaged_fmu(2), P)
    s.add_fmu("ctrl", dfmu.packaged_fmu(2, "TopDriveController"), ctrl.fmu_start_values())
    s.connect_topdrive("string", "ctrl")
    s.set_input("ctrl.setpoint.speed", ([h, 2.0 + h], [0.0, 6.0]))  # the SSP's system input lags a step too
    jac = s.simulate(stop, h, algorithm="jacobi", record=["string.bit.speed", "string.topdrive.torque"])
    n = min(len(res["time"]), len(jac.time) - 1)
    assert n > 300
    assert np.allclose(res["time"][:n], jac.time[1:n + 1], rtol=0, atol=1e-12)
    for name in ("string.bit.speed", "string.topdrive.torque"):
        assert np.allclose(res[name][:n], jac[name][1:n + 1], rtol=1e-11, atol=1e-9)
    assert np.ptp(res["string.bit.speed"]) > 3.0


def test_export_ssp_refuses_a_string_not_driven_by_motor_torque(tmp_path):
    with pytest.raises(ValueError, match="topdrive.mode: .* must be 0"):
        ssp.export_ssp(tmp_path / "x.ssp", {"topdrive.mode": 1}, C.StiffPI.for_string())
    with pytest.raises(ValueError, match="controller: must be a drillstring.controllers controller"):
        ssp.export_ssp(tmp_path / "x.ssp", {}, lambda t, m: 0.0)


def test_fmpy_container_fmu_equals_our_jacobi_master(tmp_path):
    from fmpy import simulate_fmu
    from fmpy.validation import validate_fmu

    from drillstring import cosim_container

    h = 2 * ds.Simulator(P).dt
    ctrl = C.SoftTorque.for_string(P, sample_period=h)
    path = cosim_container.export_container(tmp_path / "Loop.fmu", P, ctrl, step=h)
    assert validate_fmu(str(path)) == []
    sp = np.array([(0.0, 0.0), (2.0, 6.0), (10.0, 6.0)], dtype=[("time", float), ("setpoint.speed", float)])
    res = simulate_fmu(str(path), stop_time=5.0, output_interval=h, input=sp)
    s = cosim.System()
    s.add_fmu("string", dfmu.packaged_fmu(3), P)
    s.add_fmu("ctrl", dfmu.packaged_fmu(3, "TopDriveController"), ctrl.fmu_start_values())
    s.connect_topdrive("string", "ctrl")
    s.set_input("ctrl.setpoint.speed", ([0.0, 2.0], [0.0, 6.0]))
    jac = s.simulate(5.0, h, algorithm="jacobi", record=["string.bit.speed", "ctrl.motor_torque"])
    n = min(len(res), len(jac.time))
    assert n > 300
    assert np.allclose(res["bit.speed"][:n], jac["string.bit.speed"][:n], rtol=1e-11, atol=1e-9)
    assert np.ptp(res["bit.speed"]) > 3.0


def typed_chain(test_fmu):
    """Two FMI 2 test FMUs connected by a Real, an Integer and a Boolean, with start values and a constant input."""
    s = cosim.System()
    s.add_fmu("a", test_fmu("types2"), {"r_in": 1.0, "gain": 0.5})
    s.add_fmu("b", test_fmu("types2"), {"i_in": 3})
    s.connect("a.r_out", "b.r_in")
    s.connect("b.i_out", "a.i_in")
    s.connect("a.b_out", "b.b_in")
    s.set_input("a.b_in", True)
    return s


def test_a_typed_system_exported_as_ssp_runs_in_fmpys_ssp_master_as_our_jacobi(tmp_path, test_fmu):
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import read_ssv

    path = cosim_ssp.export_system(typed_chain(test_fmu), tmp_path / "typed.ssp", stop_time=1.0)
    rows = simulate_ssp(str(path), stop_time=1.0, step_size=0.1,
                        parameter_set=read_ssv(str(path), resource="resources/parameters.ssv"))
    ours = typed_chain(test_fmu).simulate(1.0, 0.1, algorithm="jacobi")
    n = min(len(rows), ours.samples - 1)  # fmpy's SSP master may make one more whole step than asked
    assert n == 10
    for name in ("a.r_out", "b.r_out", "a.i_out", "b.i_out", "b.b_out"):
        # fmpy's rows: stamped with the start of each step, values at its end; its steps are exactly h where
        # ours are t_(k+1) - t_k from t_k = k·h (as fmpy's simulate_fmu), a last-bit difference of the Reals;
        # its connectors start at 0 where ours start at the outputs' initial values: from the second row on
        np.testing.assert_allclose(np.asarray(rows[name][1:n], dtype=float), ours[name][2:n + 1], rtol=1e-14,
                                   atol=0, err_msg=name)


def test_what_an_ssp_cannot_hold_is_refused_by_name(tmp_path, test_fmu):
    s = typed_chain(test_fmu)
    s.add_controller("ctrl", lambda t, m: 0.0)
    with pytest.raises(ValueError, match="SSP export: component ctrl is a Python controller"):
        cosim_ssp.export_system(s, tmp_path / "x.ssp", stop_time=1.0)
    s = cosim.System()
    s.add_fmu("b", test_fmu("types3"))
    s.add_fmu("a", test_fmu("types2"))
    s.connect("b.f32_out", "a.r_in")
    with pytest.raises(ValueError, match=r"SSP export: b.f32_out is Float32, which SSP 1.0 has no connector type for"):
        cosim_ssp.export_system(s, tmp_path / "x.ssp", stop_time=1.0)
    s = cosim.System()
    s.add_fmu("a", test_fmu("types2"))
    s.add_fmu("b", test_fmu("types2"))
    s.connect("a.i_out", "b.r_in")
    with pytest.raises(ValueError, match=r"connection a.i_out → b.r_in converts Integer to Real"):
        cosim_ssp.export_system(s, tmp_path / "x.ssp", stop_time=1.0)
    s.connections.clear()
    s.set_input("a.r_in", ([0, 1], [0, 1]))
    with pytest.raises(ValueError, match=r"input a.r_in varies in time"):
        cosim_ssp.export_system(s, tmp_path / "x.ssp", stop_time=1.0)


def typed_fmi3_chain(test_fmu):
    """Two FMI 3 test FMUs connected by a Float64, an Int32, a Boolean and a Float32, with a constant input."""
    s = cosim.System()
    s.add_fmu("a", test_fmu("types3"), {"f64_in": 1.0, "gain": 0.5, "f32_in": 0.1})
    s.add_fmu("b", test_fmu("types3"), {"i32_in": 3})
    s.connect("a.f64_out", "b.f64_in")
    s.connect("b.i32_out", "a.i32_in")
    s.connect("a.bool_out", "b.bool_in")
    s.connect("a.f32_out", "b.f32_in")
    s.set_input("a.u8_in", 7)
    return s


def test_a_typed_system_exported_as_a_container_equals_our_jacobi(tmp_path, test_fmu):
    from fmpy import simulate_fmu

    from drillstring.cosim import container

    path = container.export_system(typed_fmi3_chain(test_fmu), tmp_path / "typed.fmu", step=0.1)
    rows = simulate_fmu(str(path), stop_time=1.0, output_interval=0.1)
    ours = typed_fmi3_chain(test_fmu).simulate(1.0, 0.1, algorithm="jacobi")
    names = [n for n in rows.dtype.names if n != "time"]
    assert "b.f32_out" in names and "a.u64_out" in names and "a.arr_out" not in names  # arrays are not exposed
    np.testing.assert_array_equal(rows["time"], ours.time)
    for name in names:  # the container's steps are exactly h, ours t_(k+1) - t_k: a last-bit difference at most
        np.testing.assert_allclose(np.asarray(rows[name], dtype=float), ours[name], rtol=1e-14, atol=0, err_msg=name)
    assert ours["b.f32_out"][-1] == float(np.float32(3) * np.float32(3) * np.float32(0.1))


def test_what_a_container_cannot_hold_is_refused_by_name(tmp_path, test_fmu):
    from drillstring.cosim import container

    s = typed_fmi3_chain(test_fmu)
    s.add_controller("ctrl", lambda t, m: 0.0)
    with pytest.raises(ValueError, match="container export: component ctrl is a Python controller"):
        container.export_system(s, tmp_path / "x.fmu", step=0.1)
    s = cosim.System()
    s.add_fmu("a", test_fmu("types3"), {"arr_in": [1.0, 2.0, 3.0]})
    s.add_fmu("b", test_fmu("types3"))
    with pytest.raises(ValueError, match=r"container export: a.arr_in \(Float64\[3\]\) has a value given"):
        container.export_system(s, tmp_path / "x.fmu", step=0.1)
    s = cosim.System()
    s.add_fmu("a", test_fmu("types3"))
    s.add_fmu("b", test_fmu("types3"))
    s.connect("a.i16_out", "b.f64_in")
    with pytest.raises(ValueError, match=r"connection a.i16_out → b.f64_in converts Int16 to Float64"):
        container.export_system(s, tmp_path / "x.fmu", step=0.1)
