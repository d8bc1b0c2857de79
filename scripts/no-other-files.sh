#!/usr/bin/env bash
# Imports every SVG of resvg's test suite (tests/corpus/resvg) under strace and fails if,
# once the first input is opened, the importer opens any path that is not an input: no image,
# no font, no entity, no file named by href.
set -euo pipefail
cd "$(dirname "$0")/.."
corpus=tests/corpus/resvg
target=${CARGO_TARGET_DIR:-target}
[ -d "$corpus" ] || { echo "no corpus at $corpus" >&2; exit 1; }
cargo build --quiet --release -p doodle-import --example import_all
list=$(mktemp); log=$(mktemp)
trap 'rm -f "$list" "$log"' EXIT
find "$corpus" -name '*.svg' | sort > "$list"
count=$(wc -l < "$list")
# One process for every file (names on stdin); -f follows any thread or child.
strace -f -qq -s 4096 -e trace=open,openat,openat2,creat -o "$log" \
  "$target/release/examples/import_all" < "$list" > /dev/null 2>&1
awk -v list="$list" '
  BEGIN { while ((getline f < list) > 0) inputs[f] = 1 }
  {
    if (match($0, /"[^"]*"/) == 0) next
    path = substr($0, RSTART + 1, RLENGTH - 2)
    if (path in inputs) { started = 1; next }
    if (started) { print "opened a file that is not an input: " path; bad = 1 }
  }
  END { exit bad }
' "$log"
# Every input must show up in the log, or the check above saw nothing.
opened=$(grep -c -F -f "$list" "$log" || true)
if [ "$opened" -lt "$count" ]; then
  echo "strace saw $opened opens of $count inputs: the check is blind" >&2
  exit 1
fi
echo "$count files imported, $opened opens, all of them inputs"
