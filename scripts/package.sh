#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Builds the Debian packages dist/panonav_<version>_<arch>.deb (program, configuration, unit,
# data, docs) and dist/libpanonav-dev_<version>_<arch>.deb (static libraries, headers, CMake and
# pkg-config files) with CPack (cmake/Packaging.cmake): a Release build (prefix /usr, no tests).
# Usage: scripts/package.sh [--arch amd64|arm64] [--build-dir DIR]
#   default arch: this machine's; arm64 cross-compiles with toolchains/aarch64-linux-gnu.cmake
#   (after scripts/install-deps.sh --arm64-packages). Default DIR: build-package[-<arch>].
# Needs dpkg-dev (dpkg-shlibdeps computes panonav's Depends). Check the result with
# scripts/check-deb.sh (this machine's architecture) or scripts/check-deb-arm64.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
host_arch=$(dpkg --print-architecture)
arch=$host_arch
build=""
while [ $# -gt 0 ]; do
  case "$1" in
    --arch) [ $# -ge 2 ] || { echo "package.sh: --arch needs a value" >&2; exit 2; }
            arch=$2; shift 2 ;;
    --arch=*) arch=${1#--arch=}; shift ;;
    --build-dir) [ $# -ge 2 ] || { echo "package.sh: --build-dir needs a value" >&2; exit 2; }
                 build=$2; shift 2 ;;
    --build-dir=*) build=${1#--build-dir=}; shift ;;
    -h|--help) sed -n 3,10p "$0"; exit 0 ;;
    *) echo "package.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
command -v dpkg-shlibdeps >/dev/null || {
  echo "package.sh: dpkg-shlibdeps not found (apt-get install dpkg-dev, or scripts/install-deps.sh)" >&2
  exit 1
}
cross=()
if [ "$arch" = "$host_arch" ]; then
  build=${build:-build-package}
elif [ "$arch" = arm64 ]; then
  build=${build:-build-package-arm64}
  fix="run scripts/install-deps.sh --arm64-packages"
  for tool in aarch64-linux-gnu-g++ aarch64-linux-gnu-objdump aarch64-linux-gnu-strip; do
    command -v "$tool" >/dev/null || { echo "package.sh: $tool not found ($fix)" >&2; exit 1; }
  done
  dpkg --print-foreign-architectures | grep -qx arm64 ||
    { echo "package.sh: dpkg has no foreign architecture arm64 ($fix)" >&2; exit 1; }
  for p in libc6:arm64 libstdc++6:arm64 libpng-dev:arm64 libjpeg62-turbo-dev:arm64 \
           libsystemd-dev:arm64 libyaml-cpp0.7:arm64; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
      { echo "package.sh: $p is not installed ($fix)" >&2; exit 1; }
  done
  # yaml-cpp's headers and CMake files, unpacked by install-deps.sh (libyaml-cpp-dev is not
  # Multi-Arch: same, so its :arm64 package cannot be installed beside the host's).
  sysroot=${PANONAV_ARM64_SYSROOT:-/var/cache/panonav/arm64-sysroot}
  [ -f "$sysroot/usr/lib/aarch64-linux-gnu/cmake/yaml-cpp/yaml-cpp-config.cmake" ] ||
    { echo "package.sh: no arm64 yaml-cpp CMake package under $sysroot ($fix)" >&2; exit 1; }
  # GNUInstallDirs picks the multiarch libdir only when not cross-compiling.
  cross=(-DCMAKE_TOOLCHAIN_FILE="$PWD/toolchains/aarch64-linux-gnu.cmake"
         -DCMAKE_PREFIX_PATH="$sysroot/usr" -DCMAKE_INSTALL_LIBDIR=lib/aarch64-linux-gnu)
  # dpkg-shlibdeps (run by cpack) then reads the arm64 libraries' shlibs and symbols files and
  # uses aarch64-linux-gnu-objdump.
  export DEB_HOST_ARCH=arm64
else
  echo "package.sh: --arch $arch not supported (this machine builds $host_arch, or arm64 cross)" >&2
  exit 2
fi
jobs=$(nproc)
nice cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX=/usr \
  -DPANONAV_BUILD_TESTS=OFF -DPANONAV_BUILD_CLI=ON -DPANONAV_WITH_SYSTEMD=ON -DPANONAV_PACKAGE=ON \
  -DPANONAV_PACKAGE_ARCH="$arch" "${cross[@]}" >/dev/null
nice cmake --build "$build" -j"$jobs"
rm -rf "$build/_CPack_Packages" "$build"/*.deb
(cd "$build" && nice cpack -G DEB >cpack.log 2>&1) || { cat "$build/cpack.log" >&2; exit 1; }
# dist/ holds this architecture's packages (scripts/check-deb.sh dist/*_amd64.deb): older ones go.
mkdir -p dist
rm -f dist/panonav_*_"$arch".deb dist/libpanonav-dev_*_"$arch".deb
for name in panonav libpanonav-dev; do
  deb_name=$(cd "$build" && ls "$name"_*_"$arch".deb)
  mv -f "$build/$deb_name" dist/
  deb=dist/$deb_name
  echo "package: $deb ($(du -h "$deb" | cut -f1))"
  dpkg-deb --field "$deb" | sed -e '/^$/d' -e 's/^/  /'
  files=$(dpkg-deb --contents "$deb" | awk '{print $6}' | grep -v '/$')
  count() { grep -c "^\./$1/." <<<"$files" || true; }
  echo "contents: $(wc -l <<<"$files") files (headers, sample frames and docs counted):"
  grep -v -e '^./usr/include/panonav/.' -e '^./usr/share/panonav/data/scenes/.' \
          -e '^./usr/share/doc/panonav/.' <<<"$files" | sed 's/^\./  /'
  if [ "$name" = panonav ]; then
    echo "  /usr/share/panonav/data/scenes: $(count usr/share/panonav/data/scenes) files;" \
         "/usr/share/doc/panonav: $(count usr/share/doc/panonav) files (copyright, README.md, docs)"
  else
    echo "  /usr/include/panonav: $(count usr/include/panonav) headers"
  fi
done
