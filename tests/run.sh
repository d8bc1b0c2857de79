#!/usr/bin/env bash
# The whole test suite, exactly as CI runs it (.ci/run calls this). Installs what the tests
# need when it is missing, so a fresh machine needs nothing else.
set -euo pipefail
cd "$(dirname "$0")/.."

have() { command -v "$1" >/dev/null 2>&1; }
apt_updated=
apt_install() {
  if ! have apt-get; then
    echo "tests/run.sh: cannot install $* (no apt-get); install it and run again" >&2
    return 1
  fi
  if [ -z "$apt_updated" ]; then
    apt-get update -qq >/dev/null
    apt_updated=1
  fi
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$@" >/dev/null
}

# Tools the checks below use.
for component in rustfmt clippy; do
  if ! cargo "${component/rustfmt/fmt}" --version >/dev/null 2>&1; then
    rustup component add "$component"
  fi
done
have strace || apt_install strace
have node || apt_install nodejs npm
have blender || apt_install blender python3-numpy

echo "== cargo fmt --check"
cargo fmt --all -- --check

# Clippy runs every rustc lint too, so this is also the warning-free build of every target.
echo "== cargo clippy -D warnings (and no compiler warnings)"
cargo clippy --workspace --all-targets --quiet -- -D warnings

echo "== cargo test"
test_log=$(mktemp)
trap 'rm -f "$test_log"' EXIT
cargo test --workspace 2>&1 | tee "$test_log"

echo "== import of resvg's test suite opens no other file"
scripts/no-other-files.sh

echo "== glTF: convert the examples, the samples and a generated batch"
out=$(mktemp -d)
trap 'rm -rf "$test_log" "$out"' EXIT
cargo build --release --quiet --bin doodle --example batch
doodle=target/release/doodle
target/release/examples/batch "$out/batch" 30
samples=../shared/samples
"$doodle" convert examples/*.json examples/*.svg examples/*.ndjson \
  "$samples/walk-jump-flip.json" "$samples/walk-jump-flip.svg" "$samples/inkscape-untimed.svg" \
  "$samples/figure.quickdraw.ndjson" -o "$out/glb" > /dev/null
"$doodle" convert "$out"/batch/*.json -o "$out/glb" > /dev/null
"$doodle" convert examples/walker.svg -o "$out/gltf/walker.gltf" > /dev/null
files=("$out"/glb/*.glb "$out/gltf/walker.gltf")

echo "== Khronos glTF-Validator: 0 errors and 0 warnings"
if [ ! -d tests/validator/node_modules/gltf-validator ]; then
  (cd tests/validator && npm install --no-audit --no-fund --silent)
fi
node tests/validator/validate.mjs "${files[@]}" > "$out/validator.txt" || { cat "$out/validator.txt"; exit 1; }
validated=$(wc -l < "$out/validator.txt")
echo "$validated files: 0 errors, 0 warnings"

echo "== doodle check, and Blender: bones, action, frame range, posed joints within 1 mm"
checked=0
for f in "${files[@]}"; do
  "$doodle" check "$f" --blender > "$out/check.txt" 2>&1 || { cat "$out/check.txt"; exit 1; }
  checked=$((checked + 1))
done
grep -h 'blender:' "$out/check.txt" | head -1
echo "$checked files checked in Blender"

# One closing line for the whole suite: every test, plus every file validated and checked.
awk -v extra=$((validated + checked)) '/^test result:/ { p += $4; f += $6 } END { printf "tests: %d passed, %d failed\n", p + extra, f }' "$test_log"
