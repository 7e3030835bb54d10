"""Fixtures shared by every test area: the example cases, a short stick-slip case, and the FMUs of the
installed package exported and unpacked once per session.

The rule that a skipped test fails under CI lives in tests/helpers/skip_policy.py (loaded here)."""

from pathlib import Path

import pytest
from fmpy import extract, read_model_description

import drillstring.fmu as dfmu

pytest.register_assert_rewrite("tests.helpers")  # before their import: their asserts then show values too

from tests.helpers.fmu import VERSIONS  # noqa: E402

pytest_plugins = ("pytester", "tests.helpers.skip_policy")

REPO = Path(__file__).resolve().parents[1]
EXAMPLES = REPO / "examples"


@pytest.fixture
def examples_dir() -> Path:
    return EXAMPLES


@pytest.fixture
def example_cases():
    """Every example case file, so a new example is tested without editing the tests."""
    cases = sorted(EXAMPLES.glob("*.toml"))
    assert cases, f"no example cases found in {EXAMPLES}"
    return cases


@pytest.fixture
def stick_slip_params():
    """A short uniform string that sticks and slips within seconds (seed-002 style bit, stiff top).

    Coarse cells keep every test that runs it in the millisecond range.
    """
    return {
        "topdrive.mode": 1,
        "pipe.length": 1000.0,
        "bha.length": 0.0,
        "bit.inertia": 50.0,
        "bit.model": 1,
        "bit.radius": 0.155575,
        "solver.cell_length": 25.0,
    }


@pytest.fixture
def stick_slip_inputs():
    return {"topdrive.speed_command": ([0.0, 1.0], [0.0, 5.0]), "bit.weight_on_bit": 97347.0}


# --- the FMUs -------------------------------------------------------------------------------------
@pytest.fixture(scope="session")
def _exported_fmus(tmp_path_factory):
    """{(model, FMI version): (the exported .fmu, its unzip directory, its model description)}, filled on
    first use. Tests only read these files; a test that changes an FMU works on its own copy."""
    cache = {}

    def get(model, version):
        if (model, version) not in cache:
            d = tmp_path_factory.mktemp(f"{model}-fmi{version}")
            path = dfmu.export(d / f"{model}-fmi{version}.fmu", fmi_version=version, model=model)
            unzipdir = extract(str(path), unzipdir=str(d / "unzipped"))
            cache[model, version] = (path, unzipdir, read_model_description(unzipdir))
        return cache[model, version]

    return get


@pytest.fixture(scope="module")
def fmu_model():
    """The model of the ``fmu_files`` and ``unpacked`` fixtures; a test module of another model overrides it."""
    return "DrillString"


@pytest.fixture(scope="module")
def fmu_files(fmu_model, _exported_fmus):
    """{FMI version: the .fmu exported through drillstring.fmu.export}."""
    return {v: _exported_fmus(fmu_model, v)[0] for v in VERSIONS}


@pytest.fixture(scope="module")
def unpacked(fmu_model, _exported_fmus):
    """{FMI version: (unzip directory, model description)}, as tests.helpers.fmu.Fmu takes it."""
    return {v: _exported_fmus(fmu_model, v)[1:] for v in VERSIONS}
