// SPDX-License-Identifier: Apache-2.0
#include "app/realtime.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace panonav::app {
namespace {

std::string why(int err) {
  return std::string(std::strerror(err)) + (err == EPERM ? " (not permitted)" : "");
}

}  // namespace

Status apply_realtime(const RealtimeConfig& c) {
  if (!c.cpu_affinity.empty()) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int cpu : c.cpu_affinity) CPU_SET(static_cast<unsigned>(cpu), &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0) {
      const int err = errno;
      return io_error("realtime.cpu_affinity: sched_setaffinity refused: " + why(err) +
                      "; the CPUs must exist and be allowed by the cgroup's cpuset (this "
                      "machine has " +
                      std::to_string(sysconf(_SC_NPROCESSORS_ONLN)) + " online)");
    }
  }
  if (c.sched_fifo_priority > 0) {
    sched_param p{};
    p.sched_priority = c.sched_fifo_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
      const int err = errno;
      return io_error("realtime.sched_fifo_priority: SCHED_FIFO at priority " +
                      std::to_string(c.sched_fifo_priority) + " refused: " + why(err) +
                      "; run as root, grant CAP_SYS_NICE, raise RLIMIT_RTPRIO "
                      "(LimitRTPRIO= in the systemd unit) or set the priority to 0");
    }
  }
  if (c.mlockall) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
      const int err = errno;
      return io_error("realtime.mlockall: mlockall(MCL_CURRENT | MCL_FUTURE) refused: " + why(err) +
                      "; grant CAP_IPC_LOCK or raise RLIMIT_MEMLOCK (LimitMEMLOCK=infinity in "
                      "the systemd unit), or set mlockall: false");
    }
  }
  return Status::ok();
}

}  // namespace panonav::app
