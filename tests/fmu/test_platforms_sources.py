"""The source FMU part compiles: fmpy's builder (fmpy.build.build_platform_binary, which reads the FMI 3
buildDescription.xml's first SourceFileSet or the FMI 2 <SourceFiles> and takes sources/ as the include
directory) turns an FMU holding only sources/ into a working binary in a fresh directory, and that binary
gives the shipped binary's results, bit for bit."""

from __future__ import annotations

import os
import zipfile

import numpy as np
import pytest

import fmpy
from fmpy.build import build_platform_binary

import drillstring.fmu as dfmu
from tests.helpers.platforms import require

START = {"topdrive.mode": 1, "topdrive.speed_command": 10.0, "bit.model": 1, "bit.inertia": 89.0,
         "bit.weight_on_bit": 9.7e4, "well.inclination": 0.3}
OUTPUTS = ["topdrive.speed", "topdrive.torque", "bit.speed", "bit.torque", "string.twist"]


@pytest.mark.parametrize("version", dfmu.FMI_VERSIONS)
def test_fmpy_builds_the_source_fmu_into_a_binary_with_the_shipped_results(version, tmp_path, monkeypatch):
    require("cc")
    monkeypatch.setenv("CMAKE_BUILD_PARALLEL_LEVEL", "2")
    source_only = dfmu.export(tmp_path / "src.fmu", fmi_version=version, platforms="sources")
    unzipdir = tmp_path / "unzipped"
    with zipfile.ZipFile(source_only) as z:
        z.extractall(unzipdir)
    assert not (unzipdir / "binaries").exists()
    build_dir = tmp_path / "build"
    build_dir.mkdir()
    build_platform_binary(unzipdir, build_dir=build_dir)
    folder = "linux64" if version == 2 else "x86_64-linux"
    built = unzipdir / "binaries" / folder / "DrillString.so"
    assert built.is_file()
    rebuilt = fmpy.simulate_fmu(str(unzipdir), stop_time=5.0, output_interval=0.01, start_values=START,
                                output=OUTPUTS)
    shipped = fmpy.simulate_fmu(str(dfmu.packaged_fmu(version)), stop_time=5.0, output_interval=0.01,
                                start_values=START, output=OUTPUTS)
    for name in OUTPUTS:
        assert np.ptp(shipped[name]) > 0
        np.testing.assert_array_equal(rebuilt[name], shipped[name])
    assert os.path.getsize(built) > 0
