"""A pytest plugin: under CI every skip is a failure, so a missing dependency or a broken install cannot
give a green run with tests that never ran.

On when the environment variable CI is set (to anything but "", "0", "false" or "no"; .ci/run runs with
CI=true) or DRILLSTRING_NO_SKIP=1. Then a test that skips (a skip mark, ``pytest.skip`` in a fixture or
the test, ``pytest.importorskip``) fails with the skip's reason, and a module that skips while it is
collected is a collection error. A test that may legitimately skip on a CI machine says why with
``@pytest.mark.ci_may_skip(reason="...")``; its skips stay skips. Expected failures (xfail) are not skips
and are left alone (xfail_strict makes an unexpected pass fail).

Off (a user's machine, by default), skips are reported with their reasons by ``-ra``."""

from __future__ import annotations

import os

import pytest

MARKER = "ci_may_skip"
_FALSE = ("", "0", "false", "no")


def skips_fail() -> bool:
    """Whether this run turns skips into failures (see the module docstring)."""
    return (os.environ.get("CI", "").strip().lower() not in _FALSE
            or os.environ.get("DRILLSTRING_NO_SKIP", "").strip() == "1")


def pytest_configure(config):
    config.addinivalue_line(
        "markers", f"{MARKER}(reason): the test may skip even under CI (CI=true or DRILLSTRING_NO_SKIP=1), "
                   "where every other skip fails; reason says why a CI machine may lack what it needs")


def pytest_report_header(config):
    if skips_fail():
        return f"skips: fail (CI or DRILLSTRING_NO_SKIP=1), except tests marked {MARKER}"
    return "skips: reported by -ra (set DRILLSTRING_NO_SKIP=1 to make them fail, as CI does)"


def _reason(longrepr) -> str:
    # A skip's longrepr is (path, line, "Skipped: reason").
    if isinstance(longrepr, tuple) and len(longrepr) == 3:
        path, line, message = longrepr
        return f"{message} ({path}:{line})"
    return str(longrepr)


@pytest.hookimpl(hookwrapper=True, tryfirst=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    report = outcome.get_result()
    if not report.skipped or hasattr(report, "wasxfail") or not skips_fail():
        return
    allowed = item.get_closest_marker(MARKER)
    if allowed is not None and allowed.kwargs.get("reason"):
        return
    report.outcome = "failed"
    if allowed is not None:
        report.longrepr = f"@pytest.mark.{MARKER} needs reason=\"why a CI machine may lack this\"; skipped: " \
                          f"{_reason(report.longrepr)}"
    else:
        report.longrepr = (f"skipped under CI, where every test must run: {_reason(report.longrepr)}\n"
                           f"(install what it needs, or mark it @pytest.mark.{MARKER}(reason=...) if a CI "
                           "machine may legitimately lack it)")


@pytest.hookimpl(hookwrapper=True, tryfirst=True)
def pytest_make_collect_report(collector):
    outcome = yield
    report = outcome.get_result()
    if report.skipped and skips_fail():
        report.outcome = "failed"
        report.longrepr = (f"{collector.nodeid} skipped while collected, under CI, where every test must run: "
                           f"{_reason(report.longrepr)}")
