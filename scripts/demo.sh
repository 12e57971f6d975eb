#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Sets up a fresh machine, builds panonav and runs the main job on the shipped sample frames.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target panonav_cli
model=${PANONAV_MODEL:-tests/fixtures/parity/tiny18/model.safetensors}
for image in data/*.png; do
  name=$(basename "$image" .png)
  build/panonav infer "$model" "$image" --out "out/demo/$name" --threads "$(nproc)"
done
