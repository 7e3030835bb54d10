"""Simulator: stepping agrees with simulate; state copy, restore and serialisation round trip."""

import copy

import numpy as np
import pytest

import drillstring as ds


def test_stepping_equals_simulate_at_step_times(stick_slip_params):
    inputs = {"topdrive.speed_command": 5.0, "bit.weight_on_bit": 97347.0}
    sim = ds.Simulator(stick_slip_params)
    k = 7  # sample every 7 steps: sample times fall on step times, so no interpolation
    res = ds.simulate(stick_slip_params, t_end=300 * k * sim.dt, output_interval=k * sim.dt, inputs=inputs)
    sim.set_inputs(inputs)
    rows = [sim.outputs()]
    for _ in range(len(res.time) - 1):
        sim.step(k)
        rows.append(sim.outputs())
    assert sim.time == pytest.approx(res.time[-1])
    for name in ds.output_names():
        np.testing.assert_allclose([r[name] for r in rows], res[name], rtol=1e-12, atol=1e-9, err_msg=name)
    assert ds.metrics.stuck_fraction(res["bit.speed"]) > 0.1, "the case should stick and slip"


def test_schedules_are_evaluated_at_the_end_of_each_step(stick_slip_params):
    times, values = [0.0, 1.0], [0.0, 5.0]
    sim = ds.Simulator(stick_slip_params)
    n = int(1.5 / sim.dt)
    res = ds.simulate(stick_slip_params, t_end=n * sim.dt, output_interval=sim.dt,
                      inputs={"topdrive.speed_command": (times, values)})
    speeds = [sim["topdrive.speed"]]
    for _ in range(n):
        sim.set_input("topdrive.speed_command", float(np.interp(sim.time + sim.dt, times, values)))
        sim.step()
        speeds.append(sim["topdrive.speed"])
    np.testing.assert_allclose(speeds, res["topdrive.speed"][: n + 1], rtol=1e-12, atol=1e-12)


def test_advance_to_takes_whole_steps():
    sim = ds.Simulator({"topdrive.mode": 1}, start_time=2.0)
    assert sim.time == 2.0 and sim.step_count == 0
    taken = sim.advance_to(2.0 + 10.5 * sim.dt)
    assert taken == 10 == sim.step_count
    assert sim.time == pytest.approx(2.0 + 10 * sim.dt)
    assert sim.advance_to(sim.time) == 0


def _drive(sim, steps=400):
    sim.set_inputs({"topdrive.speed_command": 5.0, "bit.weight_on_bit": 97347.0})
    sim.step(steps)


def test_state_restore_reproduces_the_future(stick_slip_params):
    sim = ds.Simulator(stick_slip_params)
    _drive(sim)
    state = sim.get_state()
    t1 = sim.time
    sim.step(500)
    later = sim.outputs()
    sim.set_state(state)
    assert sim.time == t1
    sim.step(500)
    assert sim.outputs() == later  # deterministic: bit-for-bit the same


def test_serialized_state_round_trips_into_another_simulator(stick_slip_params):
    sim = ds.Simulator(stick_slip_params)
    _drive(sim)
    blob = sim.serialize_state()
    assert isinstance(blob, bytes) and len(blob) > 0
    other = ds.Simulator(stick_slip_params)
    other.deserialize_state(blob)
    assert other.time == sim.time and other.step_count == sim.step_count
    assert other["topdrive.speed_command"] == 5.0  # held inputs are part of the state
    sim.step(300)
    other.step(300)
    assert other.outputs() == sim.outputs()
    with pytest.raises(ValueError):
        other.deserialize_state(blob[:10])
    with pytest.raises(ValueError):
        ds.Simulator({**stick_slip_params, "pipe.length": 500.0}).set_state(sim.get_state())


def test_copy_is_independent(stick_slip_params):
    sim = ds.Simulator(stick_slip_params)
    _drive(sim)
    twin = sim.copy()
    assert copy.deepcopy(sim).outputs() == twin.outputs() == sim.outputs()
    twin.set_input("bit.weight_on_bit", 0.0)
    twin.step(200)
    assert sim.step_count == twin.step_count - 200
    assert sim["bit.weight_on_bit"] == 97347.0
    sim.step(200)
    assert sim.outputs() != twin.outputs()


def test_reading_the_simulator(stick_slip_params):
    sim = ds.Simulator(stick_slip_params)
    assert sim.parameters["pipe.length"] == 1000.0
    assert sim["pipe.length"] == 1000.0  # parameters are readable by name too
    assert set(sim.inputs()) == set(ds.input_names())
    assert set(sim.outputs()) == set(ds.output_names())
    grid = sim.grid
    assert grid["segments"] == 40 and grid["dt"] == sim.dt
    prof = sim.profile()
    assert prof["speed"].shape == prof["depth"].shape == (41,)
