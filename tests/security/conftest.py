"""Fixtures of the security tests. The secured-pair tests run real nodes over DDS, so they take
the node-pair suite's fixtures (testlib.fixtures: a domain per test, node processes killed at
teardown, the binaries checked); the keystore tests need neither. The network rule is every
session's (tests/conftest.py)."""
from testlib.fixtures import domain, launch, node_binaries  # noqa: F401  (fixtures of this suite)
