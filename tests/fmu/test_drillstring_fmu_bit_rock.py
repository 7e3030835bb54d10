"""The regenerative bit in the FMU: the bit history lives in the FMU state, so get/set and serialise/restore
in the middle of on-bottom stick-slip replay the same trajectory; the FMU agrees with the Python core."""
import numpy as np
import pytest

from drillstring import _core
from tests.helpers.fmu import OUTPUTS, VERSIONS, Fmu

PARAMS = {"topdrive.mode": 1, "axial.enabled": 1, "bit.model": 2, "damping.viscous": 0.5,
          "damping.axial_viscous": 0.5, "bit.cutter_ratio": 0.1, "initial.speed": 3.0}
INPUTS = {"hoist.velocity": 0.005, "topdrive.speed_command": 3.0}


@pytest.mark.parametrize("version", VERSIONS)
def test_fmu_state_round_trip_in_regenerative_stick_slip(unpacked, version):
    h, n1, n2 = 0.01, 2000, 500
    inst = Fmu(unpacked, version).init(PARAMS, INPUTS)
    inst.run(n1, h)
    state = inst.get_state()
    a = inst.run(n2, h, start_index=n1)
    speed = a[:, OUTPUTS.index("bit.speed")]
    assert np.mean(speed == 0.0) > 0.02  # in stick-slip
    blob = inst.serialize(state)
    restored = inst.deserialize(blob)
    inst.set_state(restored)
    b = inst.run(n2, h, start_index=n1)
    assert np.array_equal(a, b)
    # The same trajectory as the Python core.
    ref = _core.Core(PARAMS).run((n1 + n2) * h, h, INPUTS)
    for name in ("bit.speed", "bit.weight", "bit.depth_of_cut"):
        np.testing.assert_allclose(a[:, OUTPUTS.index(name)], ref[name][n1 + 1:], rtol=1e-9, atol=1e-9)
    inst.free_state(state)
    inst.free_state(restored)
    inst.free()
