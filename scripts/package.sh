#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Builds the Debian package dist/panonav_<version>_<arch>.deb with CPack (cmake/Packaging.cmake):
# a Release build of the program in build-package/ (prefix /usr, no tests), then cpack.
# Usage: scripts/package.sh [--arch amd64]     (default: this machine's dpkg architecture)
# Needs dpkg-dev (dpkg-shlibdeps computes the Depends; scripts/install-deps.sh installs it).
# Check the result with scripts/check-deb.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
host_arch=$(dpkg --print-architecture)
arch=$host_arch
while [ $# -gt 0 ]; do
  case "$1" in
    --arch) [ $# -ge 2 ] || { echo "package.sh: --arch needs a value" >&2; exit 2; }
            arch=$2; shift 2 ;;
    --arch=*) arch=${1#--arch=}; shift ;;
    -h|--help) sed -n 3,7p "$0"; exit 0 ;;
    *) echo "package.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
if [ "$arch" != "$host_arch" ]; then
  if [ "$arch" = arm64 ]; then
    echo "package.sh: --arch arm64 not yet supported: the cross build needs arm64 dev packages (issue 19)" >&2
  else
    echo "package.sh: --arch $arch not supported (this machine builds $host_arch)" >&2
  fi
  exit 2
fi
command -v dpkg-shlibdeps >/dev/null || {
  echo "package.sh: dpkg-shlibdeps not found (apt-get install dpkg-dev, or scripts/install-deps.sh)" >&2
  exit 1
}
build="build-package"
jobs=$(nproc)
nice cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX=/usr \
  -DPANONAV_BUILD_TESTS=OFF -DPANONAV_BUILD_CLI=ON -DPANONAV_PACKAGE=ON \
  -DPANONAV_PACKAGE_ARCH="$arch" >/dev/null
nice cmake --build "$build" -j"$jobs"
rm -rf "$build/_CPack_Packages" "$build"/*.deb
(cd "$build" && nice cpack -G DEB >cpack.log 2>&1) || { cat "$build/cpack.log" >&2; exit 1; }
deb_name=$(cd "$build" && ls panonav_*_"$arch".deb)
# dist/ holds this architecture's one package (scripts/check-deb.sh dist/*.deb): older ones go.
mkdir -p dist
rm -f dist/panonav_*_"$arch".deb
mv -f "$build/$deb_name" dist/
deb=dist/$deb_name
echo "package: $deb ($(du -h "$deb" | cut -f1))"
dpkg-deb --info "$deb"
files=$(dpkg-deb --contents "$deb" | awk '{print $6}' | grep -v '/$')
count() { grep -c "^\./$1/." <<<"$files"; }
echo "contents: $(wc -l <<<"$files") files (headers, sample frames and docs counted):"
grep -v -e '^./usr/include/panonav/.' -e '^./usr/share/panonav/data/scenes/.' \
        -e '^./usr/share/doc/panonav/.' <<<"$files" | sed 's/^\./  /'
echo "  /usr/include/panonav: $(count usr/include/panonav) headers;" \
     "/usr/share/panonav/data/scenes: $(count usr/share/panonav/data/scenes) files;" \
     "/usr/share/doc/panonav: $(count usr/share/doc/panonav) files (copyright, README.md, docs)"
