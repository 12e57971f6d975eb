#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The long parity test: the published configuration (ResNet-50, 512x256, 116 M parameters),
# random-initialised by the PyTorch reference, run through the C++ engine.
# Usage: run_long_parity.sh PARITY_TEST_BINARY WORK_DIR
set -euo pipefail
bin=$1
work=$2
here=$(cd "$(dirname "$0")/../.." && pwd)
if [ ! -f "$work/published/logits.npy" ]; then
  /usr/bin/python3 "$here/tools/make_parity_fixture.py" --config published --seed 11 \
    --out "$work/published"
fi
PANONAV_PARITY_DIR=$work PANONAV_PARITY_FIXTURES=published "$bin" \
  --gtest_filter='*MatchesPyTorchReference*'
