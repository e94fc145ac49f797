#!/usr/bin/env bash
# 17-python-api: the Python module seat_testbed (crates/seat_testbed_py, pip-installed into the
# venv by tests/setup.sh with maturin): each study equals the CLI's JSON, options as keyword
# arguments with the CLI's range errors, histories as numpy arrays, the GIL released. No DDS.
set -u
. "$(dirname "$0")/lib.bash"
require_build "the CLI" -p seat_testbed --bin seat-testbed
if ! .venv/bin/python -c "import seat_testbed._native" 2>/dev/null; then
  echo "$suite: the module seat_testbed is not installed in .venv (tests/setup.sh installs it)" >&2
  summary 0 1
  exit 1
fi
run_pytest -v -s tests/python
