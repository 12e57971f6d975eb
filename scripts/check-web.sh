#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The daemon's live view, end to end (CI): `panonav run` on the sample frames with the web view
# on loopback, checked from outside by tools/check_web_view.py (endpoints, Prometheus text, the
# MJPEG stream, headless Chromium's screenshot of the page); then camera-to-CAN latency with a
# client watching against without one, which must stay within 5 % of the p50 (the median of
# three interleaved runs each).
# Usage: scripts/check-web.sh [BUILD_DIR]   (needs chromium and python3-prometheus-client:
# scripts/install-deps.sh --web)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
panonav="$build/bin/panonav"
[ -x "$panonav" ] || { echo "check-web: $panonav is not built" >&2; exit 1; }
tmp=$(mktemp -d)
pid=""
cleanup() { [ -n "$pid" ] && kill "$pid" 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
port=$((20000 + RANDOM % 20000))

# config/replay.yaml with the CAN log in $tmp and, when $1 is "web", the view on.
config() {
  sed "s|log_path: out/run/can.log|log_path: $tmp/can-$1.log|" config/replay.yaml >"$tmp/$1.yaml"
  if [ "$1" = web ]; then
    printf 'web:\n  enabled: true\n  listen: 127.0.0.1:%d\n' "$port" >>"$tmp/$1.yaml"
  fi
}

# Runs the daemon for $2 seconds with config $1 (a client running meanwhile if $3 is set) and
# prints the p50 of its closing "total stats" line.
run_for() {
  "$panonav" run --config "$tmp/$1.yaml" >"$tmp/$1.out" 2>&1 &
  pid=$!
  for _ in $(seq 50); do
    grep -q "running:" "$tmp/$1.out" && break
    sleep 0.1
  done
  if [ -n "${3:-}" ]; then
    curl -s -o /dev/null --max-time "$2" "http://127.0.0.1:$port/stream.mjpg" || true
  else
    sleep "$2"
  fi
  kill -TERM "$pid"
  wait "$pid" || { cat "$tmp/$1.out" >&2; exit 1; }
  pid=""
  grep "total stats" "$tmp/$1.out" | sed -E 's/.*latency p50 ([0-9.]+).*/\1/'
}

config plain
config web
"$panonav" run --config "$tmp/web.yaml" >"$tmp/view.out" 2>&1 &
pid=$!
for _ in $(seq 50); do
  grep -q "web view http://127.0.0.1:$port/" "$tmp/view.out" && break
  sleep 0.1
done
grep "running:" "$tmp/view.out"
/usr/bin/python3 tools/check_web_view.py "http://127.0.0.1:$port/" --out "${CHECK_WEB_OUT:-$tmp}"
kill -TERM "$pid"
wait "$pid"
pid=""
tail -c 200 "$tmp/can-web.log" | tail -1 | grep -q " can0 30[23]#" # the STOP scan's data last

# Interleaved runs, so that a drift in the machine's load falls on both sides; the median of
# each side's p50s is compared (5 %, plus the histogram's 0.1 ms bin).
seconds=${CHECK_WEB_SECONDS:-10}
rounds=${CHECK_WEB_ROUNDS:-3}
withouts=()
withs=()
for _ in $(seq "$rounds"); do
  withouts+=("$(run_for plain "$seconds")")
  withs+=("$(run_for web "$seconds" client)")
done
median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }
without=$(median "${withouts[@]}")
with=$(median "${withs[@]}")
echo "check-web: camera-to-CAN latency p50, ${rounds} runs of ${seconds} s each: without a client ${withouts[*]} ms (median ${without}), with one streaming ${withs[*]} ms (median ${with})"
# On a machine busy with other work (a training run, say) the comparison measures that work
# too: PANONAV_WEB_LATENCY_STRICT=0 then only reports it.
if ! awk -v a="$without" -v b="$with" 'BEGIN { exit !(b <= a * 1.05 + 0.1) }'; then
  echo "check-web: the view slowed the control path by more than 5 %" >&2
  [ "${PANONAV_WEB_LATENCY_STRICT:-1}" = 0 ] || exit 1
fi
