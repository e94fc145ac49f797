#!/usr/bin/env bash
# Installs what the tests need on a fresh machine, outside the network namespace (the
# registries are only reachable from the host network; nothing here speaks DDS):
#   - Debian packages listed in tests/apt.d/*.txt (one name per line, # comments),
#   - a venv at .venv with the pinned Python packages of tests/requirements.d/*.txt,
#   - the pinned npm packages of tests/foxglove/package-lock.json (npm ci),
#   - every Rust crate and test binary (cargo build --workspace --all-targets),
#   - the Python module seat_testbed (crates/seat_testbed_py) into the venv.
# Idempotent: a second run only checks.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"

pkgs=$(cat tests/apt.d/*.txt 2>/dev/null | sed 's/#.*//' | tr -s ' \n' '\n' | sed '/^$/d' | sort -u || true)
missing=""
for p in $pkgs; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "setup: apt-get install$missing"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends $missing >/dev/null
fi

reqs=$(ls tests/requirements.d/*.txt 2>/dev/null || true)
if [ -n "$reqs" ]; then
  if [ ! -x .venv/bin/python ]; then
    echo "setup: creating .venv"
    python3 -m venv .venv
    .venv/bin/pip install -q --upgrade pip
  fi
  stamp=.venv/.requirements.sha
  want=$(cat $reqs | sha256sum | cut -d' ' -f1)
  if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
    echo "setup: pip install -r $(echo $reqs)"
    .venv/bin/pip install -q $(for r in $reqs; do echo -r "$r"; done)
    echo "$want" > "$stamp"
  fi
fi

# Foxglove's readers for suite 65-foxglove, exactly as pinned by tests/foxglove/package-lock.json.
fox=tests/foxglove
want=$(sha256sum "$fox/package-lock.json" | cut -d' ' -f1)
if [ "$(cat "$fox/node_modules/.lock.sha" 2>/dev/null)" != "$want" ]; then
  # NodeSource's nodejs (this machine's) brings npm; Debian's own nodejs needs its npm package.
  if ! command -v npm >/dev/null; then
    echo "setup: apt-get install npm"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends npm >/dev/null
  fi
  echo "setup: npm ci (tests/foxglove)"
  (cd "$fox" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
  echo "$want" > "$fox/node_modules/.lock.sha"
fi

# The vendored crates' pristine crates.io sources (target/vendored-pristine/), for suite
# 25-vendored, which checks third_party/ offline.
bash third_party/check-vendored.sh --fetch-only

echo "setup: cargo build --workspace --all-targets"
cargo build --workspace --all-targets --release -q

# The Python module seat_testbed into the venv, exactly as a lab installs it (pip install of its
# folder; maturin from the pinned requirements, the Rust build shared with the one above).
echo "setup: pip install crates/seat_testbed_py"
PATH="$top/.venv/bin:$PATH" .venv/bin/pip install -q --no-build-isolation crates/seat_testbed_py
