#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs the panonav and libpanonav-dev packages (scripts/package.sh) on this machine with
# apt-get, which resolves the Depends, and checks what it installed: the program runs the main
# job from / with its installed model and frames, the /etc configuration passes `run --check`
# and names an installed model, the conffile, the service user, the unit (systemd-analyze
# verify); the split (headers and libraries in libpanonav-dev only); consumers of the library
# built against /usr with find_package(panonav) and with pkg-config (`--static`), and the C
# motor guard with pkg-config's panonav_firmware_if. Then removes them (the conffile must stay),
# purges them, and deletes the user if this script's install made it, leaving the machine as it
# was. Packages for another architecture: scripts/check-deb-arm64.sh.
# Usage (as root): scripts/check-deb.sh dist/panonav_<version>_<arch>.deb dist/libpanonav-dev_<version>_<arch>.deb
set -euo pipefail
cd "$(dirname "$0")/.."
usage="usage: scripts/check-deb.sh dist/panonav_<version>_<arch>.deb dist/libpanonav-dev_<version>_<arch>.deb"
[ $# -eq 2 ] || { echo "$usage" >&2; exit 2; }
deb="" dev_deb=""
for f in "$@"; do
  [ -f "$f" ] || { echo "check-deb.sh: no file $f" >&2; exit 2; }
  case "$(dpkg-deb --field "$f" Package)" in
    panonav) deb=$(realpath "$f") ;;
    libpanonav-dev) dev_deb=$(realpath "$f") ;;
    *) echo "check-deb.sh: $f is neither panonav nor libpanonav-dev" >&2; exit 2 ;;
  esac
  a=$(dpkg-deb --field "$f" Architecture)
  if [ "$a" != "$(dpkg --print-architecture)" ]; then
    echo "check-deb.sh: $f is for $a, not this machine ($(dpkg --print-architecture)); for arm64 use scripts/check-deb-arm64.sh" >&2
    exit 2
  fi
done
[ -n "$deb" ] && [ -n "$dev_deb" ] || { echo "$usage" >&2; exit 2; }
[ "$(id -u)" -eq 0 ] || { echo "check-deb.sh: run as root (it installs the packages)" >&2; exit 2; }
installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q -e "ok installed" -e "config-files"; }
for p in panonav libpanonav-dev; do
  if installed "$p"; then
    echo "check-deb.sh: $p is already installed here; purge it first" >&2
    exit 2
  fi
done
user_existed=0
getent passwd panonav >/dev/null && user_existed=1
tmp=$(mktemp -d)
cleanup() {
  local p
  for p in panonav libpanonav-dev; do
    if installed "$p"; then
      DEBIAN_FRONTEND=noninteractive apt-get purge -y -qq "$p" >/dev/null || true
    fi
  done
  if [ "$user_existed" = 0 ] && getent passwd panonav >/dev/null; then userdel panonav || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
say() { echo "check-deb: $*"; }

# The package's own control data.
dpkg-deb --info "$deb" conffiles | grep -qx /etc/panonav/panonav.yaml
say "conffiles lists /etc/panonav/panonav.yaml"
say "panonav Depends: $(dpkg-deb --field "$deb" Depends)"
say "libpanonav-dev Depends: $(dpkg-deb --field "$dev_deb" Depends)"

DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "$deb" "$dev_deb" >"$tmp/apt.log" 2>&1 ||
  { cat "$tmp/apt.log" >&2; exit 1; }
say "installed $(dpkg-query -W -f='${Package} ${Version} ${Architecture}\n' panonav libpanonav-dev | paste -sd, - | sed 's/,/, /')"
if dpkg -L panonav | grep -q -e "^/usr/include/." -e "\.a$" -e "/cmake/" -e "/pkgconfig/"; then
  echo "check-deb.sh: panonav holds library files: $(dpkg -L panonav | grep -e "^/usr/include/." -e "\.a$" -e /cmake/ -e /pkgconfig/ | head -n 3)" >&2
  exit 1
fi
if dpkg -L libpanonav-dev | grep -q -e "^/usr/bin/" -e "^/usr/share/panonav/" -e "^/etc/"; then
  echo "check-deb.sh: libpanonav-dev holds program files" >&2
  exit 1
fi
say "split: headers, static libraries, CMake and pkg-config files in libpanonav-dev only"
dpkg-query -W -f='${Conffiles}\n' panonav | grep -q "^ /etc/panonav/panonav.yaml "
say "dpkg records /etc/panonav/panonav.yaml as a conffile"

/usr/bin/panonav --version | head -n 1 | sed 's/^/check-deb: /'
if grep -q -a -F "$PWD" /usr/bin/panonav; then
  echo "check-deb.sh: the packaged panonav holds the build path $PWD" >&2
  exit 1
fi
# The main job from /, with no model or frames named: the installed share/panonav.
(cd / && panonav replay --out "$tmp/replay" --threads 2 >"$tmp/replay.txt" 2>&1) ||
  { cat "$tmp/replay.txt" >&2; exit 1; }
grep -q "8 frames: latency" "$tmp/replay.txt"
grep -q "/usr/share/panonav/models/room-lite-int8.safetensors" "$tmp/replay.txt"
say "replay from /: $(grep -m1 "8 frames: latency" "$tmp/replay.txt")"

# The /etc configuration: parses and checks, and its model is one the package installed.
(cd / && panonav run --config /etc/panonav/panonav.yaml --check)
model=$(sed -n 's/^  path: //p' /etc/panonav/panonav.yaml | head -n 1 | sed 's/ *#.*//')
case "$model" in
  /usr/share/panonav/models/*) ;;
  *) echo "check-deb.sh: /etc/panonav/panonav.yaml model.path '$model' is not absolute under /usr/share/panonav/models" >&2; exit 1 ;;
esac
dpkg -S "$model" >/dev/null
say "run --check passes on /etc/panonav/panonav.yaml; model.path $model is packaged"
if [ "$(sed -n 's/^  precision: *\([a-z0-9]*\).*/\1/p' /etc/panonav/panonav.yaml)" = fp32 ]; then
  case "$model" in *int8*) echo "check-deb.sh: precision fp32 with an int8 model" >&2; exit 1 ;; esac
fi

# The service user from sysusers.d (made by the postinst where systemd-sysusers exists).
if command -v systemd-sysusers >/dev/null; then
  id panonav | grep -q "(video)"
  say "user: $(id panonav)"
else
  say "no systemd-sysusers here: the service user was not created (needs systemd)"
fi

# The unit: errors fail, and so do the lines it ignores ("$unit:LINE: ... ignoring", which
# verify reports with status 0); other warnings are printed. It needs no running systemd.
unit=/usr/lib/systemd/system/panonav.service
grep -q "^Documentation=file:///usr/share/doc/panonav/USER_GUIDE.md" "$unit"
test -f /usr/share/doc/panonav/USER_GUIDE.md
test -f /usr/share/doc/panonav/copyright
if command -v systemd-analyze >/dev/null; then
  if ! systemd-analyze verify "$unit" >"$tmp/verify.txt" 2>&1 ||
     grep -q "^$unit:[0-9]*:" "$tmp/verify.txt"; then
    cat "$tmp/verify.txt" >&2
    echo "check-deb.sh: systemd-analyze verify $unit failed" >&2
    exit 1
  fi
  say "systemd-analyze verify $unit: ok$( [ -s "$tmp/verify.txt" ] && echo ", warnings:")"
  sed 's/^/  /' "$tmp/verify.txt"
else
  say "no systemd-analyze here: unit not verified"
fi

# The library through find_package and through pkg-config, from /usr (as scripts/check-package.sh
# does from a prefix); the motor guard (C99) through panonav_firmware_if.pc, fed the replay's log.
if command -v cmake >/dev/null && command -v c++ >/dev/null; then
  cmake -S examples/embed -B "$tmp/consumer" -G Ninja >/dev/null
  cmake --build "$tmp/consumer" >/dev/null
  [ "$("$tmp/consumer/embed" models/room-lite-int8.safetensors data/scenes "$tmp/embed.log" |
       grep -c ' of 72 sectors free')" = 8 ]
  grep -q "panonav_DIR:PATH=/usr/lib/.*/cmake/panonav" "$tmp/consumer/CMakeCache.txt"
  say "find_package(panonav): examples/embed built against /usr and ran 8 frames to CAN"
fi
if command -v pkg-config >/dev/null && command -v c++ >/dev/null; then
  [ "$(pkg-config --variable=prefix panonav)" = /usr ] ||
    { echo "check-deb.sh: panonav.pc's prefix is $(pkg-config --variable=prefix panonav), not /usr" >&2; exit 1; }
  read -r -a flags <<<"$(pkg-config --static --cflags --libs panonav)"
  c++ -std=c++20 -O1 examples/embed/main.cpp "${flags[@]}" -o "$tmp/consumer-pc" ||
    { echo "check-deb.sh: consumer did not build with pkg-config --static --cflags --libs panonav: ${flags[*]}" >&2; exit 1; }
  [ "$("$tmp/consumer-pc" models/room-lite-int8.safetensors data/scenes "$tmp/embed-pc.log" |
       grep -c ' of 72 sectors free')" = 8 ]
  say "pkg-config consumer (${flags[*]}) built and ran"
  read -r -a flags <<<"$(pkg-config --cflags --libs panonav_firmware_if)"
  cc -std=c99 -Wall -Wextra -Werror -pedantic examples/motor_guard/main.c "${flags[@]}" -o "$tmp/guard"
  "$tmp/guard" 1.0 <"$tmp/replay/can.log" >"$tmp/guard.txt"
  grep -q "^final command: 0.00 m/s after 9 scans" "$tmp/guard.txt" ||
    { cat "$tmp/guard.txt" >&2; echo "check-deb.sh: the motor guard did not stop on the replay's CAN log" >&2; exit 1; }
  say "motor guard built with pkg-config panonav_firmware_if (${flags[*]}): $(tail -1 "$tmp/guard.txt")"
fi

# Remove keeps the edited-or-not conffile; purge takes it.
DEBIAN_FRONTEND=noninteractive apt-get remove -y -qq panonav libpanonav-dev >"$tmp/apt.log" 2>&1 ||
  { cat "$tmp/apt.log" >&2; exit 1; }
test ! -e /usr/bin/panonav && test ! -e "$unit" && test ! -e /usr/include/panonav
test -f /etc/panonav/panonav.yaml
say "apt-get remove: program, unit and library gone, conffile kept"
installed libpanonav-dev && { echo "check-deb.sh: libpanonav-dev left files after apt-get remove" >&2; exit 1; }
DEBIAN_FRONTEND=noninteractive apt-get purge -y -qq panonav >"$tmp/apt.log" 2>&1 ||
  { cat "$tmp/apt.log" >&2; exit 1; }
test ! -e /etc/panonav/panonav.yaml
say "apt-get purge: conffile gone; all checks passed"
