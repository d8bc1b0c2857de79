#!/usr/bin/env bash
# The whole test suite, exactly as CI runs it (.ci/run calls this). Installs what the tests
# need when it is missing, so a fresh machine needs nothing else.
#
# After the formatting and lint checks, everything runs in a copy of the repository's files
# (what git holds, with uncommitted edits, without untracked files) in a folder with nothing
# beside it, as a user's clone is: a test that reads outside the repository fails here.
set -euo pipefail
shopt -s inherit_errexit
cd "$(dirname "$0")/.."
repo=$PWD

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
have valgrind || apt_install valgrind
have node || apt_install nodejs npm
# Debian's Chromium drives the drawing page headless (tests/validator/draw.mjs).
have chromium || apt_install chromium
# Debian's Blender 3.4 is a third Blender beside PyPI's 4.5 and 5.0, where Debian has it.
have blender || apt_install blender python3-numpy ||
  echo "tests/run.sh: no Debian Blender here; checking in PyPI's Blender 4.5 and 5.0 only" >&2

echo "== cargo fmt --check"
cargo fmt --all -- --check

# Clippy runs every rustc lint too, so this is also the warning-free build of every target.
echo "== cargo clippy -D warnings (and no compiler warnings)"
cargo clippy --workspace --all-targets --quiet -- -D warnings

# The fuzz targets build against today's API (they run with `cargo fuzz`, README); checked on
# the stable toolchain, with their own target folder under target/.
echo "== the fuzz targets build"
cargo check --quiet --manifest-path fuzz/Cargo.toml --bins --target-dir target/fuzz-check

# The copy has a fixed place per checkout, so that its builds stay incremental (file times are
# kept) and its own target folder is reused; the lock keeps two runs out of each other's way.
suite="${TMPDIR:-/tmp}/motion-doodles-suite-$(printf '%s' "$repo" | sha1sum | cut -c1-12)"
echo "== the repository alone, in $suite/repo with nothing beside it"
mkdir -p target
exec 9> target/suite.lock
flock 9
untracked=$(git ls-files --others --exclude-standard | wc -l)
[ "$untracked" -eq 0 ] ||
  echo "tests/run.sh: $untracked untracked file(s) left out of the copy, as a clone would (git add them)" >&2
rm -rf "$suite"
mkdir -p "$suite/repo"
git ls-files -z --cached | tar --null --ignore-failed-read -c -T - -f - 2>/dev/null | tar -x -C "$suite/repo" -f -
export CARGO_TARGET_DIR="$repo/target/suite"
cd "$suite/repo"
if outside=$(grep -rnI -e '\.\./shared' -e '"\.\./\.\./' -e "'\.\./\.\./" . --exclude-dir=corpus); then
  echo "the repository names paths outside itself:" >&2
  echo "$outside" >&2
  exit 1
fi
echo "no path outside the repository is named; nothing beside the copy: $(ls -A "$suite")"

echo "== cargo test"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cargo test --workspace 2>&1 | tee "$out/test.log"

echo "== import of resvg's test suite opens no other file"
scripts/no-other-files.sh

echo "== the README's main command, as written"
readme_main=$(grep -m1 -E '^cargo run --release -- convert .* -o walker\.glb$' README.md)
echo "$readme_main"
eval "$readme_main" > /dev/null
mkdir "$out/readme"
mv walker.glb "$out/readme/"

echo "== glTF: convert the examples, the samples and a generated batch"
cargo build --release --quiet --bin doodle --example batch
doodle=$CARGO_TARGET_DIR/release/doodle
"$CARGO_TARGET_DIR/release/examples/batch" "$out/batch" 30
samples=tests/data/samples
"$doodle" convert examples/*.json examples/*.svg examples/*.ndjson examples/*.inkml \
  "$samples/walk-jump-flip.json" "$samples/walk-jump-flip.svg" "$samples/inkscape-untimed.svg" \
  "$samples/figure.quickdraw.ndjson" -o "$out/glb" > /dev/null
"$doodle" convert "$out"/batch/*.json -o "$out/glb" > /dev/null
"$doodle" convert examples/walker.svg -o "$out/gltf/walker.gltf" > /dev/null
# For engines: every animated example with one clip per segment, plain and with the root
# on the ground carrying the travel (root motion).
mkdir -p "$out/engine"
for e in walker.json leaper.json stomper.json casual.json flipper.svg; do
  "$doodle" convert "examples/$e" --clips -o "$out/engine/${e%%.*}-clips.glb" > /dev/null
  "$doodle" convert "examples/$e" --root-motion --clips -o "$out/engine/${e%%.*}.glb" > /dev/null
done
# The loosest and a tight --tolerance (which falls back to the keys of a zero bound).
mkdir -p "$out/tolerance"
for mm in 0 0.2 10; do
  "$doodle" convert examples/flipper.svg --tolerance "$mm" -o "$out/tolerance/flipper-$mm.glb" > /dev/null
done
files=("$out"/glb/*.glb "$out/gltf/walker.gltf" "$out"/engine/*.glb "$out"/tolerance/*.glb)

# The cost of a long doodle, in instructions (valgrind's count is the same however busy the
# machine is): the walker's doodle drawn once (6 s) and 60 times over (400 s), each converted
# on one core and only parsed (`doodle inspect`). A second of the long doodle may cost at most
# 1.2 times a second of the short one. The conversion against its parse is printed: the
# issue that asked for linear cost also asks for 3 times, which this is far from.
echo "== the cost of a long doodle: linear in its length"
cargo build --release --quiet --example repeat
mkdir -p "$out/cost"
instructions() { valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1 >/dev/null | sed -n 's/.*Collected : //p'; }
cost=()
for n in 1 60; do
  secs=$("$CARGO_TARGET_DIR/release/examples/repeat" examples/walker.json "$n" "$out/cost/x$n.json")
  convert=$(instructions "$doodle" convert --jobs 1 "$out/cost/x$n.json" -o "$out/cost/x$n.glb")
  parse=$(instructions "$doodle" inspect "$out/cost/x$n.json")
  [ -n "$convert" ] && [ -n "$parse" ] || { echo "valgrind gave no count for x$n" >&2; exit 1; }
  cost+=("$secs $convert $parse")
done
awk -v short="${cost[0]}" -v long="${cost[1]}" 'BEGIN {
  split(short, a, " "); split(long, b, " ")
  per_a = a[2] / a[1]; per_b = b[2] / b[1]; ratio = per_b / per_a
  printf "%.0f s: %.1f M instructions a second, %.0f times its parse; %.0f s: %.1f M a second, %.0f times its parse\n",
    a[1], per_a / 1e6, a[2] / a[3], b[1], per_b / 1e6, b[2] / b[3]
  printf "a second of the long doodle costs %.2f times a second of the short one (at most 1.2)\n", ratio
  exit !(ratio <= 1.2)
}'

# A full disk: the conversion fails with one error line and the old output stays whole,
# also when the new .bin fits and only its .gltf does not.
echo "== a full disk loses nothing"
if [ "$(id -u)" = 0 ] && have mount; then
  disk=$(mktemp -d)
  mount -t tmpfs -o size=2m tmpfs "$disk"
  full_disk() {
    local leave=$1
    rm -rf "${disk:?}"/*
    "$doodle" convert examples/walker.json -o "$disk/w.gltf" > /dev/null
    "$doodle" convert examples/walker.json -o "$disk/w.glb" > /dev/null
    local before avail
    before=$(cd "$disk" && find . -type f -exec sha1sum {} + | sort)
    avail=$(df --output=avail -B1 "$disk" | tail -1)
    head -c $((avail - leave)) /dev/zero > "$disk/filler" 2>/dev/null || true
    for o in w.gltf w.glb; do
      if "$doodle" convert examples/leaper.json -o "$disk/$o" > /dev/null 2> "$out/full.txt"; then
        echo "a conversion onto a full disk ($leave bytes free) succeeded" >&2; exit 1
      fi
      [ "$(wc -l < "$out/full.txt")" = 1 ] && grep -q '^error: .*cannot write' "$out/full.txt" ||
        { cat "$out/full.txt"; exit 1; }
    done
    rm "$disk/filler"
    [ "$(cd "$disk" && find . -type f -exec sha1sum {} + | sort)" = "$before" ] ||
      { echo "a full disk ($leave bytes free) changed the old output:" >&2; ls -la "$disk" >&2; exit 1; }
    "$doodle" check "$disk/w.gltf" > /dev/null && "$doodle" check "$disk/w.glb" > /dev/null
  }
  leaper_bin=$("$doodle" convert examples/leaper.json -o "$out/leaper.gltf" > /dev/null && stat -c %s "$out"/leaper.*.bin)
  full_disk 0
  full_disk $((leaper_bin + 8192))
  umount "$disk"
  rmdir "$disk"
  echo "an old .gltf pair and .glb stay whole on a full disk, and when only the .bin fits"
else
  echo "tests/run.sh: skipped the full-disk check: it mounts a small tmpfs, which needs root" >&2
fi

echo "== Khronos glTF-Validator: 0 errors and 0 warnings"
if [ ! -d "$repo/tests/validator/node_modules/gltf-validator" ] ||
  [ ! -d "$repo/tests/validator/node_modules/@gltf-transform/functions" ] ||
  [ ! -d "$repo/tests/validator/node_modules/three" ] ||
  [ ! -d "$repo/tests/validator/node_modules/playwright-core" ] ||
  [ ! -d "$repo/tests/validator/node_modules/@babylonjs/loaders" ]; then
  (cd "$repo/tests/validator" && npm install --no-audit --no-fund --silent)
fi
node "$repo/tests/validator/validate.mjs" "${files[@]}" > "$out/validator.txt" ||
  { cat "$out/validator.txt"; exit 1; }
validated=$(wc -l < "$out/validator.txt")
echo "$validated files: 0 errors, 0 warnings"

# The drawing page in Chromium, with real pointer events: the walker drawn stroke by stroke
# at its own pace (annotations with a pen's pressure), the ground dragged, saved, converted
# through `doodle draw`; a rig error marked on its stroke; the page opened as a file.
echo "== the drawing page in headless Chromium"
node "$repo/tests/validator/draw.mjs" "$doodle" "$repo/examples/walker.json" "$out/draw" > "$out/draw.log" 2>&1 ||
  { cat "$out/draw.log"; exit 1; }
grep -c '^ok ' "$out/draw.log" | sed 's/$/ checks of the page passed/'
node "$repo/tests/validator/validate.mjs" "$out/draw/converted.glb" "$out/draw/saved.glb" > "$out/validator.txt" ||
  { cat "$out/validator.txt"; exit 1; }
echo "the page's .glb and the saved log's: 0 errors, 0 warnings"
# Kept for a look: the page after drawing, after converting, and with the rig error.
mkdir -p "$repo/target/draw"
cp "$out"/draw/draw-*.png "$repo/target/draw/"

# Lean files leave glTF-Transform's resample (tolerance 1e-4) next to nothing: under 2% of the
# walker's keys, and of any file's under 0.5% beyond the keys that hold neighbouring rotations
# within 20° for Blender's component-wise interpolation (a flip's steady turn).
echo "== glTF-Transform resample finds next to nothing to drop"
node "$repo/tests/validator/resample.mjs" 2 0.5 "$out/glb/walker-json.glb"
node "$repo/tests/validator/resample.mjs" 100 0.5 "$out"/glb/*.glb "$out"/engine/*.glb > "$out/resample.txt" ||
  { cat "$out/resample.txt"; exit 1; }
echo "$(wc -l < "$out/resample.txt") files: under 0.5% of keys each beyond the 20° spans and the clips' cut frames"

# three.js's GLTFLoader, in node, plays every animation of every file frame by frame: the
# clips pose as the whole doodle does, and the root stays on the ground under the hips.
echo "== three.js GLTFLoader plays every clip"
node "$repo/tests/validator/three.mjs" "$out"/engine/*.glb "$out/glb/walker-json.glb"

# Babylon.js's glTF loader, in node on its NullEngine: every node under its own name, every
# animation a group of its own name, every joint finite at ten times of each.
echo "== Babylon.js keeps every name and plays every animation"
node "$repo/tests/validator/babylon.mjs" "$out"/engine/*.glb "$out/glb/walker-json.glb"

# Both engines in headless Chromium with their default settings, every animation of every
# example, clip and root-motion file drawn at ten times by a camera on the hips: the body's
# every pixel drawn (as many as with culling off), joints within 1 mm of a reader written
# from the specification, names as written, no error on the page.
echo "== three.js and Babylon.js in Chromium draw the body all clip long"
node "$repo/tests/validator/engines.mjs" "$out"/engine/*.glb "$out"/glb/{walker-json,leaper-json,stomper,casual,flipper}.glb

# PyPI's Blenders live in the checkout's target folder, kept between runs.
echo "== Blender: bones, action, frame range, posed joints within 1 mm"
mapfile -t blenders < <(cd "$repo" && scripts/blenders.sh)
[ "${#blenders[@]}" -ge 2 ] || { echo "tests/run.sh: no Blender to check in" >&2; exit 1; }
checked=0
versions=()
for b in "${blenders[@]}"; do
  kind=${b%% *} path=${b#* }
  if [ "$kind" = python ]; then use=(--blender-python "$path"); else use=(); fi
  : > "$out/seen.txt"
  for f in "${files[@]}"; do
    "$doodle" check "$f" --blender "${use[@]}" > "$out/check.txt" 2>&1 || { cat "$out/check.txt"; exit 1; }
    grep -h '^  blender ' "$out/check.txt" >> "$out/seen.txt"
    checked=$((checked + 1))
  done
  version=$(sed -n '1s/^  blender \(.*\): [0-9]* bones.*/\1/p' "$out/seen.txt")
  versions+=("$version")
  worst=$(awk '{ for (i = 1; i < NF; i++) if ($i == "within" && $(i + 1) > m) m = $(i + 1) } END { print m }' "$out/seen.txt")
  echo "Blender $version ($path): ${#files[@]} files, 23 bones and the action each, posed joints within $worst mm"
done

# The README's Blender line imports walker.glb and saves walker.blend; it is run as written
# in every Blender (by bpy's Python with -c), with the option it says Blender 3.4 needs there.
echo "== the README's Blender line, as written"
expr=$(sed -n 's/^blender -b --python-expr "\(.*\)"$/\1/p' README.md | head -1)
[ -n "$expr" ] || { echo "the README has no 'blender -b --python-expr \"…\"' line" >&2; exit 1; }
blend_has="import bpy, os
bpy.ops.wm.open_mainfile(filepath=os.path.abspath('walker.blend'))
arm = [o for o in bpy.data.objects if o.type == 'ARMATURE']
print('BLEND %d bones, %d actions' % (len(arm[0].data.bones) if len(arm) == 1 else -1, len(bpy.data.actions)))"
for b in "${blenders[@]}"; do
  kind=${b%% *} path=${b#* }
  rm -f "$out/readme/walker.blend"
  if [ "$kind" = python ]; then
    (cd "$out/readme" && "$path" -c "$expr" > "$out/blend.txt" 2>&1) || { cat "$out/blend.txt"; exit 1; }
  else
    flat=${expr/filepath=\'walker.glb\')/filepath=\'walker.glb\', import_shading=\'FLAT\')}
    (cd "$out/readme" && "$path" -b --python-expr "$flat" > "$out/blend.txt" 2>&1) ||
      { cat "$out/blend.txt"; exit 1; }
  fi
  [ -s "$out/readme/walker.blend" ] || { cat "$out/blend.txt"; echo "no walker.blend from $path" >&2; exit 1; }
  # What an animator opens: the armature with its 23 bones (root and the body's 22) and the action.
  if [ "$kind" = python ]; then run=("$path" -c); else run=("$path" -b --python-expr); fi
  (cd "$out/readme" && "${run[@]}" "$blend_has" > "$out/blend.txt" 2>&1) || { cat "$out/blend.txt"; exit 1; }
  grep -q -x 'BLEND 23 bones, 1 actions' "$out/blend.txt" ||
    { cat "$out/blend.txt"; echo "walker.blend from $path lacks the armature or its action" >&2; exit 1; }
  checked=$((checked + 1))
done
echo "walker.blend saved by each of: ${versions[*]}"

# The Blender add-on as `doodle blender-addon` writes it, installed from its zip in every
# Blender (an extension from 4.2, a legacy add-on before), each in user folders of its own:
# the import operator on every example, the Grease Pencil operator on a drawing made from the
# walker's strokes, and the scenes they set up (tests/blender/addon_test.py).
echo "== the Blender add-on: install, import every example, animate a Grease Pencil drawing"
python3 "$repo/tests/blender/bridge_test.py" "$doodle" "$repo/examples/walker.json"
"$doodle" blender-addon -o "$out/motion_doodles.zip" > /dev/null
sketches=("$repo/examples/walker.json")
for f in "$repo"/examples/*.json "$repo"/examples/*.svg "$repo"/examples/*.ndjson; do
  [ "$f" = "$repo/examples/walker.json" ] || sketches+=("$f")
done
for b in "${blenders[@]}"; do
  kind=${b%% *} path=${b#* }
  resources=$(mktemp -d)
  if [ "$kind" = python ]; then
    run=("$path" "$repo/tests/blender/addon_test.py")
  else
    run=("$path" -b --factory-startup --python "$repo/tests/blender/addon_test.py" --)
  fi
  BLENDER_USER_RESOURCES=$resources "${run[@]}" "$out/motion_doodles.zip" "$doodle" "${sketches[@]}" \
    > "$out/addon.txt" 2>&1 || { cat "$out/addon.txt"; exit 1; }
  grep -h '^ADDON ' "$out/addon.txt" | sed 's/^ADDON /Blender /'
  grep -q '^ADDON .*; ok$' "$out/addon.txt" || { cat "$out/addon.txt"; exit 1; }
  rm -rf "$resources"
  checked=$((checked + 1))
done

echo "== Blender versions checked: ${versions[*]}"
cd "$repo"
rm -rf "$suite/repo"
# One closing line for the whole suite: every test, plus every file validated and checked.
awk -v extra=$((validated + checked)) '/^test result:/ { p += $4; f += $6 } END { printf "tests: %d passed, %d failed\n", p + extra, f }' "$out/test.log"
