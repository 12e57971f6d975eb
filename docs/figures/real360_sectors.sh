#!/bin/bash
# SPDX-License-Identifier: Apache-2.0
# Regenerates docs/figures/real360/NAME.after.json (docs/SECTORS.md, "Real panoramas"): the
# shipped int8 demo model on each real panorama of ../shared/data/real360 (not part of the
# repository, and its images may not be copied into it: only these sector scans are), then
# `panonav sectors` with the mount each was taken at. Then draw the figure with
# docs/figures/make_real_sectors.py. Run from the repository root after building.
set -euo pipefail
src=${1:-../shared/data/real360}
out=docs/figures/real360
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for f in "$src"/*.png "$src"/*.jpg; do
  n=$(basename "${f%.*}")
  # The authors' capture rig (1.3 m) fills the view below 70 degrees of depression; the other
  # panoramas are from tripods of unknown height, taken as 1.6 m.
  case $n in
    captured_*) printf 'mount_height = 1.3\nself_mask_depression_deg = 70\n' > "$tmp/$n.conf" ;;
    *) printf 'mount_height = 1.6\n' > "$tmp/$n.conf" ;;
  esac
  build/bin/panonav infer models/demo-lite-int8.safetensors "$f" --out "$tmp/$n" --threads 2 > /dev/null
  build/bin/panonav sectors "$tmp/$n/depth.npy" "$tmp/$n/labels.png" --config "$tmp/$n.conf" \
    --json > "$out/$n.after.json"
done
