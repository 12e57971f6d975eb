#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs a panonav .deb (scripts/package.sh) on this machine with apt-get, which resolves the
# Depends dpkg-shlibdeps computed, and checks what it installed: the program runs the main job
# from / with its installed model and frames, the /etc configuration passes `run --check` and
# names an installed model, the conffile, the service user, the unit (systemd-analyze verify),
# find_package(panonav) from /usr. Then removes it (the conffile must stay), purges it, and
# deletes the user if this script's install made it, leaving the machine as it was.
# Usage (as root): scripts/check-deb.sh dist/panonav_<version>_<arch>.deb
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -ne 1 ] || [ ! -f "$1" ]; then
  echo "usage: scripts/check-deb.sh dist/panonav_<version>_<arch>.deb (exactly one file)" >&2
  exit 2
fi
deb=$(realpath "$1")
[ "$(id -u)" -eq 0 ] || { echo "check-deb.sh: run as root (it installs the package)" >&2; exit 2; }
if dpkg-query -W -f='${Status}' panonav 2>/dev/null | grep -q "ok installed"; then
  echo "check-deb.sh: panonav is already installed here; remove it first" >&2
  exit 2
fi
user_existed=0
getent passwd panonav >/dev/null && user_existed=1
tmp=$(mktemp -d)
cleanup() {
  if dpkg-query -W -f='${Status}' panonav 2>/dev/null | grep -q -e "ok installed" -e "config-files"; then
    DEBIAN_FRONTEND=noninteractive apt-get purge -y -qq panonav >/dev/null || true
  fi
  if [ "$user_existed" = 0 ] && getent passwd panonav >/dev/null; then userdel panonav || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
say() { echo "check-deb: $*"; }

# The package's own control data.
dpkg-deb --info "$deb" conffiles | grep -qx /etc/panonav/panonav.yaml
say "conffiles lists /etc/panonav/panonav.yaml"
say "Depends: $(dpkg-deb --field "$deb" Depends)"

DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "$deb" >"$tmp/apt.log" 2>&1 ||
  { cat "$tmp/apt.log" >&2; exit 1; }
say "installed $(dpkg-query -W -f='${Package} ${Version} ${Architecture}' panonav)"
dpkg-query -W -f='${Conffiles}\n' panonav | grep -q "^ /etc/panonav/panonav.yaml "
say "dpkg records /etc/panonav/panonav.yaml as a conffile"

/usr/bin/panonav --version | head -n 1 | sed 's/^/check-deb: /'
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

# The library through find_package, from /usr (as scripts/check-package.sh does from a prefix).
if command -v cmake >/dev/null && command -v c++ >/dev/null; then
  cmake -S tests/package -B "$tmp/consumer" -G Ninja >/dev/null
  cmake --build "$tmp/consumer" >/dev/null
  "$tmp/consumer/consumer" tests/fixtures/parity/tiny50/model.safetensors >/dev/null
  grep -q "panonav_DIR:PATH=/usr/lib/.*/cmake/panonav" "$tmp/consumer/CMakeCache.txt"
  say "find_package(panonav) consumer built against /usr and ran"
fi

# Remove keeps the edited-or-not conffile; purge takes it.
DEBIAN_FRONTEND=noninteractive apt-get remove -y -qq panonav >"$tmp/apt.log" 2>&1 ||
  { cat "$tmp/apt.log" >&2; exit 1; }
test ! -e /usr/bin/panonav && test ! -e "$unit"
test -f /etc/panonav/panonav.yaml
say "apt-get remove: program and unit gone, conffile kept"
DEBIAN_FRONTEND=noninteractive apt-get purge -y -qq panonav >"$tmp/apt.log" 2>&1 ||
  { cat "$tmp/apt.log" >&2; exit 1; }
test ! -e /etc/panonav/panonav.yaml
say "apt-get purge: conffile gone; all checks passed"
