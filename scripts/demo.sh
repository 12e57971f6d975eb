#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Sets up a fresh machine, builds panonav and runs the main job: the shipped sample frames
# (data/scenes) through the shipped int8 default model (models/room-lite-int8.safetensors) to free-space
# sectors and CAN frames, with the daemon's own code path (`panonav replay`).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DPANONAV_BUILD_CLI=ON
cmake --build build -j"$(nproc)" --target panonav_cli
build/bin/panonav replay --model "${PANONAV_MODEL:-models/room-lite-int8.safetensors}" \
  --frames "${PANONAV_FRAMES:-data/scenes}" --out out/replay --threads "$(nproc)"
