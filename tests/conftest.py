"""What every pytest session under tests/ shares (tests/pytest.ini makes this the root conftest):

- the network rule: no test starts (so no DDS process starts) outside a private network
  namespace holding only loopback (testlib.netns; docs/LAB.md's SEAT_DRIVER_ALLOW_NETWORK=1
  is a lab machine's explicit opt-out);
- the suite scripts' closing line: with SEAT_TESTBED_SUITE=NAME (tests/suites/lib.bash sets it),
  "NAME: N passed, N failed" is the last line printed, the contract every suite keeps with
  tests/run-all.sh's log.
"""
import os

import pytest

from testlib import netns


@pytest.fixture(scope="session", autouse=True)
def loopback_only_namespace():
    why = netns.refusal()
    if why:
        pytest.exit(why, returncode=3)


_exit_status = []


def pytest_sessionfinish(session, exitstatus):
    _exit_status.append(int(exitstatus))


def pytest_unconfigure(config):
    # Runs after pytest's own summary, so the line is the last one.
    suite = os.environ.get("SEAT_TESTBED_SUITE")
    reporter = config.pluginmanager.get_plugin("terminalreporter")
    if not suite or reporter is None:
        return
    passed = len(reporter.stats.get("passed", []))
    # Failures of a test's body, setup or teardown, and collection errors.
    failed = len(reporter.stats.get("failed", [])) + len(reporter.stats.get("error", []))
    if failed == 0 and _exit_status and _exit_status[-1] != 0:
        failed = 1  # the session itself failed (refused to start, no tests collected, ...)
    print(f"{suite}: {passed} passed, {failed} failed")
