# Sourced by tests/suites/*.sh: the suite's name, the repository as the working directory, the
# network rule and the pytest runner. Every suite's last line is "NAME: N passed, N failed".
# Not itself a suite, hence .bash: tests/run-all.sh runs every tests/suites/*.sh.
suite=$(basename "$0" .sh)
top=$(cd "$(dirname "$0")/../.." && pwd)
cd "$top"
export ROS_DISTRO=${ROS_DISTRO:-jazzy}

# summary PASSED FAILED: the closing line, and the exit status (0 only when nothing failed).
summary() { echo "$suite: $1 passed, $2 failed"; [ "$2" = 0 ]; }

# Never speak DDS on a real network: refuse unless only loopback is here (the pytest sessions
# check again, tests/conftest.py).
require_loopback_only() {
  if ip -o link show | grep -v ': lo:' | grep -q .; then
    echo "$suite: refusing: not in a loopback-only network namespace (run it through tests/run-all.sh (it isolates itself))" >&2
    ip -o link show | grep -v ': lo:' >&2
    summary 0 1
    exit 1
  fi
}

# require_build WHAT CARGO-ARGS...: a cargo build that is a no-op when setup.sh has built it.
require_build() {
  local what=$1; shift
  if ! cargo build --release --offline -q "$@"; then
    echo "$suite: cargo build failed ($what)" >&2
    summary 0 1
    exit 1
  fi
}

# run_pytest ARGS...: pytest with the venv's interpreter; tests/conftest.py prints the closing line.
run_pytest() {
  SEAT_TESTBED_SUITE=$suite exec .venv/bin/python -m pytest -p no:cacheprovider "$@"
}
