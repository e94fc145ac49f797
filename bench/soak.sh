#!/usr/bin/env bash
# A soak (bench/soak.py): the node pair in real time at 1 kHz for 30 minutes (vibration on the
# semi-active seat), both nodes' RSS and CPU sampled every second, then checked and printed: RSS
# flat within 1 MB after the first 10 s, sim time within one period of wall time at the end, late
# and missing share per minute, every file complete (report, CSV, MCAP, metadata.yaml). Exit 1 if
# a check fails. Inside a private network namespace (made here unless already in one). Figures,
# not a CI test: its 2-minute version is tests/pair/test_soak.py.
#   bash bench/soak.sh [--minutes N | --seconds S] [--out DIR] [--no-build] [--late-bound F] [--missing-bound F]
#   (default 30 min, out/soak; the recordings stay in DIR/recordings: 1.6 GB for 30 min)
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
args=(); build=1
while [ $# -gt 0 ]; do
  case $1 in
    --minutes) args+=(--seconds "$(echo "$2 * 60" | bc)"); shift 2 ;;
    --no-build) build=0; shift ;;
    *) args+=("$1"); shift ;;
  esac
done
if [ "${SEAT_SOAK_IN_NETNS:-}" != 1 ]; then
  if [ "$build" = 1 ]; then
    cargo build --release --offline -q -p seat_plant_node -p mr_controller_node
  fi
  export SEAT_SOAK_IN_NETNS=1
  # Already in a loopback-only namespace (/work/shared/tools/isolated, tests/run-all.sh): stay.
  if ip -o link show | grep -v ': lo:' | grep -q .; then
    if [ "$(id -u)" = 0 ]; then un="unshare --net"; else un="unshare -rn"; fi
    exec $un -- sh -c 'ip link set lo up && ip link set lo multicast on &&
      ip route add 224.0.0.0/4 dev lo && exec bash "$0" "$@"' "$0" --no-build "${args[@]}"
  fi
fi
if ip -o link show | grep -v ': lo:' | grep -q .; then
  echo "soak: refusing to run DDS: the namespace has a non-loopback interface" >&2
  exit 1
fi
py=.venv/bin/python
[ -x "$py" ] || { echo "soak: $py missing (bash tests/setup.sh makes the venv)" >&2; exit 1; }
exec "$py" bench/soak.py "${args[@]}"
