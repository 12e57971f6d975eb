// SPDX-License-Identifier: Apache-2.0
// The system calls the V4L2 camera makes, behind an interface so that tests drive the backend
// against a scripted fake device (tests/camera/fake_v4l2_device.hpp). Each function has the
// contract of the system call it is named after: -1 (MAP_FAILED for mmap) and errno on failure.
#pragma once

#include <poll.h>
#include <sys/types.h>

#include <cstddef>
#include <cstdint>

namespace panonav {

class V4l2Sys {
 public:
  virtual ~V4l2Sys() = default;
  virtual int open(const char* path, int flags) = 0;
  virtual int close(int fd) = 0;
  virtual int ioctl(int fd, unsigned long request, void* arg) = 0;
  virtual void* mmap(std::size_t length, int prot, int flags, int fd, off_t offset) = 0;
  virtual int munmap(void* address, std::size_t length) = 0;
  virtual int poll(pollfd* fds, nfds_t count, int timeout_ms) = 0;
  // CLOCK_MONOTONIC in nanoseconds, and a sleep on that clock (the reopen backoff).
  virtual std::int64_t now_ns() = 0;
  virtual void sleep_ns(std::int64_t ns) = 0;
};

// The real system calls. A process-wide object without state.
V4l2Sys& system_v4l2_sys();

}  // namespace panonav
