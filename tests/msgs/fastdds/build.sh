#!/usr/bin/env bash
# Builds the Fast DDS 2.9 interop peer into target/fastdds_peer/ (not committed): fastddsgen
# generates the types from seat_msgs.idl, g++ links them with -lfastrtps -lfastcdr. Needs the
# Debian packages of tests/apt.d/msgs.txt. Skips the build when nothing changed.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../../.." && pwd)
out="$top/target/fastdds_peer"
mkdir -p "$out/gen"
stamp=$(cat "$here/seat_msgs.idl" "$here/fastdds_peer.cpp" "$0" | sha256sum | cut -d' ' -f1)
if [ -x "$out/fastdds_peer" ] && [ "$(cat "$out/.stamp" 2>/dev/null)" = "$stamp" ]; then
  exit 0
fi
echo "fastdds build: fastddsgen + g++ -> $out/fastdds_peer"
fastddsgen -d "$out/gen" -replace "$here/seat_msgs.idl" >/dev/null
g++ -std=c++17 -O1 -w -I"$out/gen" -o "$out/fastdds_peer" \
  "$here/fastdds_peer.cpp" "$out/gen/seat_msgs.cxx" "$out/gen/seat_msgsPubSubTypes.cxx" \
  -lfastrtps -lfastcdr -lpthread
echo "$stamp" > "$out/.stamp"
