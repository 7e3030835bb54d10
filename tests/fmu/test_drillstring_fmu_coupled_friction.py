"""Coupled side friction in the FMU: the same trajectory as the Python core while running in and rotating
through stick-slip, and get/set/serialise state in the middle of it replays the trajectory exactly."""
import numpy as np
import pytest

from drillstring import _core
from tests.helpers.fmu import OUTPUTS, VERSIONS, Fmu

PARAMS = {"topdrive.mode": 1, "axial.enabled": 1, "side_friction.coupling": 1, "bit.model": 0,
          "well.inclination": 1.2, "side_friction.static_coefficient": 0.45,
          "side_friction.dynamic_coefficient": 0.225, "side_friction.transition_speed": 0.5,
          "pipe.length": 1500.0, "bha.length": 200.0, "bit.inertia": 50.0, "damping.viscous": 0.005}
INPUTS = {"hoist.velocity": 0.02, "topdrive.speed_command": 3.0}


@pytest.mark.parametrize("version", VERSIONS)
def test_fmu_runs_coupled_friction_like_the_core_and_round_trips_its_state(unpacked, version):
    h, n1, n2 = 0.01, 1500, 500
    inst = Fmu(unpacked, version).init(PARAMS, INPUTS)
    inst.run(n1, h)
    state = inst.get_state()
    a = inst.run(n2, h, start_index=n1)
    restored = inst.deserialize(inst.serialize(state))
    inst.set_state(restored)
    b = inst.run(n2, h, start_index=n1)
    assert np.array_equal(a, b)
    ref = _core.Core(PARAMS).run((n1 + n2) * h, h, INPUTS)
    for name in ("bit.speed", "side_friction.torque", "side_friction.axial_force", "hook.load"):
        np.testing.assert_allclose(a[:, OUTPUTS.index(name)], ref[name][n1 + 1:], rtol=1e-9, atol=1e-9)
    drag = a[:, OUTPUTS.index("side_friction.axial_force")]
    assert drag.min() > 0.0 and np.ptp(a[:, OUTPUTS.index("bit.speed")]) > 0.5  # sliding axially, oscillating
    inst.free_state(state)
    inst.free_state(restored)
    inst.free()
