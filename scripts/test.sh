#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Sets up a fresh machine, builds panonav and runs the default test suite (C++ and Python).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --assets  # the photoreal scenes' tests read the furniture catalogues
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)"
/usr/bin/python3 -m unittest discover -s tools/tests -t tools
