#!/usr/bin/env bash
# Finds or installs the Blenders the test suite checks outputs in, and prints one line each:
# `python PATH` for a Python that has PyPI's `bpy` module, `blender PATH` for an executable.
#
# - PyPI's bpy 4.5 LTS and 5.0, each in a virtual environment of its own under
#   target/blender/ (kept between runs; a broken or half-made one is made again). bpy wheels
#   exist for Python 3.11 only: python3.11 is found on the PATH, or installed with apt-get.
# - Debian's Blender (3.4) where `blender` is on the PATH.
#
# Messages go to stderr; the exit status is 1 when a Blender the suite needs cannot be had.
set -euo pipefail
shopt -s inherit_errexit
cd "$(dirname "$0")/.."

have() { command -v "$1" >/dev/null 2>&1; }
say() { echo "scripts/blenders.sh: $*" >&2; }

is_311() { "$1" -c 'import sys, venv; sys.exit(sys.version_info[:2] != (3, 11))' >/dev/null 2>&1; }

find_python311() {
  local p
  for p in python3.11 python3; do
    if have "$p" && is_311 "$p"; then
      command -v "$p"
      return
    fi
  done
  if have apt-get; then
    say "no Python 3.11 with venv on the PATH; installing Debian's python3.11 and python3.11-venv"
    apt-get update -qq >/dev/null
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3.11 python3.11-venv >/dev/null
    if have python3.11 && is_311 python3.11; then
      command -v python3.11
      return
    fi
  fi
  say "PyPI's bpy (Blender 4.5 and 5.0 as Python modules) needs Python 3.11 with its venv module;"
  say "none was found on the PATH and none could be installed: install python3.11 and run again"
  return 1
}

# bpy_env SERIES: the Python of a virtual environment with bpy SERIES.x, made when missing.
bpy_env() {
  local series=$1 dir=target/blender/bpy-$1
  if [ -f "$dir/installed" ] && "$dir/bin/python" -c 'import sys' >/dev/null 2>&1; then
    echo "$PWD/$dir/bin/python"
    return
  fi
  local python311
  python311=$(find_python311)
  rm -rf "$dir"
  mkdir -p "$(dirname "$dir")"
  # The wheel is unpacked beside its download: about 1.4 GB at the peak, 1 GB once installed.
  local free_mb
  free_mb=$(df -Pm "$(dirname "$dir")" | awk 'NR == 2 { print $4 }')
  if [ "${free_mb:-0}" -lt 1500 ]; then
    say "bpy ~=$series.0 needs about 1500 MB free to install into $dir; only ${free_mb:-0} MB are free there: free some space and run again"
    return 1
  fi
  say "installing PyPI's bpy ~=$series.0 into $dir (about 1 GB, once)"
  "$python311" -m venv "$dir"
  "$dir/bin/pip" install --quiet --no-cache-dir --disable-pip-version-check "bpy~=$series.0" >&2
  "$dir/bin/python" -c 'import bpy; print(bpy.app.version_string)' > "$dir/installed"
  echo "$PWD/$dir/bin/python"
}

for series in 4.5 5.0; do
  python=$(bpy_env "$series")
  echo "python $python"
done
if have blender; then
  echo "blender $(command -v blender)"
fi
