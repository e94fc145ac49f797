#!/usr/bin/env bash
# The project's one test command (README, .ci/run):
#   1. tests/setup.sh installs and builds on the host network (registries only, no DDS);
#   2. everything that runs (cargo test and every tests/suites/*.sh) then runs inside a private
#      network namespace holding only loopback with a multicast route, so no DDS packet can
#      reach a real interface;
#   3. a closing line "tests: N passed, N failed" counts the suites.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"

if [ "${SEAT_TESTBED_IN_NETNS:-}" != 1 ]; then
  bash tests/setup.sh
  export SEAT_TESTBED_IN_NETNS=1
  # Root can unshare directly; a user needs a user namespace too (-r).
  if [ "$(id -u)" = 0 ]; then un="unshare --net"; else un="unshare -rn"; fi
  exec $un -- sh -c 'ip link set lo up && ip link set lo multicast on &&
    ip route add 224.0.0.0/4 dev lo && exec bash "$0" "$@"' "$0" "$@"
fi

# Inside the namespace: prove it holds nothing but loopback before any DDS starts.
if ip -o link show | grep -v ': lo:' | grep -q .; then
  echo "run-all: refusing to test: the namespace has a non-loopback interface" >&2
  ip -o link show >&2
  exit 1
fi
export ROS_DISTRO=${ROS_DISTRO:-jazzy}

passed=0; failed=0; failed_names=""
run_suite() {
  local name=$1; shift
  echo "=== suite $name"
  local t0=$(date +%s.%N)
  if "$@"; then passed=$((passed+1)); st=ok; else failed=$((failed+1)); failed_names="$failed_names $name"; st=FAILED; fi
  printf '=== suite %s: %s (%.1f s)\n' "$name" "$st" "$(echo "$(date +%s.%N) - $t0" | bc)"
}

# The hygiene gate: formatting and lints fail the run like any test.
run_suite fmt cargo fmt --check
run_suite clippy cargo clippy --workspace --all-targets --release --offline -q -- -D warnings
run_suite cargo-test cargo test --workspace --release --offline -q
for s in tests/suites/*.sh; do
  [ -e "$s" ] || continue
  run_suite "$(basename "$s" .sh)" bash "$s"
done

[ -n "$failed_names" ] && echo "failed suites:$failed_names"
echo "tests: $passed passed, $failed failed"
[ "$failed" = 0 ]
