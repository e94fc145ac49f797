#!/usr/bin/env bash
# The control-loop benchmark (bench/loop.py): the pair vs Cyclone ddsperf vs raw UDP, side by side,
# inside a private network namespace. Not part of the tests (figures, not assertions).
#   bash bench/loop.sh [SECONDS]   (default 20; needs cyclonedds-tools for the ddsperf column)
#   bash bench/loop.sh --secure[=SIGN] [SECONDS]   (what DDS Security costs: unsecured vs secured pair)
#   bash bench/loop.sh --bridge [SECONDS] [RUNS]   (what the live view costs: bench/bridge.py)
#   bash bench/loop.sh --period P [SECONDS]   (one real-time run at period P: 0.0001 is 10 kHz)
#   bash bench/loop.sh --rigs N [SECONDS]   (N namespaced pairs at 1 kHz at once, one domain)
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
if [ "${SEAT_BENCH_IN_NETNS:-}" != 1 ]; then
  cargo build --release -q -p seat_plant_node -p mr_controller_node -p seat_testbed
  command -v ddsperf >/dev/null || echo "loop.sh: ddsperf not installed (apt-get install cyclonedds-tools): its column stays empty" >&2
  export SEAT_BENCH_IN_NETNS=1
  if [ "$(id -u)" = 0 ]; then un="unshare --net"; else un="unshare -rn"; fi
  exec $un -- sh -c 'ip link set lo up && ip link set lo multicast on &&
    ip route add 224.0.0.0/4 dev lo && exec bash "$0" "$@"' "$0" "$@"
fi
if [ "${1:-}" = --bridge ]; then shift; exec python3 bench/bridge.py "$@"; fi
exec python3 bench/loop.py "$@"
