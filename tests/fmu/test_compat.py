"""`drillstring fmu compat --out DIR`: the compatibility information of every FMU in the FMI cross-check
layout, checked with fmpy.cross_check's own rules (validate_test_fmu: file sizes, modelDescription, the
_ref.opt and the CSVs) and the check of a result against the reference (a fresh fmpy run with the _in.csv
stays within RelTol of the signal's range of _ref.csv at every sample; fmpy's own band check,
fmpy.cross_check.validate_result, needs scipy, which the tests do not install)."""

from __future__ import annotations

import numpy as np
import pytest

import fmpy
from fmpy.cross_check.validate_vendor_repo import read_csv, validate_test_fmu
from fmpy.util import read_ref_opt_file

import drillstring.fmu as dfmu
from drillstring import __version__, fmu_compat
from drillstring.cli import main


@pytest.fixture(scope="module")
def compat(tmp_path_factory):
    out = tmp_path_factory.mktemp("compat")
    assert main(["fmu", "compat", "--out", str(out)]) == 0
    return out


@pytest.mark.parametrize("model", dfmu.MODELS)
@pytest.mark.parametrize("version", dfmu.FMI_VERSIONS)
def test_compat_folder_passes_the_cross_check_rules_and_reproduces(compat, model, version):
    platform = "linux64" if version == 2 else "x86_64-linux"
    folder = compat / f"{version}.0" / "cs" / platform / "drillstring" / __version__ / model
    files = sorted(p.name for p in folder.iterdir())
    md = fmpy.read_model_description(str(folder / f"{model}.fmu"))
    has_inputs = any(v.causality == "input" for v in md.modelVariables)
    expected = [f"{model}.fmu", f"{model}_ref.csv", f"{model}_ref.opt", "ReadMe.md"]
    assert files == sorted(expected + ([f"{model}_in.csv"] if has_inputs else []))
    assert validate_test_fmu(str(folder)) == []
    reference = read_csv(folder / f"{model}_ref.csv")
    assert 1 <= len(reference.dtype.names) - 1 <= fmu_compat.MAX_OUTPUTS
    opt = read_ref_opt_file(folder / f"{model}_ref.opt")
    signal = read_csv(folder / f"{model}_in.csv") if has_inputs else None
    result = fmpy.simulate_fmu(str(folder / f"{model}.fmu"), stop_time=opt["StopTime"], step_size=opt["StepSize"],
                               output_interval=opt["StepSize"], input=signal, output=list(reference.dtype.names[1:]))
    np.testing.assert_array_equal(result["time"], reference["time"])
    for name in reference.dtype.names[1:]:
        span = max(np.ptp(reference[name]), np.abs(reference[name]).max(), 1e-300)
        assert np.abs(result[name] - reference[name]).max() <= opt["RelTol"] * span, name
    moving = [n for n in reference.dtype.names[1:] if reference[n].max() > reference[n].min()]
    assert moving  # the reference run does something
