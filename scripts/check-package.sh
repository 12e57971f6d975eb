#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs the build in build/ (or $1) to a temporary prefix, then builds the examples against it
# as separate projects (find_package, installed headers only) and runs them: examples/embed
# (camera -> engine -> sectors -> CAN log) on the sample frames, examples/motor_guard on its log.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
cmake -S examples/embed -B "$tmp/embed" -G Ninja -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
cmake --build "$tmp/embed" >/dev/null
"$tmp/embed/embed" models/room-lite-int8.safetensors data/scenes "$tmp/embed.log" >"$tmp/embed.txt"
[ "$(grep -c '^frame [0-9]*: [0-9]* of 72 sectors free' "$tmp/embed.txt")" = 8 ] || {
  echo "package check: examples/embed did not report 8 frames of 72 sectors:" >&2
  cat "$tmp/embed.txt" >&2
  exit 1
}
echo "package check: examples/embed built against the installed headers; $(tail -1 "$tmp/embed.txt")"
# The installed program runs the main job from anywhere with its installed model and frames,
# and holds no path of the build or source tree.
if [ -x "$tmp/prefix/bin/panonav" ]; then
  if grep -q -a -F "$PWD" "$tmp/prefix/bin/panonav"; then
    echo "package check: the installed panonav holds the build path $PWD" >&2
    exit 1
  fi
  (cd "$tmp" && "$tmp/prefix/bin/panonav" --version >/dev/null &&
    "$tmp/prefix/bin/panonav" replay --out "$tmp/replay" --threads 2 >"$tmp/replay.txt")
  grep -q "8 frames: latency" "$tmp/replay.txt"
  grep -q "share/panonav/models/room-lite-int8.safetensors" "$tmp/replay.txt"
  echo "package check: the installed panonav replays its installed sample frames from $tmp"
  # The controller's side: the C example against the installed panonav::firmware_if, fed the
  # replay's CAN log; the daemon's STOP scan ends it at 0 m/s.
  cmake -S examples/motor_guard -B "$tmp/guard" -G Ninja -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
  cmake --build "$tmp/guard" >/dev/null
  "$tmp/guard/motor_guard_replay" 1.0 <"$tmp/replay/can.log" >"$tmp/guard.txt"
  grep -q "^scan 8 at" "$tmp/guard.txt"
  grep -q "^final command: 0.00 m/s after 9 scans" "$tmp/guard.txt"
  # The embedding example's log ends with the STOP scan too.
  "$tmp/guard/motor_guard_replay" 1.0 <"$tmp/embed.log" >"$tmp/guard_embed.txt"
  grep -q "^final command: 0.00 m/s after 9 scans" "$tmp/guard_embed.txt"
  echo "package check: examples/motor_guard built against panonav::firmware_if: $(tail -1 "$tmp/guard.txt")"
fi
