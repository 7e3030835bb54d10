"""The DrillString FMU's outputs are a function of the doStep and input sequence alone: not of which outputs
were read before, nor of a get/set (or serialized) FMU state round trip. The case that tells is an input
change in a doStep shorter than dt (no internal step): the outputs at the new point interpolate between step
n, whose outputs are those of the inputs it was stepped with, and the look-ahead n + 1, stepped with the new
inputs. The motor-torque mode makes the energy and the top's side friction depend on the input.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from drillstring import _core
from tests.helpers.fmu import VERSIONS, Fmu

PARAMS = {"pipe.length": 1200.0, "bha.length": 150.0, "well.inclination": 0.5,
          "side_friction.transition_speed": 0.01, "topdrive.mode": 0, "bit.model": 1, "bit.inertia": 80.0}
INPUTS = {"topdrive.motor_torque": 9000.0, "bit.weight_on_bit": 4.0e4}
H = 0.001  # shorter than dt: most doSteps take no internal step
STEPS = 600


def bits(values):
    return np.asarray(values, dtype=np.float64).view(np.uint64)


def torque_at(k):
    """The input of doStep k: changed at every third doStep."""
    return 9000.0 + 3000.0 * math.sin(0.05 * k) if k % 3 == 1 else None


def no_internal_step(k, dt):
    return math.floor((k + 1) * H / dt + 1e-9) == math.floor(k * H / dt + 1e-9)


def drive(inst, k):
    u = torque_at(k)
    if u is not None:
        inst.set({"topdrive.motor_torque": u})
    inst.step(H, t=k * H)


@pytest.mark.parametrize("version", VERSIONS)
def test_outputs_after_an_input_change_do_not_depend_on_earlier_reads(unpacked, version):
    """An instance that reads nothing between its checkpoints gives the bits of one that reads every
    output at every point, also at points reached by a doStep that changed the input without an internal
    step (where step n's outputs were not computed before the change)."""
    dt = _core.Core(PARAMS).dt
    every = Fmu(unpacked, version).init(PARAMS, INPUTS)
    seldom = Fmu(unpacked, version).init(PARAMS, INPUTS)
    checked = 0
    for k in range(STEPS):
        drive(every, k)
        drive(seldom, k)
        want = every.outputs()
        if k % 7 == 0:
            if torque_at(k) is not None and no_internal_step(k, dt):
                checked += 1
            assert np.array_equal(bits(seldom.outputs()), bits(want)), k
    assert checked > 5  # the telling case was met
    every.free(), seldom.free()


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("serialized", [False, True])
def test_outputs_after_an_input_change_survive_a_state_round_trip(unpacked, version, serialized):
    """Getting and setting the FMU state (directly or through its bytes) right after a doStep that changed
    the input without an internal step changes no output, before or after reading, nor the run on."""
    dt = _core.Core(PARAMS).dt
    plain = Fmu(unpacked, version).init(PARAMS, INPUTS)
    trip = Fmu(unpacked, version).init(PARAMS, INPUTS)
    round_trips = 0
    for k in range(STEPS):
        drive(plain, k)
        drive(trip, k)
        want = plain.outputs()
        if torque_at(k) is not None and no_internal_step(k, dt) and k % 2 == 0:
            state = trip.get_state()
            if serialized:
                restored = trip.deserialize(trip.serialize(state))
                trip.free_state(state)
                state = restored
            trip.set_state(state)
            trip.free_state(state)
            round_trips += 1
        assert np.array_equal(bits(trip.outputs()), bits(want)), k
    assert round_trips > 5
    plain.free(), trip.free()
