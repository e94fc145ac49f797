#!/usr/bin/env bash
# 25-vendored: third_party/<crate>/ is the crates.io source plus exactly the patches of
# third_party/PATCHES.md (third_party/check-vendored.sh), offline: tests/setup.sh cached the
# .crate files (target/vendored-pristine/). Speaks no DDS and needs no network.
#   a) the check passes on the tree;
#   b) every patch file is listed in PATCHES.md and every listed one exists, each with a header;
#   c) git apply rebuilds the same trees as patch -p1 (the patches suit either);
#   d) the check cannot pass silently: on copies of third_party/ it fails naming the file when
#      a vendored file gets a stray comment, when a patch is missing, and when a file is added,
#      deleted or made executable.
set -u
top=$(cd "$(dirname "$0")/../.." && pwd)
cd "$top"
export VENDORED_PRISTINE_CACHE=${VENDORED_PRISTINE_CACHE:-$top/target/vendored-pristine}

passed=0; failed=0
ok() { echo "ok   - $*"; passed=$((passed + 1)); }
bad() { echo "FAIL - $*"; failed=$((failed + 1)); }
check() { local what=$1; shift; if "$@"; then ok "$what"; else bad "$what"; fi; }
summary() { echo "25-vendored: $passed passed, $failed failed"; [ "$failed" = 0 ]; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# git apply below must not mistake a surrounding repository for its own.
export GIT_CEILING_DIRECTORIES=$tmp

if ! ls "$VENDORED_PRISTINE_CACHE"/*.crate >/dev/null 2>&1; then
  bad "pristine .crate files cached in $VENDORED_PRISTINE_CACHE (run tests/setup.sh on the host network)"
  summary; exit 1
fi

# ---------- a) the tree ----------
bash third_party/check-vendored.sh --offline >"$tmp/a.out" 2>&1; rc=$?
sed 's/^/     /' "$tmp/a.out"
check "check-vendored.sh --offline passes on the tree (rc $rc)" [ "$rc" = 0 ]
crates=()
for m in third_party/*/Cargo.toml; do crates+=("$(basename "$(dirname "$m")")"); done
for c in "${crates[@]}"; do
  check "$c: checked" grep -q "^check-vendored: ok third_party/$c = crates.io " "$tmp/a.out"
done

# ---------- b) PATCHES.md lists exactly the patch files ----------
for p in third_party/patches/*/[0-9][0-9][0-9][0-9]-*.patch; do
  rel=${p#third_party/}
  check "$rel is listed in PATCHES.md" grep -qF "\`$rel\`" third_party/PATCHES.md
  header=$(sed '/^diff --git /,$d' "$p" | grep -c '[[:alnum:]]')
  check "$rel has a header saying what and why ($header lines)" [ "$header" -ge 3 ]
done
for rel in $(grep -oE '`patches/[^/`]+/[0-9]{4}-[^`]*\.patch`' third_party/PATCHES.md | tr -d '`' | sort -u); do
  check "PATCHES.md's $rel exists" [ -f "third_party/$rel" ]
done
for c in "${crates[@]}"; do
  n=$(ls third_party/patches/"$c"/[0-9][0-9][0-9][0-9]-*.patch 2>/dev/null | wc -l)
  nums=$(ls third_party/patches/"$c"/ 2>/dev/null | grep -o '^[0-9]\{4\}' | tr '\n' ' ')
  want=$(seq -f '%04g' 1 "$n" 2>/dev/null | tr '\n' ' ')
  check "$c: patches numbered 0001..$(printf %04d "$n") without gaps ($nums)" [ "$nums" = "$want" ]
done

# ---------- c) git apply gives the same trees ----------
manifest_field() {
  awk -v k="$2" '/^\[/ { in_pkg = ($0 == "[package]") }
    in_pkg && $1 == k && $2 == "=" { gsub(/"/, "", $3); print $3; exit }' "$1"
}
for c in "${crates[@]}"; do
  name=$(manifest_field "third_party/$c/Cargo.toml" name)
  version=$(manifest_field "third_party/$c/Cargo.toml" version)
  d=$tmp/gitapply/$c
  mkdir -p "$d"
  tar -xzf "$VENDORED_PRISTINE_CACHE/$name-$version.crate" -C "$d" --strip-components=1 --no-same-owner
  okay=1
  for p in third_party/patches/"$c"/[0-9][0-9][0-9][0-9]-*.patch; do
    [ -e "$p" ] || continue
    (cd "$d" && git apply "$top/$p") || { echo "     git apply $p failed"; okay=0; }
  done
  check "$c: git apply of the series gives the tree" bash -c "[ $okay = 1 ] && diff -r '$d' 'third_party/$c' >/dev/null"
done

# ---------- d) the check fails, naming the file ----------
copy() { # a fresh copy of third_party/ in $tmp/$1 (scripts, patches, crates)
  rm -rf "$tmp/$1"; mkdir -p "$tmp/$1"; cp -a third_party "$tmp/$1/third_party"
}
run_copy() { # name: runs the copy's check, output in $tmp/$1.out, returns its rc
  bash "$tmp/$1/third_party/check-vendored.sh" --offline >"$tmp/$1.out" 2>&1
}
show() { sed -n '/FAIL/,$p' "$tmp/$1.out" | head -n 12 | sed 's/^/     /'; }

copy d1
edited=rustdds/src/rtps/reader.rs
echo "// a stray edit" >> "$tmp/d1/third_party/$edited"
run_copy d1; rc=$?
show d1
check "a comment appended to third_party/$edited: the check fails (rc $rc)" [ "$rc" != 0 ]
check "... naming third_party/$edited as changed" grep -q "^  changed: third_party/$edited\$" "$tmp/d1.out"
check "... and nothing else of that crate" [ "$(grep -c '^  changed: \|^  only in\|^  missing\|^  executable' "$tmp/d1.out")" = 1 ]
check "... the other crates still ok" bash -c "grep -q '^check-vendored: ok third_party/ros2-client ' '$tmp/d1.out'"

copy d2
dropped=$(ls third_party/patches/ros2-client/*.patch | sed -n 5p)
dropped_files=$(grep '^+++ b/' "$dropped" | sed 's|^+++ b/||')
rm "$tmp/d2/$dropped"
run_copy d2; rc=$?
show d2
check "$(basename "$dropped") deleted: the check fails (rc $rc)" [ "$rc" != 0 ]
for f in $dropped_files; do
  check "... naming third_party/ros2-client/$f" grep -q "^  changed: third_party/ros2-client/$f\$" "$tmp/d2.out"
done

copy d3
echo "stray" > "$tmp/d3/third_party/rustdds/src/stray.txt"
rm "$tmp/d3/third_party/ros2-client/README.md"
chmod +x "$tmp/d3/third_party/rustdds/Cargo.toml"
run_copy d3; rc=$?
show d3
check "a file added, one deleted, one made executable: the check fails (rc $rc)" [ "$rc" != 0 ]
check "... naming the added file" grep -q '^  only in the tree: third_party/rustdds/src/stray.txt$' "$tmp/d3.out"
check "... naming the deleted file" grep -q '^  missing from the tree: third_party/ros2-client/README.md$' "$tmp/d3.out"
check "... naming the executable bit" grep -q '^  executable only in the tree: third_party/rustdds/Cargo.toml$' "$tmp/d3.out"

summary
