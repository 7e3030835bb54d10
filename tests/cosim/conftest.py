"""The co-simulation test FMUs of tests/cosim/fmus (our own C sources), compiled once per session with the
system C compiler and the FMI headers of the installed fmpy."""

import pytest

from tests.cosim.fmus.build import build, build_python


@pytest.fixture(scope="session")
def test_fmu(tmp_path_factory):
    """``test_fmu(kind)``: the path of test FMU ``kind`` (a key of tests.cosim.fmus.build.KINDS), built on first use."""
    directory = tmp_path_factory.mktemp("cosim-test-fmus")
    cache = {}

    def get(kind):
        if kind not in cache:
            cache[kind] = build(kind, directory)
        return cache[kind]

    return get


@pytest.fixture(scope="session")
def typed_python_fmu(tmp_path_factory):
    """The pythonfmu3 test FMU (tests/cosim/fmus/TypedPython.py)."""
    return build_python(tmp_path_factory.mktemp("cosim-python-fmu"))
