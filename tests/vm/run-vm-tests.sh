#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Kernel-backed integration tests: panonav's V4L2 and SocketCAN backends and the daemon against
# the real vivid and vcan drivers, which the build machine's own kernel does not offer. Boots
# Debian's stock kernel (linux-image-amd64) under qemu-system-x86_64 (software emulation, no
# KVM needed) with an initramfs of busybox, the driver modules, can-utils, iproute2 and the test
# programs of tests/vm, reads the guest's console and turns it into a pass/fail per test.
#
# Usage (as root, from anywhere): tests/vm/run-vm-tests.sh [--no-build]
#   --no-build   use the programs already in the build folder
# Environment: PANONAV_VM_BUILD (build folder, default build-vm), PANONAV_VM_TIMEOUT (seconds
# the guest may run, default 420), PANONAV_VM_QEMU_EXTRA (more qemu options, e.g. "-cpu max"),
# CI=true (apt-get update before installing). docs/TESTING.md says what each test proves.
# Exit status: 0 when every test passed; 1 on any failure, a missing result or a time-out.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${PANONAV_VM_BUILD:-build-vm}
limit=${PANONAV_VM_TIMEOUT:-420}
work=$build/vm
tests=(vm_v4l2_test vm_socketcan_test vm_daemon_test)
# Unit-test programs whose real-kernel parts skip on the build machine (no vcan): here they run.
unit_tests=(can/socketcan_test)
unit_names=("${unit_tests[@]##*/}")
programs=("${tests[@]}" "${unit_names[@]}")
start=$(date +%s)
say() { echo "vm: $* ($(($(date +%s) - start)) s)"; }
die() {
  echo "vm: FAILED: $*" >&2
  exit 1
}
do_build=1
for arg in "$@"; do
  case "$arg" in
    --no-build) do_build=0 ;;
    *) die "unknown option '$arg' (usage: tests/vm/run-vm-tests.sh [--no-build])" ;;
  esac
done

# --- packages ------------------------------------------------------------------------------
# qemu-system-x86: the VM; busybox-static: the guest's shell and tools; kmod: depmod;
# cpio: the initramfs; can-utils: candump/cansend in the guest; iproute2: ip and tc in the guest.
pkgs=(qemu-system-x86 busybox-static kmod cpio can-utils iproute2)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ] || [ "${CI:-}" = true ]; then
  say "apt-get update"
  apt-get update -qq
fi
if [ ${#missing[@]} -gt 0 ]; then
  say "installing ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" \
    >/dev/null
fi

# --- the test programs -----------------------------------------------------------------------
if [ "$do_build" = 1 ]; then
  say "building ${programs[*]} panonav_cli in $build"
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPANONAV_BUILD_VM_TESTS=ON >/dev/null
  nice -n 10 cmake --build "$build" -j"$(nproc)" --target "${programs[@]}" panonav_cli
fi
for t in "${tests[@]/#/vm/}" "${unit_tests[@]}"; do
  [ -x "$build/tests/$t" ] || die "$build/tests/$t is not built"
done
[ -x "$build/bin/panonav" ] || die "$build/bin/panonav is not built"

# --- the kernel: Debian's linux-image-amd64, fetched with apt, kept in $work/kernel -----------
kdir=$work/kernel
if [ ! -f "$kdir/ready" ]; then
  say "fetching the kernel package"
  rm -rf "$kdir"
  mkdir -p "$kdir/deb"
  # download PKG: the .deb into $kdir/deb, once more after an apt-get update if the package
  # lists are too old to know it; prints its path. (apt's sandbox user cannot write into a
  # root-owned build folder: its warning about that says nothing.)
  download() {
    local try
    for try in 1 2; do
      (cd "$kdir/deb" && apt-get download -q "$1" 2>&1 | grep -v 'unsandboxed' >&2) || true
      if ls "$kdir"/deb/"$1"_*.deb 2>/dev/null; then return 0; fi
      [ "$try" = 2 ] || apt-get update -qq >&2
    done
    die "apt-get download $1 failed"
  }
  meta=$(download linux-image-amd64)
  image=$(dpkg-deb -f "$meta" Depends | grep -o 'linux-image-[0-9][^ ,(]*' | head -n1)
  [ -n "$image" ] || die "no kernel image in the Depends of $meta"
  deb=$(download "$image")
  # Only the kernel and the module folders the tests need (drivers/media, CAN, qdiscs).
  dpkg-deb --fsys-tarfile "$deb" | tar -x -C "$kdir" --wildcards --no-anchored \
    './boot/vmlinuz-*' '*/modules.order' '*/modules.builtin*' '*/kernel/drivers/media/*' \
    '*/kernel/drivers/net/can/*' '*/kernel/net/can/*' '*/kernel/net/sched/*'
  rm -rf "$kdir/deb"
  kver=$(ls "$kdir/lib/modules")
  depmod -b "$kdir" "$kver"
  echo "$kver" >"$kdir/ready"
fi
kver=$(cat "$kdir/ready")
vmlinuz=$kdir/boot/vmlinuz-$kver
[ -f "$vmlinuz" ] || die "$vmlinuz missing (remove $kdir to fetch again)"

# --- the initramfs ---------------------------------------------------------------------------
say "building the initramfs (kernel $kver)"
stage=$work/initramfs
rm -rf "$stage"
mkdir -p "$stage"/{bin,dev,proc,sys,tmp,usr/bin,usr/sbin,opt/panonav/bin,opt/panonav/models}
cp /bin/busybox "$stage/bin/busybox"
for a in $("$stage/bin/busybox" --list); do
  [ "$a" = busybox ] || ln -s busybox "$stage/bin/$a"
done

# The modules and everything they need, from modules.dep (which lists dependencies in full).
mdir=lib/modules/$kver
mkdir -p "$stage/$mdir"
for m in vivid vcan can-raw sch_tbf; do
  line=$(grep -E "(^|/)$m\.ko:" "$kdir/$mdir/modules.dep") || die "module $m not in the kernel package"
  for f in ${line/:/}; do
    mkdir -p "$stage/$mdir/$(dirname "$f")"
    cp "$kdir/$mdir/$f" "$stage/$mdir/$f"
  done
done
cp "$kdir/$mdir"/modules.order "$kdir/$mdir"/modules.builtin* "$stage/$mdir/"
depmod -b "$stage" "$kver"

# A program and the shared libraries ldd says it loads, at the same paths.
copy_program() {
  local from=$1 to=$2 lib
  install -D -m 755 "$from" "$stage$to"
  for lib in $(ldd "$from" | awk '/=> \// { print $3 } /^\t\// { print $1 }'); do
    [ -e "$stage$lib" ] || install -D -m 755 "$(readlink -f "$lib")" "$stage$lib"
  done
}
for t in "${tests[@]/#/vm/}" "${unit_tests[@]}"; do
  copy_program "$build/tests/$t" "/opt/panonav/bin/${t##*/}"
done
copy_program "$build/bin/panonav" /opt/panonav/bin/panonav
for p in candump cansend stdbuf; do copy_program "$(command -v $p)" "/usr/bin/$p"; done
copy_program /usr/libexec/coreutils/libstdbuf.so /usr/libexec/coreutils/libstdbuf.so
for p in ip tc; do copy_program "$(command -v $p)" "/usr/sbin/$p"; done
cp models/demo-lite.safetensors "$stage/opt/panonav/models/"
printf '%s\n' "${programs[@]}" >"$stage/opt/panonav/tests"
install -m 755 tests/vm/init.sh "$stage/init"
(cd "$stage" && find . | cpio -o -H newc --quiet | gzip -1) >"$work/initrd.gz"
say "initramfs $(du -h "$work/initrd.gz" | cut -f1)"

# --- boot ------------------------------------------------------------------------------------
accel=(-accel tcg)
if [ -w /dev/kvm ]; then accel=(-accel kvm -accel tcg); fi
console=$work/console.log
say "booting (time limit $limit s)"
set +e
timeout --kill-after=10 "$limit" qemu-system-x86_64 "${accel[@]}" ${PANONAV_VM_QEMU_EXTRA:-} -m 512 -smp 2 -nodefaults \
  -display none -serial stdio -no-reboot -kernel "$vmlinuz" -initrd "$work/initrd.gz" \
  -append "console=ttyS0 panic=-1 quiet" </dev/null | tr -d '\r' | tee "$console"
qemu_rc=${PIPESTATUS[0]}
set -e

# --- results ---------------------------------------------------------------------------------
passed=0
failed=0
results=()
declare -A failed_in=()
result() {
  results+=("$1 $2")
  if [ "$1" = PASS ]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    failed_in[${program:-guest}]=1
  fi
}
current=""
program=""
declare -A ran=()
while IFS= read -r line; do
  case "$line" in
    "VM-SETUP ok "*) result PASS "setup: ${line#VM-SETUP ok }" ;;
    "VM-SETUP FAIL "*) result FAIL "setup: ${line#VM-SETUP FAIL }" ;;
    "VM-RUN "*)
      program=${line#VM-RUN }
      ran[$program]=1
      ;;
    "[ RUN      ] "*) current=${line#\[ RUN      \] } ;;
    "[       OK ] "*" ms)")
      result PASS "${line#\[       OK \] }"
      current=""
      ;;
    "[  FAILED  ] "*" ms)")
      result FAIL "${line#\[  FAILED  \] }"
      current=""
      ;;
    "[  SKIPPED ] "*" ms)")
      result FAIL "${line#\[  SKIPPED \] } (skipped: counted as a failure)"
      current=""
      ;;
    "VM-EXIT "*)
      set -- ${line#VM-EXIT }
      if [ -n "$current" ]; then
        result FAIL "$current (did not finish: $1 exited with $2)"
      elif [ "$2" != 0 ] && [ -z "${failed_in[$1]:-}" ]; then
        result FAIL "$1 (exit status $2 with no failed test)"
      fi
      current=""
      ;;
  esac
done <"$console"
[ -z "$current" ] || result FAIL "$current (did not finish)"
for t in "${programs[@]}"; do
  [ -n "${ran[$t]:-}" ] || result FAIL "$t (never started)"
done
if ! grep -q '^VM-DONE' "$console"; then
  if [ "$qemu_rc" = 124 ] || [ "$qemu_rc" = 137 ]; then
    result FAIL "guest (killed after the $limit s time limit)"
  else
    result FAIL "guest (ended without VM-DONE, qemu exit status $qemu_rc)"
  fi
fi

echo
echo "=== VM test results (kernel $kver, $(($(date +%s) - start)) s in all) ==="
for r in "${results[@]}"; do echo "  $r"; done
echo "vm: $passed passed, $failed failed"
[ "$failed" = 0 ]
