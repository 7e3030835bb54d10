"""Calibration on synthetic records: what a record can and cannot tell about the friction coefficients.

Start-up and steady plateaus fix the dynamic coefficient μ_d (the plateau torque is μ_d times the side
force) but carry almost nothing on the static μ_s; the calibrator must say so rather than report the
value it stopped at.
"""

import json

import numpy as np
import pytest

import drillstring as ds
from tests.helpers.rig_records import DAMPING, MU_D, MU_S, record

TRUE = {MU_S: 0.45, MU_D: 0.225}
STICK_BAND_TRUE = {MU_S: 0.45, MU_D: 0.225, DAMPING: 0.1}


def test_plateaus_fix_mu_d_within_3_percent_and_leave_mu_s_not_identified():
    case, rig = record("plateaus")
    res = ds.calibrate(case, rig, fit=[MU_S, MU_D], window=(0.0, 110.0), initial={MU_S: 0.38, MU_D: 0.27}, serial=True)
    assert res.values[MU_D] == pytest.approx(TRUE[MU_D], rel=0.03)
    assert res.identified(MU_D) and res.relative_sigma(MU_D) < 0.01
    assert not res.identified(MU_S) and res.not_identified == [MU_S]
    assert res.relative_sigma(MU_S) > 10 * res.relative_sigma(MU_D)
    assert res.cost < 1e-2 * res.initial_cost


def test_plateaus_without_the_start_up_say_nothing_on_mu_s():
    case, rig = record("plateaus")
    res = ds.calibrate(case, rig, fit=[MU_S, MU_D], window=(30.0, 110.0), initial={MU_S: 0.38, MU_D: 0.27},
                       serial=True, profile_points=0)
    assert res.values[MU_D] == pytest.approx(TRUE[MU_D], rel=0.03)
    assert not res.identified(MU_S) and res.relative_sigma(MU_S) > 0.2


def test_stick_band_record_fixes_mu_s_mu_d_and_damping_and_its_plateaus_alone_leave_mu_s_open():
    # The seeds' stick-band law (side_friction.model 1): 5 Hz surface RPM and torque with the record's
    # defects, from start values 16 % low in mu_s, 20 % high in mu_d and 30 % low in k_t. The steady
    # plateaus at 240 and 120 RPM fix mu_d and the damping; the stick-slip at 30 RPM, whose break-away
    # torque and slip trough are nearly direct measurements of mu_s and (with mu_d) of k_t, fixes mu_s.
    case, rig = record("stick_band")
    fit = [MU_S, MU_D, DAMPING]
    start = {MU_S: 0.38, MU_D: 0.27, DAMPING: 0.07}
    full = ds.calibrate(case, rig, fit=fit, window=(0.0, 450.0), initial=start, serial=True, profile_points=0)
    assert full.method == "staged" and any(k.endswith("| breakaway") for k in full.residuals)
    for name, tol in ((MU_S, 0.03), (MU_D, 0.03), (DAMPING, 0.2)):
        assert full.values[name] == pytest.approx(STICK_BAND_TRUE[name], rel=tol), name
        assert abs(full.values[name] - STICK_BAND_TRUE[name]) <= 2.0 * full.sigma[name], name  # σ covers the truth
    assert full.identified(MU_S) and full.identified(MU_D)
    # The same record up to the end of its plateaus (the start-up, 120, 240 and 120 RPM): mu_d as well,
    # but nothing that says which mu_s it was
    plateaus = ds.calibrate(case, rig, fit=[MU_S, MU_D], window=(0.0, 130.0), initial={MU_S: 0.38, MU_D: 0.27},
                            serial=True)
    assert plateaus.method == "least_squares"
    assert plateaus.values[MU_D] == pytest.approx(STICK_BAND_TRUE[MU_D], rel=0.03) and plateaus.identified(MU_D)
    assert not plateaus.identified(MU_S)
    assert abs(plateaus.values[MU_S] - STICK_BAND_TRUE[MU_S]) <= 2.0 * plateaus.sigma[MU_S]
    assert plateaus.relative_sigma(MU_S) > 3.0 * full.relative_sigma(MU_S)


def test_stick_slip_record_fits_mu_d_and_reports_an_honest_mu_s_uncertainty():
    # Under the ramp law (side_friction.model 0) the stick-slip features at 40 RPM scatter like a chaotic
    # system's: the misfit is rough in μ_s, and runs at the fit that differ only in their realisation
    # differ in misfit. The calibrator must not claim more than the record holds: the reported 2-sigma
    # ranges cover the truth, and μ_s, which the fit misses by several percent, is not called identified.
    case, rig = record("stick_slip")
    res = ds.calibrate(case, rig, fit=[MU_S, MU_D], window=(0.0, 300.0), target=["topdrive.torque", "bit.speed"],
                       initial={MU_S: 0.40, MU_D: 0.25}, serial=True)
    assert res.values[MU_D] == pytest.approx(TRUE[MU_D], rel=0.03)
    for name in (MU_S, MU_D):
        assert abs(res.values[name] - TRUE[name]) <= 2.0 * res.sigma[name], name
    assert not res.identified(MU_S)
    assert any("stuck_fraction" in k for k in res.residuals)  # the downhole channel is used


def test_outputs_json_and_a_fitted_case_that_runs(tmp_path):
    case, rig = record("plateaus")
    res = ds.calibrate(case, rig, fit=[MU_D], window=(30.0, 110.0), initial={MU_D: 0.25}, serial=True,
                       profile_points=3)
    files = res.write(tmp_path)
    assert {"json", "case", "fit", "misfit"} <= set(files)
    doc = json.loads((tmp_path / "calibration.json").read_text())
    entry = doc["fitted"][MU_D]
    assert entry["value"] == pytest.approx(res.values[MU_D]) and entry["unit"] == "1" and entry["identified"]
    assert doc["evaluations"] == res.evaluations == len(doc["history"]) and doc["misfit"]["cost"] >= 0.0
    fitted = ds.load_case(tmp_path / "fitted_case.toml")
    assert fitted.parameters[MU_D] == pytest.approx(res.values[MU_D], rel=1e-12)
    assert fitted.parameters[MU_S] == case.parameters[MU_S]  # not fitted, kept
    assert np.isfinite(fitted.run().summary()["surface_torque_mean"])


def test_any_real_parameter_can_be_fitted_by_name():
    case, rig = record("plateaus")
    res = ds.calibrate(case, rig, fit=DAMPING, window=(30.0, 110.0), initial={DAMPING: 0.2}, serial=True,
                       profile_points=0, max_evaluations=30)
    assert res.values[DAMPING] == pytest.approx(0.1, rel=0.2)


def test_trace_objective_on_the_first_plateau_after_a_start_up():
    # Point by point is well posed on the plateau: steady rotation, no phase to lose. Not over the start-up
    # itself: while the top turns slower than ω_c the nodes near it creep, each sticking and slipping on the
    # ramp's velocity-weakening branch, and that creep is chaotic (a change of μ_d by 4e-5 of itself moves
    # the surface torque by 1 kN·m within 2 s). Over 0–40 s the misfit is rough, 200–1,350 without a trend
    # for μ_d from 0.220 to 0.235, and the fit ends in whichever dip it reaches. The run still starts at 0.
    case, rig = record("plateaus")
    res = ds.calibrate(case, rig, fit=MU_D, window=(20.0, 70.0), objective="trace", initial={MU_D: 0.26},
                       serial=True, profile_points=0, max_evaluations=30)
    assert res.values[MU_D] == pytest.approx(TRUE[MU_D], rel=0.01)
    assert all(" | trace | " in k for k in res.residuals)


def test_candidates_run_on_a_dask_local_cluster():
    case, rig = record("plateaus")
    kw = dict(fit=MU_D, window=(30.0, 110.0), initial={MU_D: 0.25}, profile_points=0, max_evaluations=12)
    serial = ds.calibrate(case, rig, serial=True, **kw)
    parallel = ds.calibrate(case, rig, workers=2, **kw)
    assert parallel.values[MU_D] == serial.values[MU_D] and parallel.evaluations == serial.evaluations


@pytest.mark.parametrize("kwargs, message", [
    ({"fit": "bit.model"}, r"fit: bit.model is an integer switch"),
    ({"fit": "topdrive.torque"}, r"'topdrive.torque' is an output, not a parameter"),
    ({"fit": "side_friction.dynamic_coefficent"}, r"unknown parameter .*did you mean"),
    ({"fit": MU_D, "bounds": {MU_D: (0.3, 0.1)}}, r"bounds: side_friction.dynamic_coefficient needs lower < upper"),
    ({"fit": MU_D, "bounds": {MU_D: (-1.0, 0.5)}}, r"leaves its allowed range"),
    ({"fit": MU_D, "initial": {MU_D: 0.0}}, r"give a non-zero start value"),
    ({"fit": MU_D, "objective": "phase"}, r"objective: must be one of features, trace"),
    ({"fit": MU_D, "method": "newton"}, r"method: must be one of auto, least_squares, global, staged"),
    ({"fit": MU_D, "realisations": 0}, r"realisations: must be an integer >= 1"),
    ({"fit": MU_D, "target": "bit.torque"}, r"target: the data has no channel 'bit.torque'"),
    ({"fit": MU_D, "window": (0.0, 5.0)}, r"no start-up and no constant-speed plateau|start-up"),
])
def test_bad_calibration_arguments_are_named(kwargs, message):
    case, rig = record("plateaus")
    kwargs = {"serial": True, **kwargs}
    if "window" in kwargs and kwargs["window"] == (0.0, 5.0):
        with pytest.raises(ValueError, match=message):
            ds.calibrate(case, rig.window(2.0, 110.0), **kwargs)  # the record starts mid start-up
        return
    with pytest.raises(ValueError, match=message):
        ds.calibrate(case, rig, **kwargs)
