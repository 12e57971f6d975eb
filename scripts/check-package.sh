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
  grep -q "share/panonav/models/demo-lite-int8.safetensors" "$tmp/replay.txt"
  echo "package check: the installed panonav replays its installed sample frames from $tmp"
fi
