#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs the Debian packages panonav builds, tests and cross-compiles with (run as root).
# Usage: scripts/install-deps.sh [--cross] [--fuzz] [--package] [--assets]
set -euo pipefail
assets=0
pkgs=(cmake ninja-build g++ ccache pkg-config libgtest-dev googletest libbenchmark-dev
      libeigen3-dev libpng-dev libjpeg-dev libcamera-dev libyaml-cpp-dev libsystemd-dev python3-torch
      python3-numpy python3-pil can-utils iproute2 dpkg-dev file libembree-dev libzip-dev)
for arg in "$@"; do
  case "$arg" in
    --cross) pkgs+=(g++-aarch64-linux-gnu qemu-user gcc-arm-none-eabi libnewlib-arm-none-eabi) ;;
    --fuzz) pkgs+=(clang libclang-rt-14-dev) ;;
    # scripts/check-deb.sh: systemd-analyze verify and systemd-sysusers on the installed package.
    --package) pkgs+=(systemd) ;;
    # scenegen's photoreal rooms (docs/SCENEGEN.md): furniture catalogues and texture patterns.
    --assets) pkgs+=(sweethome3d-furniture gimp-data); assets=1 ;;
    *) echo "install-deps.sh: unknown option '$arg'" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Sweet Home 3D's own textures (floors, walls, skies) are inside its jar; the program needs Java,
# so the package is fetched from the archive and unpacked, not installed.
if [ "$assets" = 1 ]; then
  dest=${PANONAV_ASSET_DIR:-/var/cache/panonav/sweethome3d}
  if [ ! -f "$dest/usr/share/sweethome3d/sweethome3d.jar" ]; then
    tmp=$(mktemp -d)
    chmod a+rwx "$tmp"  # apt downloads as its own user _apt
    (cd "$tmp" && apt-get download sweethome3d >/dev/null)
    mkdir -p "$dest"
    dpkg-deb -x "$tmp"/sweethome3d_*.deb "$dest"
    rm -rf "$tmp"
  fi
fi
