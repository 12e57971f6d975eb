#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# PID 1 of the test VM (busybox sh). Loads the drivers, creates vcan0, runs each test program
# and marks its output for tests/vm/run-vm-tests.sh, which reads this console:
#   VM-SETUP ok|FAIL <step>      a setup step and its result
#   VM-RUN <program> / VM-EXIT <program> <status>   around each GoogleTest program
#   VM-DONE                      everything ran; the guest powers off next
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
# busybox sh runs its own applet of a name before searching PATH: iproute2 by full path.
export PANONAV_VM_IP=/usr/sbin/ip PANONAV_VM_TC=/usr/sbin/tc
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev
mount -t tmpfs tmpfs /tmp
echo 1 >/proc/sys/kernel/printk  # driver chatter off the console: only our lines
echo "vm-guest: kernel $(uname -r), $(nproc) CPU(s), $(grep MemTotal /proc/meminfo | tr -s ' ')," \
  "up $(cut -d' ' -f1 /proc/uptime) s"

setup() {
  step=$1
  shift
  if "$@" >/tmp/setup.log 2>&1; then
    echo "VM-SETUP ok $step"
  else
    echo "VM-SETUP FAIL $step"
    sed 's/^/    /' /tmp/setup.log
  fi
}

# vivid: one instance, only its video capture node (/dev/video0, the webcam input).
setup "modprobe vivid" modprobe vivid n_devs=1 node_types=0x1
setup "/dev/video0 exists" test -c /dev/video0
setup "modprobe can-raw" modprobe can-raw
setup "modprobe vcan" modprobe vcan
setup "modprobe sch_tbf" modprobe sch_tbf
setup "ip link add dev vcan0 type vcan" /usr/sbin/ip link add dev vcan0 type vcan
setup "ip link set vcan0 up" /usr/sbin/ip link set vcan0 up
# For the record (not a test): can busybox's own ip create a vcan interface too?
if busybox ip link add dev vcan9 type vcan 2>/dev/null && /usr/sbin/ip link del vcan9; then
  echo "vm-guest: busybox ip can create a vcan interface"
else
  echo "vm-guest: busybox ip cannot create a vcan interface"
fi

for t in $(cat /opt/panonav/tests); do
  echo "VM-RUN $t"
  "/opt/panonav/bin/$t" --gtest_color=no
  echo "VM-EXIT $t $?"
done
echo "VM-DONE"
poweroff -f
