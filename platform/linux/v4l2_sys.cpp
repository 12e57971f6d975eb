// SPDX-License-Identifier: Apache-2.0
#include "linux/v4l2_sys.hpp"

#include <fcntl.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <ctime>

namespace panonav {
namespace {

class SystemV4l2Sys final : public V4l2Sys {
 public:
  int open(const char* path, int flags) override { return ::open(path, flags); }
  int close(int fd) override { return ::close(fd); }
  int ioctl(int fd, unsigned long request, void* arg) override { return ::ioctl(fd, request, arg); }
  void* mmap(std::size_t length, int prot, int flags, int fd, off_t offset) override {
    return ::mmap(nullptr, length, prot, flags, fd, offset);
  }
  int munmap(void* address, std::size_t length) override { return ::munmap(address, length); }
  int poll(pollfd* fds, nfds_t count, int timeout_ms) override {
    return ::poll(fds, count, timeout_ms);
  }
  std::int64_t now_ns() override {
    timespec t{};
    ::clock_gettime(CLOCK_MONOTONIC, &t);
    return static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
  }
  void sleep_ns(std::int64_t ns) override {
    if (ns <= 0) return;
    timespec t{static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
    // A signal cuts the sleep short; the caller's loop recomputes what is left.
    ::nanosleep(&t, nullptr);
  }
};

}  // namespace

V4l2Sys& system_v4l2_sys() {
  static SystemV4l2Sys sys;
  return sys;
}

}  // namespace panonav
