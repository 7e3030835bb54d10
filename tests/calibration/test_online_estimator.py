"""Online estimation: a step in the dynamic friction half-way through a 10-minute 10 Hz record is tracked."""

import time

import numpy as np
import pytest

import drillstring as ds
from drillstring.estimation import OnlineEstimator
from tests.helpers.rig_records import MU_D, RPM, truth_case

STEP_AT, AFTER = 300.0, 0.27  # μ_d steps from 0.225 to 0.27 (a new formation) at 300 s


def stepped_record(rate=10.0, noise=0.01, seed=3):
    """Truth at 120 RPM with μ_d stepping at STEP_AT, sampled at ``rate`` with relative torque noise."""
    case = truth_case([0, 15, 600], [0, 120, 120])
    sim = ds.Simulator(case.parameters)
    t = np.arange(1.0, 600.0 + 1e-9, 1.0 / rate)
    speed, torque = np.empty(t.size), np.empty(t.size)
    for i, ti in enumerate(t):
        if sim.time < STEP_AT <= ti:
            sim.advance_to(STEP_AT)
            state = sim.get_state()
            sim = ds.Simulator({**case.parameters, MU_D: AFTER})
            sim.set_state(state)
        sim.set_input("topdrive.speed_command", float(np.interp(ti, [0, 15], [0, 120 * RPM])))
        sim.advance_to(ti)
        speed[i], torque[i] = sim.get("topdrive.speed"), sim.get("topdrive.torque")
    rng = np.random.default_rng(seed)
    return case, t, speed, torque * (1 + noise * rng.standard_normal(t.size))


@pytest.fixture(scope="module")
def tracked():
    case, t, speed, torque = stepped_record()
    est = OnlineEstimator(case, [MU_D], initial={MU_D: 0.2}, members=12, window=5.0, seed=1)
    start = time.perf_counter()
    for ti, w, q in zip(t, speed, torque):
        est.update(ti, {"topdrive.speed": w, "topdrive.torque": q})
    return est, time.perf_counter() - start, t[-1]


def test_a_friction_step_is_tracked_within_30_s_with_the_truth_inside_the_uncertainty(tracked):
    est, _, _ = tracked
    times = np.array([h.time for h in est.history])
    mean = np.array([h.mean[MU_D] for h in est.history])
    sigma = np.array([h.sigma[MU_D] for h in est.history])
    before = (times > 100.0) & (times < STEP_AT)
    after = times > STEP_AT + 30.0
    assert np.all(np.abs(mean[before] - 0.225) < 0.03 * 0.225)
    assert np.all(np.abs(mean[after] - AFTER) < 0.03 * AFTER)
    # the truth lies within 3 sigma of nearly every estimate once the filter has converged
    inside = np.abs(mean - np.where(times < STEP_AT, 0.225, AFTER)) <= 3 * sigma
    assert inside[before].mean() > 0.9 and inside[after].mean() > 0.9


def test_a_10_hz_stream_is_processed_at_least_10_times_faster_than_real_time(tracked):
    _, wall, duration = tracked
    assert wall < duration / 10.0


def test_bad_estimator_arguments_are_named():
    case = truth_case([0, 15, 60], [0, 120, 120])
    with pytest.raises(ValueError, match=r"estimate: solver.cell_length cannot be estimated online"):
        OnlineEstimator(case, ["solver.cell_length"])
    with pytest.raises(ValueError, match=r"unknown parameter"):
        OnlineEstimator(case, ["side_friction.dynamic"])
    with pytest.raises(ValueError, match=r"members: must be an integer >= 2"):
        OnlineEstimator(case, [MU_D], members=1)
    est = OnlineEstimator(case, [MU_D], members=2)
    est.update(1.0, {"topdrive.speed": 1.0})
    with pytest.raises(ValueError, match=r"t: 0.5 s is before the last update"):
        est.update(0.5, {"topdrive.torque": 1.0})
    with pytest.raises(ValueError, match=r"only topdrive.speed and topdrive.torque are used"):
        est.update(2.0, {"hook.load": 1.0})
