#!/usr/bin/env bash
# 30-node-kit: the ros_node_kit example (target/release/examples/talker) end to end:
#   a) --ros-args remaps, -p and --params-file reach the node (its start JSON line);
#   b) SIGTERM ends it with exit code 0 after the clean drop order;
#   c) bad ROS args / ROS_DOMAIN_ID exit 2 with a message naming them;
#   d) localhost-only proof: with ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST a talker and a
#      listener still exchange samples and send 0 packets out of a veth standing in for a LAN,
#      while a control run without the variable does send packets there.
# Must run inside a private network namespace (tests/run-all.sh or tools/isolated); the veth
# pair is created here, both ends inside this namespace, and removed at the end.
set -u
top=$(cd "$(dirname "$0")/../.." && pwd)
cd "$top"
T=target/release/examples/talker
export ROS_DISTRO=${ROS_DISTRO:-jazzy}
unset ROS_AUTOMATIC_DISCOVERY_RANGE ROS_LOCALHOST_ONLY ROS_STATIC_PEERS ROS_DOMAIN_ID

passed=0; failed=0
ok() { echo "ok   - $*"; passed=$((passed + 1)); }
bad() { echo "FAIL - $*"; failed=$((failed + 1)); }
check() { local what=$1; shift; if "$@"; then ok "$what"; else bad "$what"; fi; }
summary() { echo "30-node-kit: $passed passed, $failed failed"; [ "$failed" = 0 ]; }

tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  ip link del vethA 2>/dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT

# Never speak DDS on a real network: refuse unless only loopback is here.
if ip -o link show | grep -v ': lo:' | grep -q .; then
  echo "30-node-kit: refusing: not in a loopback-only network namespace (run under tools/isolated)" >&2
  bad "loopback-only namespace"; summary; exit 1
fi
if [ ! -x "$T" ]; then
  bad "example binary $T exists (cargo build --release --all-targets)"; summary; exit 1
fi

# JSON checks with python3 (already needed by the harness's venv step).
jget() { python3 -c 'import json,sys; print(json.dumps(json.loads(sys.argv[1])[sys.argv[2]]))' "$1" "$2"; }
line_with() { grep -m1 "\"event\":\"$2\"" "$1"; }
wait_line() { # file event timeout_s
  local i; for i in $(seq 1 $(($3 * 10))); do line_with "$1" "$2" >/dev/null && return 0; sleep 0.1; done; return 1
}

# ---------- a) remaps and parameters ----------
cat > "$tmp/params.yaml" <<'EOF'
/**:
  ros__parameters:
    message: from-file
    gains:
      kp: 1.5
/**/talker:
  ros__parameters:
    rate: 50.0
    names: [a, b]
talker:
  ros__parameters:
    root_only: true
EOF
"$T" --ros-args -r __ns:=/rig2 -r chatter:=/x/y -p rate:=5.0 --params-file "$tmp/params.yaml" \
  >"$tmp/a.out" 2>"$tmp/a.err" &
apid=$!; pids+=("$apid")
if wait_line "$tmp/a.out" start 15; then
  start=$(line_with "$tmp/a.out" start)
  echo "     start line: $start"
  check "node name is talker" [ "$(jget "$start" node)" = '"talker"' ]
  check "__ns:=/rig2 sets the namespace" [ "$(jget "$start" namespace)" = '"/rig2"' ]
  check "fully-qualified name /rig2/talker" [ "$(jget "$start" fqn)" = '"/rig2/talker"' ]
  check "chatter:=/x/y remaps the (resolved) topic" [ "$(jget "$start" topic)" = '"/x/y"' ]
  params=$(jget "$start" params)
  check "-p rate:=5.0 beats the file's 50.0" [ "$(jget "$params" rate)" = "5.0" ]
  check "/** file section applies (message)" [ "$(jget "$params" message)" = '"from-file"' ]
  check "nested map flattens to gains.kp" [ "$(jget "$params" gains.kp)" = "1.5" ]
  check "/**/talker section applies (names array)" [ "$(jget "$params" names)" = '["a", "b"]' ]
  check "bare 'talker:' section does not match /rig2/talker" \
    python3 -c 'import json,sys; sys.exit("root_only" in json.loads(sys.argv[1]))' "$params"
else
  bad "talker printed its start line within 15 s"; sed 's/^/     /' "$tmp/a.err" | tail -5
fi

# ---------- b) SIGTERM → exit 0 ----------
sleep 1
kill -TERM "$apid"
wait "$apid"; rc=$?
check "SIGTERM exit code is 0 (got $rc)" [ "$rc" = 0 ]
exitl=$(line_with "$tmp/a.out" exit || true)
check "exit line reports SIGTERM and a published count ($exitl)" \
  python3 -c 'import json,sys; d=json.loads(sys.argv[1]); sys.exit(not (d["signal"]=="SIGTERM" and d["count"]>=3))' "${exitl:-{\}}"
check "no 'Cannot remove Writer/Reader' at shutdown" bash -c "! grep -q 'Cannot remove' '$tmp/a.err'"

# ---------- c) errors name the argument / variable ----------
"$T" --ros-args -r __ns:=rig2 >"$tmp/c.out" 2>"$tmp/c.err"; rc=$?
check "bad __ns exits 2 (got $rc)" [ "$rc" = 2 ]
check "bad __ns message names the argument" grep -q '__ns:=rig2.*must be absolute' "$tmp/c.err"
"$T" --ros-args --frobnicate >"$tmp/c.out" 2>"$tmp/c.err"; rc=$?
check "unknown ROS arg exits 2 and is named" bash -c "[ $rc = 2 ] && grep -q 'unknown argument \`--frobnicate\`' '$tmp/c.err'"
ROS_DOMAIN_ID=233 "$T" >"$tmp/c.out" 2>"$tmp/c.err"; rc=$?
check "ROS_DOMAIN_ID=233 exits 2 naming the range" bash -c "[ $rc = 2 ] && grep -q 'ROS_DOMAIN_ID=\"233\".*0..=232' '$tmp/c.err'"

# ---------- d) localhost-only proof on a veth ----------
# /proc/net/dev is per network namespace (sysfs is not, unless remounted), so read it there.
# (The ':' is replaced because a large rx_bytes is printed glued to it.)
tx_packets() { sed 's/:/ /' /proc/net/dev | awk -v d="$1" '$1 == d { print $11 }'; }
if ip link add vethA type veth peer name vethB; then
  # No IPv6 on the pair: its router solicitations / MLD reports would count as noise.
  for d in vethA vethB; do echo 1 > /proc/sys/net/ipv6/conf/$d/disable_ipv6 2>/dev/null; done
  ip addr add 10.200.0.1/24 dev vethA
  ip link set vethA up; ip link set vethB up
  sleep 1
  idle0=$(tx_packets vethA); sleep 1; idle1=$(tx_packets vethA)
  check "vethA tx counter readable ('$idle0')" bash -c "[[ '$idle0' =~ ^[0-9]+$ ]]"
  echo "     vethA idle: $((idle1 - idle0)) packets in 1 s"

  run_pair() { # tag, then env assignments for both nodes
    local tag=$1; shift
    env "$@" "$T" --listen >"$tmp/$tag.l.out" 2>"$tmp/$tag.l.err" & local lp=$!; pids+=("$lp")
    env "$@" "$T" >"$tmp/$tag.t.out" 2>"$tmp/$tag.t.err" & local tp=$!; pids+=("$tp")
    sleep 3
    kill -TERM "$tp" "$lp"; wait "$tp"; local r1=$?; wait "$lp"; local r2=$?
    echo "$r1 $r2"
  }

  before=$(tx_packets vethA)
  rcs=$(run_pair lo ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST)
  after=$(tx_packets vethA)
  lo_delta=$((after - before))
  echo "     LOCALHOST run: vethA tx_packets $before -> $after (delta $lo_delta); exit codes $rcs"
  check "LOCALHOST nodes report localhost_only=true" grep -q '"localhost_only":true' "$tmp/lo.t.out"
  check "LOCALHOST: 0 packets left through vethA (delta $lo_delta)" [ "$lo_delta" = 0 ]
  check "LOCALHOST: listener received samples from the talker" grep -q '"event":"first_sample"' "$tmp/lo.l.out"
  check "LOCALHOST: both exit 0 on SIGTERM ($rcs)" [ "$rcs" = "0 0" ]

  before=$(tx_packets vethA)
  rcs=$(run_pair plain)
  after=$(tx_packets vethA)
  plain_delta=$((after - before))
  echo "     control run (no variable): vethA tx_packets $before -> $after (delta $plain_delta); exit codes $rcs"
  check "control: plain mode does send on vethA (delta $plain_delta > 0), so the test can fail" [ "$plain_delta" -gt 0 ]
  check "control: listener received samples" grep -q '"event":"first_sample"' "$tmp/plain.l.out"
  ip link del vethA
else
  bad "create veth pair (needs CAP_NET_ADMIN in this namespace)"
fi
check "veth removed" bash -c "! ip link show vethA >/dev/null 2>&1"

summary
