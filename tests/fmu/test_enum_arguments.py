"""Enum-typed FMI arguments are read as the integers the importer passed, never loaded as the enum: an
fmi2StatusKind outside its four values is an Error naming the argument (not undefined behaviour), in
every FMU; the valid kinds keep their answers."""

from __future__ import annotations

import ctypes

import pytest
from fmpy.fmi1 import FMICallException

from tests.helpers.fmu import FMI_ERROR, Fmu

MODELS = ("DrillString", "TopDriveController", "WobController")
FMI2_LAST_SUCCESSFUL_TIME, FMI2_TERMINATED = 2, 3


@pytest.mark.parametrize("model", MODELS)
def test_an_out_of_range_fmi2_status_kind_is_an_error_naming_it(_exported_fmus, model):
    inst = Fmu({2: _exported_fmus(model, 2)[1:]}, 2).init({})
    inst.step(0.01)
    f = inst.fmu
    real, boolean, integer, status = ctypes.c_double(), ctypes.c_int(), ctypes.c_int(), ctypes.c_int()
    f.fmi2GetRealStatus(f.component, FMI2_LAST_SUCCESSFUL_TIME, ctypes.byref(real))
    assert real.value == pytest.approx(0.01)
    f.fmi2GetBooleanStatus(f.component, FMI2_TERMINATED, ctypes.byref(boolean))
    assert boolean.value == 0
    for call, out in ((f.fmi2GetRealStatus, real), (f.fmi2GetBooleanStatus, boolean),
                      (f.fmi2GetIntegerStatus, integer), (f.fmi2GetStatus, status)):
        for kind in (4, 17, -1, 2**31 - 1):
            before = len(inst.errors())
            with pytest.raises(FMICallException) as info:
                call(f.component, kind, ctypes.byref(out))
            assert info.value.status == FMI_ERROR
            assert any(f"s = {kind} is not an fmi2StatusKind" in m for m in inst.errors()[before:])
            f.reset()  # out of Error mode for the next try
            inst.init({})
            inst.time = 0.0
            inst.step(0.01)
    inst.free()
