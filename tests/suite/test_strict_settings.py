"""The strict pytest settings of pyproject.toml, applied in a fresh pytest (pytester) to small test files:
warnings from our code fail, third-party deprecations do not; unknown markers, strict xfails and empty
parameter sets fail."""

import pytest

WARNINGS = '''
import warnings


def test_warning_of_the_package():
    warnings.warn_explicit("ours", UserWarning, "case.py", 1, module="drillstring.case")


def test_runtime_warning_of_the_extension():
    warnings.warn_explicit("overflow", RuntimeWarning, "core.cpp", 1, module="drillstring._core")


def test_warning_of_a_test_module():
    warnings.warn_explicit("in a test", UserWarning, "t.py", 1, module="tests.api.test_names")


def test_deprecation_inside_a_dependency():
    warnings.warn_explicit("old API", DeprecationWarning, "np.py", 1, module="numpy.core")


def test_future_warning_inside_a_dependency():
    warnings.warn_explicit("will change", FutureWarning, "pd.py", 1, module="pandas.core.frame")
'''

STRICTNESS = '''
import pytest


@pytest.mark.no_such_marker
def test_unknown_marker():
    pass
'''

XPASS = '''
import pytest


@pytest.mark.xfail(reason="thought broken")
def test_passes_unexpectedly():
    pass


@pytest.mark.parametrize("x", [])
def test_empty_parameter_set(x):
    pass
'''


@pytest.fixture
def with_our_settings(pytester, pytestconfig):
    """pytester with this suite's [tool.pytest.ini_options] copied (the options that apply to any file)."""
    lines = ["[pytest]", "addopts = " + " ".join(pytestconfig.getini("addopts")),
             f"xfail_strict = {str(pytestconfig.getini('xfail_strict')).lower()}",
             "empty_parameter_set_mark = " + pytestconfig.getini("empty_parameter_set_mark"),
             "filterwarnings ="] + ["    " + f for f in pytestconfig.getini("filterwarnings")]
    pytester.makeini("\n".join(lines) + "\n")
    return pytester


def test_warnings_of_our_code_fail_and_third_party_deprecations_do_not(with_our_settings):
    with_our_settings.makepyfile(test_sample=WARNINGS)
    result = with_our_settings.runpytest()
    outcomes = {r.nodeid.split("::")[1]: r.outcome
                for r in result.reprec.getreports("pytest_runtest_logreport") if r.when == "call"}
    assert outcomes == {"test_warning_of_the_package": "failed", "test_runtime_warning_of_the_extension": "failed",
                        "test_warning_of_a_test_module": "failed", "test_deprecation_inside_a_dependency": "passed",
                        "test_future_warning_inside_a_dependency": "passed"}


def test_unknown_marker_is_an_error(with_our_settings):
    with_our_settings.makepyfile(test_sample=STRICTNESS)
    result = with_our_settings.runpytest()
    assert result.ret != 0
    assert "'no_such_marker' not found in `markers` configuration option" in result.stdout.str()


def test_unexpected_pass_and_empty_parameter_set_fail(with_our_settings):
    with_our_settings.makepyfile(test_sample=XPASS)
    result = with_our_settings.runpytest()
    assert result.ret != 0
    text = result.stdout.str()
    assert "Empty parameter set in 'test_empty_parameter_set'" in text
    with_our_settings.makepyfile(test_sample=XPASS.split("@pytest.mark.parametrize")[0])
    result = with_our_settings.runpytest()
    result.assert_outcomes(failed=1)
    assert "[XPASS(strict)] thought broken" in result.stdout.str()
