"""Bounded work, clear errors for absurd values, Ctrl-C, and the thread model of one Simulator
(docs/python-api.md "Threads" and "Limits"): a target that would take years is refused at once with the
estimate, a run can be interrupted and leaves a consistent state, one Simulator shared by threads never
crashes the interpreter, and simulate() lets other threads run."""

from __future__ import annotations

import math
import os
import signal
import threading
import time

import numpy as np
import pytest

import drillstring as ds

SHORT = {"pipe.length": 1000.0, "bha.length": 100.0, "topdrive.mode": 1}


def test_advance_to_a_time_that_would_take_years_is_refused_with_the_estimate():
    sim = ds.Simulator()
    for _ in range(2):  # fresh, then after one step (the endless loop of before)
        t0 = time.perf_counter()
        with pytest.raises(ValueError, match=r"advance_to\(1e\+300\): .* cell updates .* more than the limit of 1e\+12"):
            sim.advance_to(1e300)
        assert time.perf_counter() - t0 < 1.0
        sim.step(1)
    assert sim.step_count == 2  # the refusals did nothing


def test_step_and_simulate_beyond_the_work_limit_are_refused_at_once():
    sim = ds.Simulator()
    with pytest.raises(ValueError, match=r"step\(n\): .* more than the limit"):
        sim.step(10**15)
    t0 = time.perf_counter()
    with pytest.raises(ValueError, match=r"t_end = 1e\+12: .* cell updates"):
        ds.simulate({}, t_end=1e12, output_interval=1e6)
    assert time.perf_counter() - t0 < 1.0


def test_an_integer_too_large_for_a_float_and_a_non_list_of_sections_are_value_errors_naming_them():
    with pytest.raises(ValueError, match="pipe.length: the value is too large"):
        ds.Simulator({"pipe.length": 10**400})
    with pytest.raises(ValueError, match="t_end: the value is too large"):
        ds.simulate({}, t_end=10**400)
    with pytest.raises(ValueError, match="sections: must be a list"):
        ds.Simulator(sections=5)
    with pytest.raises(ValueError, match="sections: must be a list"):
        ds.simulate({}, t_end=0.1, sections=5)


def interrupt_soon(delay=0.3):
    t = threading.Timer(delay, os.kill, (os.getpid(), signal.SIGINT))
    t.start()
    return t


def test_ctrl_c_interrupts_a_long_step_and_leaves_a_consistent_state():
    sim = ds.Simulator(SHORT)
    sim.set_input("topdrive.speed_command", 5.0)
    timer = interrupt_soon()
    t0 = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        sim.step(10**9)  # minutes of work
    timer.join()
    assert time.perf_counter() - t0 < 20.0
    n = sim.step_count
    assert 0 < n < 10**9
    assert sim.time == pytest.approx(n * sim.dt, rel=1e-12)
    # the state is a whole step: a copy continues exactly like the original
    other = sim.copy()
    sim.step(10)
    other.step(10)
    assert sim.outputs() == other.outputs() and all(math.isfinite(v) for v in sim.outputs().values())


def test_ctrl_c_interrupts_simulate():
    timer = interrupt_soon()
    t0 = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        ds.simulate(SHORT, t_end=1e5, output_interval=1.0, inputs={"topdrive.speed_command": 5.0})
    timer.join()
    assert time.perf_counter() - t0 < 20.0


def test_one_simulator_stepped_and_reset_from_two_threads_does_not_crash():
    sim = ds.Simulator(SHORT)
    sim.set_input("topdrive.speed_command", 5.0)
    errors = []

    def stepper():
        try:
            for _ in range(200):
                sim.step(50)
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=stepper) for _ in range(2)]
    for t in threads:
        t.start()
    for _ in range(200):
        sim.reset()
        sim.outputs()
        sim.get_state()
    for t in threads:
        t.join()
    assert not errors
    assert all(math.isfinite(v) for v in sim.outputs().values())


def test_two_threads_stepping_one_simulator_take_turns_and_lose_no_step():
    sim = ds.Simulator(SHORT)
    ref = ds.Simulator(SHORT)

    def stepper():
        for _ in range(100):
            sim.step(20)

    threads = [threading.Thread(target=stepper) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    ref.step(4000)
    assert sim.step_count == 4000
    assert sim.outputs() == ref.outputs()


def test_simulate_releases_the_gil():
    """While simulate() runs in a thread, the main thread keeps running Python: the longest pause it sees is
    a small part of the run (with the GIL held, it would be the whole run)."""
    params = {**SHORT, "solver.cell_length": 1.0}
    done = threading.Event()
    wall = []

    def worker():
        t0 = time.perf_counter()
        ds.simulate(params, t_end=60.0, output_interval=0.1, inputs={"topdrive.speed_command": 5.0})
        wall.append(time.perf_counter() - t0)
        done.set()

    th = threading.Thread(target=worker)
    th.start()
    last, longest, ticks = time.perf_counter(), 0.0, 0
    while not done.is_set():
        now = time.perf_counter()
        longest, last, ticks = max(longest, now - last), now, ticks + 1
    th.join()
    assert wall[0] > 0.2, "the run is too short to tell"
    assert longest < 0.5 * wall[0], (longest, wall[0], ticks)


def test_a_state_from_another_thread_restores_bit_for_bit():
    sim = ds.Simulator(SHORT)
    sim.set_input("topdrive.speed_command", 5.0)
    sim.step(100)
    state = [None]
    th = threading.Thread(target=lambda: state.__setitem__(0, sim.get_state()))
    th.start()
    th.join()
    a = sim.copy()
    a.step(10)
    sim.set_state(state[0])
    sim.step(10)
    assert np.array_equal(list(a.outputs().values()), list(sim.outputs().values()))


@pytest.mark.parametrize("axial", [0, 1])
def test_a_tiny_cell_length_is_refused_with_the_memory_estimate_before_anything_is_allocated(axial):
    t0 = time.perf_counter()
    with pytest.raises(ValueError, match=r"solver.cell_length: .* GiB .* more than the limit of 2 GiB per "
                                         r"simulator; must be at least about"):
        ds.Simulator({"pipe.length": 2200.0, "solver.cell_length": 0.00013, "axial.enabled": axial})
    assert time.perf_counter() - t0 < 1.0
    ds.Simulator({"pipe.length": 2200.0, "solver.cell_length": 0.05, "axial.enabled": axial})  # fits


def test_state_bytes_with_a_forged_step_count_or_start_time_are_refused_and_the_simulator_keeps_its_state():
    import struct

    sim = ds.Simulator(SHORT)
    sim.step(10)
    raw = sim.serialize_state()  # magic (8), format (u32), grid key (u64), step (i64), start time (f64), ...
    before = sim.outputs()
    for offset, fmt, value, match in ((20, "<q", -5, "step count"), (20, "<q", 2**62, "step count"),
                                      (28, "<d", float("nan"), "start time")):
        b = bytearray(raw)
        struct.pack_into(fmt, b, offset, value)
        with pytest.raises(ValueError, match=match):
            sim.deserialize_state(bytes(b))
    assert sim.outputs() == before and sim.step_count == 10
    sim.deserialize_state(raw)
    assert sim.step_count == 10


@pytest.mark.parametrize("parameters, sections, match", [
    ({"material.density": 1e-300, "mud.density": 0.0, "material.shear_modulus": 1e13}, None,
     "material.shear_modulus: .* wave speed"),
    ({}, [{"length": 1000.0, "outer_diameter": 0.127, "inner_diameter": 0.1, "density": 1e-10,
           "shear_modulus": 1e300}], r"sections\[0\].shear_modulus"),
    ({}, [{"length": 1e-300, "outer_diameter": 0.127, "inner_diameter": 0.1}], r"sections\[0\].length"),
    ({"pipe.length": 1e-300}, None, "pipe.length: must be at least 0.001 m"),
])
def test_values_that_would_make_the_time_step_vanish_are_refused_naming_them(parameters, sections, match):
    """Each of these once gave dt == 0 (or 3e-304) and NaN columns from simulate() without an error."""
    with pytest.raises(ValueError, match=match):
        ds.simulate(parameters, t_end=0.1, sections=sections)
