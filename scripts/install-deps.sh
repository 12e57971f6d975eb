#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs the Debian packages panonav builds, tests and cross-compiles with (run as root).
# Usage: scripts/install-deps.sh [--cross] [--fuzz] [--package] [--arm64-packages] [--web]
#                                [--assets]
set -euo pipefail
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
assets=0
arm64=0
pkgs=(cmake ninja-build g++ ccache pkg-config libgtest-dev googletest libbenchmark-dev
      libeigen3-dev libpng-dev libjpeg-dev libcamera-dev libyaml-cpp-dev libsystemd-dev python3-torch
      python3-numpy python3-pil can-utils iproute2 dpkg-dev file libembree-dev libzip-dev
      libcairo2-dev fonts-dejavu-core libcpp-httplib-dev)
for arg in "$@"; do
  case "$arg" in
    --cross) pkgs+=(g++-aarch64-linux-gnu qemu-user gcc-arm-none-eabi libnewlib-arm-none-eabi) ;;
    --fuzz) pkgs+=(clang libclang-rt-14-dev) ;;
    # scripts/check-deb.sh: systemd-analyze verify and systemd-sysusers on the installed package.
    --package) pkgs+=(systemd) ;;
    # scripts/package.sh --arch arm64 and scripts/check-deb-arm64.sh: the target's libraries
    # (those of the program's features: codecs, systemd, YAML, cairo, cpp-httplib) through
    # Debian multiarch, for the link, for dpkg-shlibdeps (it reads the shlibs/symbols of the
    # installed :arm64 packages, libc6 and libstdc++6 included, not the -cross ones) and for
    # the runs under qemu-aarch64.
    --arm64-packages)
      pkgs+=(g++-aarch64-linux-gnu qemu-user libc6:arm64 libstdc++6:arm64 libgcc-s1:arm64
             libjpeg62-turbo-dev:arm64 libpng-dev:arm64 zlib1g-dev:arm64 libsystemd-dev:arm64
             libyaml-cpp0.7:arm64 libcairo2-dev:arm64 libcpp-httplib-dev:arm64)
      arm64=1 ;;
    # scripts/check-web.sh: the live view in headless Chromium, its metrics through an
    # independent Prometheus parser.
    --web) pkgs+=(chromium python3-prometheus-client curl) ;;
    # scenegen's photoreal rooms (docs/SCENEGEN.md): furniture catalogues and texture patterns.
    --assets) pkgs+=(sweethome3d-furniture gimp-data); assets=1 ;;
    *) echo "install-deps.sh: unknown option '$arg'" >&2; exit 2 ;;
  esac
done
if [ "$arm64" = 1 ] && ! dpkg --print-foreign-architectures | grep -qx arm64; then
  $SUDO dpkg --add-architecture arm64
fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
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

# libyaml-cpp-dev is not Multi-Arch: same in Debian 12: its :arm64 package would remove the
# host's. It is unpacked into a folder instead, with the runtime library its CMake files name,
# at the version of the installed libyaml-cpp0.7:arm64 (what dpkg-shlibdeps and qemu see);
# scripts/package.sh --arch arm64 finds yaml-cpp there.
if [ "$arm64" = 1 ]; then
  sysroot=${PANONAV_ARM64_SYSROOT:-/var/cache/panonav/arm64-sysroot}
  version=$(dpkg-query -W -f='${Version}' libyaml-cpp0.7:arm64)
  if [ "$(cat "$sysroot/.unpacked" 2>/dev/null)" != "libyaml-cpp-dev:arm64 $version" ]; then
    tmp=$(mktemp -d)
    chmod a+rwx "$tmp"  # apt downloads as its own user _apt
    (cd "$tmp" && apt-get download "libyaml-cpp-dev:arm64=$version" "libyaml-cpp0.7:arm64=$version" >/dev/null) ||
      { echo "install-deps.sh: apt-get download libyaml-cpp-dev:arm64=$version failed" >&2; rm -rf "$tmp"; exit 1; }
    $SUDO rm -rf "$sysroot"
    $SUDO mkdir -p "$sysroot"
    for deb in "$tmp"/*.deb; do $SUDO dpkg-deb -x "$deb" "$sysroot"; done
    echo "libyaml-cpp-dev:arm64 $version" | $SUDO tee "$sysroot/.unpacked" >/dev/null
    rm -rf "$tmp"
  fi
fi
