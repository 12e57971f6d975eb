#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Checks the arm64 packages (scripts/package.sh --arch arm64) on an amd64 machine without
# installing them: their control data; that /usr/bin/panonav is an AArch64 ELF whose every
# NEEDED library is an AArch64 file of an installed :arm64 package named in Depends (so no host
# library was linked and Depends are right), with no RPATH and no build path in it; then, from the
# packages extracted into a temporary root, under qemu-aarch64: --version, the main job (a replay
# of the packaged sample frames with the packaged model, to a CAN log), `run --check` on the
# packaged /etc configuration, and a consumer of libpanonav-dev cross-built through pkg-config
# and through find_package.
# Needs scripts/install-deps.sh --arm64-packages (qemu-user, the cross compiler, the :arm64
# libraries in /usr/lib/aarch64-linux-gnu and yaml-cpp's unpacked CMake files).
# Usage: scripts/check-deb-arm64.sh dist/panonav_<version>_arm64.deb dist/libpanonav-dev_<version>_arm64.deb
set -euo pipefail
cd "$(dirname "$0")/.."
usage="usage: scripts/check-deb-arm64.sh dist/panonav_<version>_arm64.deb dist/libpanonav-dev_<version>_arm64.deb"
[ $# -eq 2 ] || { echo "$usage" >&2; exit 2; }
prog_deb="" dev_deb=""
for f in "$@"; do
  [ -f "$f" ] || { echo "check-deb-arm64.sh: no file $f" >&2; exit 2; }
  case "$(dpkg-deb --field "$f" Package)" in
    panonav) prog_deb=$(realpath "$f") ;;
    libpanonav-dev) dev_deb=$(realpath "$f") ;;
    *) echo "check-deb-arm64.sh: $f is neither panonav nor libpanonav-dev" >&2; exit 2 ;;
  esac
done
[ -n "$prog_deb" ] && [ -n "$dev_deb" ] || { echo "$usage" >&2; exit 2; }
for tool in qemu-aarch64 aarch64-linux-gnu-readelf aarch64-linux-gnu-g++ file pkg-config cmake; do
  command -v "$tool" >/dev/null ||
    { echo "check-deb-arm64.sh: $tool not found (scripts/install-deps.sh --arm64-packages)" >&2; exit 1; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
say() { echo "check-deb-arm64: $*"; }
fail() { echo "check-deb-arm64.sh: $*" >&2; exit 1; }
triplet=aarch64-linux-gnu

for deb in "$prog_deb" "$dev_deb"; do
  a=$(dpkg-deb --field "$deb" Architecture)
  [ "$a" = arm64 ] || fail "$(basename "$deb") has Architecture: $a, not arm64"
done
say "Architecture: arm64 (both packages)"
dpkg-deb --info "$prog_deb" conffiles | grep -qx /etc/panonav/panonav.yaml ||
  fail "panonav's conffiles does not list /etc/panonav/panonav.yaml"
depends=$(dpkg-deb --field "$prog_deb" Depends)
dev_depends=$(dpkg-deb --field "$dev_deb" Depends)
say "panonav Depends: $depends"
say "libpanonav-dev Depends: $dev_depends"

root=$tmp/root
dpkg-deb -x "$prog_deb" "$root"
dpkg-deb -x "$dev_deb" "$root"
exe=$root/usr/bin/panonav
file -b "$exe" | grep -q "ELF 64-bit LSB .*ARM aarch64" || fail "/usr/bin/panonav is not an AArch64 ELF: $(file -b "$exe")"
aarch64-linux-gnu-readelf -h "$exe" | grep -q "Machine: *AArch64" || fail "/usr/bin/panonav: readelf Machine is not AArch64"
aarch64-linux-gnu-readelf -l "$exe" | grep -q "interpreter: /lib/ld-linux-aarch64.so.1" ||
  fail "/usr/bin/panonav's interpreter is not /lib/ld-linux-aarch64.so.1"
say "/usr/bin/panonav: $(file -b "$exe" | cut -d, -f1-2)"
aarch64-linux-gnu-readelf -d "$exe" >"$tmp/dynamic.txt"
if grep -q -e "(RPATH)" -e "(RUNPATH)" "$tmp/dynamic.txt"; then
  fail "/usr/bin/panonav has an RPATH/RUNPATH: $(grep -e RPATH -e RUNPATH "$tmp/dynamic.txt")"
fi
needed=$(sed -n 's/.*(NEEDED).*\[\(.*\)\]$/\1/p' "$tmp/dynamic.txt")
[ -n "$needed" ] || fail "/usr/bin/panonav lists no NEEDED libraries"
depend_names=$(tr ',|' '\n\n' <<<"$depends" | sed -e 's/(.*)//' -e 's/^ *//' -e 's/ *$//')
# Each library where the arm64 dynamic loader finds it, an AArch64 file, owned by an installed
# :arm64 package that Depends names (unqualified: an arm64 package's Depends are arm64 ones).
for soname in $needed; do
  lib=""
  for dir in /usr/lib/$triplet /lib/$triplet; do
    [ -e "$dir/$soname" ] && { lib=$dir/$soname; break; }
  done
  [ -n "$lib" ] || fail "NEEDED $soname is in neither /usr/lib/$triplet nor /lib/$triplet"
  aarch64-linux-gnu-readelf -h "$(realpath "$lib")" | grep -q "Machine: *AArch64" || fail "$lib is not AArch64"
  # With merged /usr a package may record /lib/... or /usr/lib/..., the link or its target.
  owner=""
  for path in /usr/lib/$triplet/$soname /lib/$triplet/$soname "$(realpath "$lib")" \
              "/lib/$triplet/$(basename "$(realpath "$lib")")"; do
    owner=$( (dpkg -S "$path" 2>/dev/null || true) | sed -n 's/^\([^:, ]*\):arm64: .*/\1/p' | head -n 1)
    [ -z "$owner" ] || break
  done
  [ -n "$owner" ] || fail "no installed :arm64 package owns $lib (NEEDED $soname)"
  grep -qxF "$owner" <<<"$depend_names" || fail "NEEDED $soname is $owner:arm64's, which Depends does not name"
  echo "  NEEDED $soname: $lib ($owner:arm64)"
done
grep -q -e "-cross" -e ":amd64" <<<"$depends" && fail "Depends names a cross-toolchain or amd64 package: $depends"
say "every NEEDED library is AArch64, from an :arm64 package in Depends; no RPATH"
if grep -q -a -F "$PWD" "$exe"; then
  fail "the packaged panonav holds the build path $PWD"
fi
[ -f "$root/usr/lib/$triplet/libpanonav.a" ] || fail "libpanonav-dev has no /usr/lib/$triplet/libpanonav.a"
for a in "$root/usr/lib/$triplet"/*.a; do
  machines=$(aarch64-linux-gnu-readelf -h "$a" | sed -n 's/^ *Machine: *//p' | sort -u)
  [ "$machines" = AArch64 ] || fail "$(basename "$a") holds objects for: $machines"
done
say "no build path in /usr/bin/panonav; the static libraries hold AArch64 objects only"

# The program from the extracted tree (its data is bin/../share/panonav there) on Debian's arm64
# runtime, as on the robot: loader, libc and the rest from the :arm64 packages (-L /, no prefix).
# Not -L /usr/aarch64-linux-gnu: the cross toolchain's loader with libc6:arm64's libc hangs in
# the first pthread_create.
qemu=(qemu-aarch64 -L /)
"${qemu[@]}" "$exe" --version | head -n 1 | sed 's/^/check-deb-arm64: /'
(cd "$tmp" && "${qemu[@]}" "$exe" replay --out "$tmp/replay" --threads 2 >"$tmp/replay.txt" 2>&1) ||
  { cat "$tmp/replay.txt" >&2; fail "replay under qemu-aarch64 failed"; }
grep -q "8 frames: latency" "$tmp/replay.txt" || { cat "$tmp/replay.txt" >&2; fail "replay did not print '8 frames: latency'"; }
grep -q "share/panonav/models/room-lite-int8.safetensors" "$tmp/replay.txt" ||
  { cat "$tmp/replay.txt" >&2; fail "replay did not use the packaged model room-lite-int8"; }
[ -s "$tmp/replay/can.log" ] || fail "replay wrote no CAN log ($tmp/replay/can.log)"
say "replay under qemu-aarch64: $(grep -m1 "8 frames: latency" "$tmp/replay.txt"); can.log $(wc -l <"$tmp/replay/can.log") frames"
# /etc/panonav/panonav.yaml names /usr/share/panonav/...: with the extracted root as qemu's
# prefix, absolute paths resolve inside it first (then on this machine), as if installed.
(cd "$tmp" && qemu-aarch64 -L "$root" "$exe" run --config /etc/panonav/panonav.yaml --check >"$tmp/check.txt" 2>&1) ||
  { cat "$tmp/check.txt" >&2; fail "run --check on the packaged /etc/panonav/panonav.yaml failed"; }
say "run --check passes on the packaged /etc/panonav/panonav.yaml"

# libpanonav-dev: a consumer cross-built with pkg-config (the packaged panonav.pc, its
# Requires.private from the arm64 .pc files) and with find_package, each run under qemu.
pcdirs=$root/usr/lib/$triplet/pkgconfig:/usr/lib/$triplet/pkgconfig:/usr/share/pkgconfig
grep -qx "prefix=/usr" "$root/usr/lib/$triplet/pkgconfig/panonav.pc" || fail "panonav.pc's prefix is not /usr"
read -r -a flags <<<"$(PKG_CONFIG_LIBDIR=$pcdirs PKG_CONFIG_SYSROOT_DIR=$root pkg-config --static --cflags --libs panonav)"
aarch64-linux-gnu-g++ -std=c++20 -O1 examples/embed/main.cpp "${flags[@]}" -o "$tmp/consumer-pc" ||
  fail "consumer did not link with: pkg-config --static --cflags --libs panonav -> ${flags[*]}"
[ "$("${qemu[@]}" "$tmp/consumer-pc" models/room-lite-int8.safetensors data/scenes "$tmp/embed-pc.log" |
     grep -c ' of 72 sectors free')" = 8 ] || fail "examples/embed (pkg-config) did not run 8 frames"
say "pkg-config consumer (${flags[*]//"$root"/ROOT}) cross-built and ran"
cmake -S examples/embed -B "$tmp/consumer" -G Ninja -DCMAKE_TOOLCHAIN_FILE="$PWD/toolchains/aarch64-linux-gnu.cmake" \
  -DCMAKE_PREFIX_PATH="$root/usr" >/dev/null
cmake --build "$tmp/consumer" >/dev/null
grep -q "panonav_DIR:PATH=$root/usr/lib/$triplet/cmake/panonav" "$tmp/consumer/CMakeCache.txt" ||
  fail "find_package(panonav) did not find the packaged CMake files"
[ "$("${qemu[@]}" "$tmp/consumer/embed" models/room-lite-int8.safetensors data/scenes "$tmp/embed.log" |
     grep -c ' of 72 sectors free')" = 8 ] || fail "examples/embed (find_package) did not run 8 frames"
say "find_package(panonav) consumer cross-built and ran; all checks passed"
