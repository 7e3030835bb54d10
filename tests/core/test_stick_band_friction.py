"""side_friction.model 1, the stick band of seeds 000/001: set-valued in [−F_c, F_c] while |ω| ≤ ω_c (the node
sticks when the net torque fits, else slides against F_c), F_d beyond; model 0 the static → dynamic ramp.

Checked here through the public interfaces: the variable table, exact stick, model 0 unchanged and both models
equal without a band, first-order convergence of the first stick-slip cycle for both models, the off-bottom
example under both laws, and the FMU taking the parameter from the table.
"""
from __future__ import annotations

import numpy as np
import pytest

import drillstring
from drillstring import _core
from tests.helpers.physics import SALDIVAR_MONDIE

RPM40 = 40.0 * 2.0 * np.pi / 60.0
OFF_BOTTOM = {  # examples/off_bottom_aarsnes_shor.toml
    "topdrive.mode": 1, "bit.model": 0, "pipe.length": 2100.0, "pipe.outer_diameter": 0.127,
    "pipe.inner_diameter": 0.10861, "bha.length": 400.0, "bha.outer_diameter": 0.2032, "bha.inner_diameter": 0.0714,
    "material.density": 7850.0, "material.shear_modulus": 79.3e9, "mud.density": 1200.0,
    "well.inclination": 1.2217304763960306, "side_friction.static_coefficient": 0.45,
    "side_friction.dynamic_coefficient": 0.225, "side_friction.transition_speed": 0.5, "damping.viscous": 0.005,
    "bit.inertia": 50.0, "solver.cell_length": 10.0,
}
RAMP = {"topdrive.speed_command": ([0.0, 10.0], [0.0, RPM40])}


def run(params, t_end, interval=0.01, inputs=RAMP):
    return _core.Core(params).run(t_end, interval, inputs)


def test_the_parameter_is_in_the_table_with_its_range():
    row = next(v for v in _core.variable_table() if v["name"] == "side_friction.model")
    assert row["causality"] == "parameter" and row["type"] == "Integer" and int(row["start"]) == 0
    with pytest.raises(ValueError, match=r"side_friction.model.*\[0, 1\]"):
        _core.Core({"side_friction.model": 2})


def test_model_0_is_the_default_and_both_models_agree_without_a_band():
    base = run(OFF_BOTTOM, 20.0)
    explicit = run({**OFF_BOTTOM, "side_friction.model": 0}, 20.0)
    for name in ("bit.speed", "topdrive.torque", "side_friction.torque"):
        assert np.array_equal(base[name], explicit[name]), name
    no_band = {**OFF_BOTTOM, "side_friction.transition_speed": 0.0}
    a, b = run(no_band, 20.0), run({**no_band, "side_friction.model": 1}, 20.0)
    for name in ("bit.speed", "topdrive.torque"):
        assert np.array_equal(a[name], b[name]), name
    banded = run({**OFF_BOTTOM, "side_friction.model": 1}, 20.0)
    assert not np.array_equal(base["bit.speed"], banded["bit.speed"])  # the parameter reaches the core


def test_torque_below_breakaway_never_moves_the_bit_under_the_stick_band():
    # A top-drive motor torque below the side friction's total static capacity: the torque wave is held
    # inside the string; with the stick band the bit stays exactly at rest.
    params = {"topdrive.mode": 0, "topdrive.inertia": 1000.0, "well.inclination": 0.5, "side_friction.model": 1,
              "side_friction.static_coefficient": 0.3, "side_friction.dynamic_coefficient": 0.2,
              "side_friction.transition_speed": 0.5}
    core = _core.Core(params)
    capacity = core.grid()["total_static_capacity"]
    res = core.run(20.0, 0.01, {"topdrive.motor_torque": 0.3 * capacity})
    assert np.all(res["bit.speed"] == 0.0)
    assert res["topdrive.speed"][-1] == 0.0  # the string comes to rest exactly


def limit_cycle(model, cell):
    """Period and surface-torque amplitude of the regular stick-slip cycle of the Saldivar–Mondié string (bit
    friction, viscous top) in an inclined well with side friction."""
    params = {**SALDIVAR_MONDIE, "well.inclination": 0.3, "side_friction.static_coefficient": 0.3,
              "side_friction.dynamic_coefficient": 0.2, "side_friction.transition_speed": 0.5,
              "side_friction.model": model, "solver.cell_length": cell}
    res = run(params, 40.0, interval=0.001, inputs={"topdrive.speed_command": 10.0, "bit.weight_on_bit": 97347.0})
    t, w, tau = np.asarray(res["time"]), np.asarray(res["bit.speed"]), np.asarray(res["topdrive.torque"])
    m = t > 15.0
    stuck = w[m] == 0.0
    onsets = t[m][np.nonzero(stuck[:-1] & ~stuck[1:])[0]]
    return np.mean(np.diff(onsets)), 0.5 * (tau[m].max() - tau[m].min())


@pytest.mark.parametrize("model", [0, 1])
def test_stick_slip_period_and_torque_amplitude_converge_at_first_order(model):
    cells = [20.0, 10.0, 5.0, 2.5]
    runs = [limit_cycle(model, h) for h in cells]
    ref = limit_cycle(model, 0.625)
    for k, what in ((0, "period"), (1, "torque amplitude")):
        errors = [abs(r[k] - ref[k]) for r in runs]
        assert all(b < a for a, b in zip(errors, errors[1:])), (what, errors)
        # first order: e(h) ≈ C·(h − h_ref), so about 10 from 20 m to 2.5 m
        assert errors[0] / errors[-1] > 5.0, (what, errors)
        assert errors[-1] < 1e-3 * abs(ref[k]), (what, errors)


def stick_slip_statistics(params, t_end=120.0):
    res = run(params, t_end)
    t = np.asarray(res["time"])
    m = t >= 60.0
    w, tau = np.asarray(res["bit.speed"])[m], np.asarray(res["topdrive.torque"])[m]
    stuck = w == 0.0
    starts = np.nonzero(stuck[:-1] & ~stuck[1:])[0]  # slip onsets
    period = np.mean(np.diff(t[m][starts])) if len(starts) > 2 else np.nan
    return {"period": period, "stuck": stuck.mean(), "torque_amplitude": 0.5 * (tau.max() - tau.min()),
            "peak_bit_speed": w.max()}


def test_off_bottom_example_sticks_and_slips_under_both_laws():
    ramp = stick_slip_statistics(OFF_BOTTOM)
    band = stick_slip_statistics({**OFF_BOTTOM, "side_friction.model": 1})
    for s in (ramp, band):
        assert 0.2 < s["stuck"] < 0.9 and np.isfinite(s["period"]), s
    # The band holds the static friction up to ω_c instead of letting it fall from break-away on: a slipping
    # string is braked harder at low speed, sticks for longer and stores more twist per cycle.
    assert band["stuck"] > ramp["stuck"]
    assert band["torque_amplitude"] > ramp["torque_amplitude"]


def test_fmu_takes_the_stick_band_from_the_variable_table(fmu_files):
    from fmpy import read_model_description, simulate_fmu

    fmu = fmu_files[2]
    names = {v.name for v in read_model_description(str(fmu)).modelVariables}
    assert "side_friction.model" in names
    params = {**OFF_BOTTOM, "side_friction.model": 1}
    res = simulate_fmu(str(fmu), start_values={**params, "topdrive.speed_command": RPM40}, stop_time=15.0,
                       output_interval=0.01, output=["bit.speed"])
    ref = drillstring.simulate(params, t_end=15.0, output_interval=0.01, inputs={"topdrive.speed_command": RPM40})
    assert np.max(np.abs(res["bit.speed"] - ref["bit.speed"])) <= 1e-11 * np.max(np.abs(ref["bit.speed"]))
    ramp = drillstring.simulate(OFF_BOTTOM, t_end=15.0, output_interval=0.01, inputs={"topdrive.speed_command": RPM40})
    assert not np.allclose(res["bit.speed"], ramp["bit.speed"])


def test_case_files_take_the_parameter(tmp_path, examples_dir):
    text = (examples_dir / "off_bottom_aarsnes_shor.toml").read_text()
    text = text.replace('"solver.cell_length" = 10.0', '"solver.cell_length" = 10.0\n"side_friction.model" = 1')
    path = tmp_path / "band.toml"
    path.write_text(text)
    case = drillstring.load_case(path)
    assert case.parameters["side_friction.model"] == 1
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace('"side_friction.model" = 1', '"side_friction.model" = 3'))
    with pytest.raises(ValueError, match="side_friction.model"):
        drillstring.simulate(drillstring.load_case(bad).parameters, t_end=0.1)
