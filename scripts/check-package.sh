#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs the build in build/ (or $1) to a temporary prefix and builds and runs tests/package, a
# separate project that finds panonav with find_package.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
cmake -S tests/package -B "$tmp/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
cmake --build "$tmp/consumer" >/dev/null
"$tmp/consumer/consumer" tests/fixtures/parity/tiny50/model.safetensors
echo "package check: find_package(panonav) consumer built and ran"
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
  echo "package check: examples/motor_guard built against panonav::firmware_if: $(tail -1 "$tmp/guard.txt")"
fi
