"""The CI skip check (tests/helpers/skip_policy.py), run on small test files in a fresh pytest (pytester):
under CI or DRILLSTRING_NO_SKIP=1 every kind of skip fails unless the test is marked ci_may_skip with a
reason; otherwise skips stay skips; passes and xfails are never touched."""

import pytest

PLUGIN = "tests.helpers.skip_policy"

SKIPPING = '''
import pytest


@pytest.fixture
def needs_a_tool():
    pytest.skip("the tool is not installed")


def test_passes():
    pass


@pytest.mark.skip(reason="marked")
def test_skip_mark():
    pass


@pytest.mark.skipif(True, reason="condition")
def test_skipif_mark():
    pass


def test_skip_call():
    pytest.skip("called")


def test_skip_in_a_fixture(needs_a_tool):
    pass


def test_importorskip():
    pytest.importorskip("a_module_that_does_not_exist")


@pytest.mark.xfail(reason="known bug", strict=True)
def test_xfail():
    assert False


@pytest.mark.ci_may_skip(reason="needs a GPU, which CI machines lack")
def test_allowed_skip():
    pytest.skip("no GPU")


@pytest.mark.ci_may_skip
def test_allowed_without_a_reason():
    pytest.skip("no reason given for the allowance")
'''

SKIPPED_MODULE = '''
import pytest

pytest.importorskip("a_module_that_does_not_exist")


def test_never_collected():
    pass
'''


@pytest.fixture
def run(pytester, monkeypatch):
    """Runs pytest with the plugin on `source` under the given environment (CI and DRILLSTRING_NO_SKIP
    unset unless given, whatever the environment of this run)."""

    def go(source, **env):
        monkeypatch.delenv("CI", raising=False)
        monkeypatch.delenv("DRILLSTRING_NO_SKIP", raising=False)
        for k, v in env.items():
            monkeypatch.setenv(k, v)
        pytester.makepyfile(test_sample=source)
        return pytester.runpytest("-p", PLUGIN, "-ra")

    return go


@pytest.mark.parametrize("env", [{"CI": "true"}, {"CI": "1"}, {"DRILLSTRING_NO_SKIP": "1"}],
                         ids=["CI=true", "CI=1", "DRILLSTRING_NO_SKIP=1"])
def test_under_ci_every_skip_fails_unless_allowed_with_a_reason(run, env):
    result = run(SKIPPING, **env)
    # setup-time skips (marks, fixtures) fail as errors, call-time skips as failures
    result.assert_outcomes(passed=1, failed=3, errors=3, skipped=1, xfailed=1)
    outcomes = {r.nodeid.split("::")[1]: r.outcome for r in result.reprec.getreports("pytest_runtest_logreport")
                if r.when == "call" or r.outcome != "passed"}
    assert outcomes["test_passes"] == "passed"
    assert outcomes["test_allowed_skip"] == "skipped"
    for name in ("test_skip_mark", "test_skipif_mark", "test_skip_call", "test_skip_in_a_fixture",
                 "test_importorskip", "test_allowed_without_a_reason"):
        assert outcomes[name] == "failed", name
    text = result.stdout.str()
    for reason in ("marked", "condition", "called", "the tool is not installed", "a_module_that_does_not_exist"):
        assert f"skipped under CI, where every test must run: Skipped: {reason}" in text or \
               f"Skipped: could not import '{reason}'" in text, reason
    assert "ci_may_skip needs reason=" in text
    assert "skips: fail" in text  # the report header says which rule applies
    assert result.ret != 0


@pytest.mark.parametrize("env", [{}, {"CI": "false"}, {"CI": "0"}, {"CI": ""}, {"DRILLSTRING_NO_SKIP": "0"}],
                         ids=["unset", "CI=false", "CI=0", "CI=empty", "DRILLSTRING_NO_SKIP=0"])
def test_outside_ci_skips_stay_skips_and_show_their_reasons(run, env):
    result = run(SKIPPING, **env)
    result.assert_outcomes(passed=1, skipped=7, xfailed=1)
    result.stdout.fnmatch_lines(["SKIPPED*marked", "SKIPPED*the tool is not installed", "SKIPPED*no GPU"])
    assert "skips: reported by -ra" in result.stdout.str()
    assert result.ret == 0


def test_under_ci_a_module_skipped_while_collected_is_an_error(run):
    result = run(SKIPPED_MODULE, CI="true")
    result.assert_outcomes(errors=1)
    assert "skipped while collected, under CI" in result.stdout.str()
    assert result.ret != 0


def test_outside_ci_a_module_skipped_while_collected_is_a_skip(run):
    result = run(SKIPPED_MODULE)
    result.assert_outcomes(skipped=1)
    assert result.ret == pytest.ExitCode.NO_TESTS_COLLECTED


def test_this_suite_runs_with_the_skip_check(pytestconfig):
    assert pytestconfig.pluginmanager.has_plugin(PLUGIN)
    assert pytestconfig.getini("xfail_strict") and "--strict-markers" in pytestconfig.getini("addopts")
