// SPDX-License-Identifier: Apache-2.0
#include "vm/vm_support.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include "can/can_log_bus.hpp"

namespace panonav::vm {

Ran sh(const std::string& command) {
  Ran r;
  std::FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 512> buf;
  while (std::fgets(buf.data(), buf.size(), p) != nullptr) r.out += buf.data();
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (true) {
    if (done()) return true;
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::int64_t monotonic_ns() {
  timespec t{};
  ::clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

std::string set_frame_rate(const std::string& device, int fps) {
  const int fd = ::open(device.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return device + ": open: " + std::strerror(errno);
  v4l2_streamparm p{};
  p.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  p.parm.capture.timeperframe = {1, static_cast<std::uint32_t>(fps)};
  std::string why;
  if (::ioctl(fd, VIDIOC_S_PARM, &p) != 0)
    why = device + ": VIDIOC_S_PARM: " + std::strerror(errno);
  ::close(fd);
  return why;
}

namespace {

// The entries of /proc/net/can/rcvlist_all (receivers without a filter, such as candump's) on
// `iface`: "   vcan0     000    00000000  <func>  <data>  <matches>  raw".
struct Receivers {
  int count = 0;
  long matches = 0;  // frames the kernel delivered to their sockets
};

Receivers all_receivers(const std::string& iface) {
  std::ifstream in("/proc/net/can/rcvlist_all");
  Receivers r;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string dev, id, mask, func, data, ident;
    long matches = 0;
    if (words >> dev >> id >> mask >> func >> data >> matches >> ident && dev == iface) {
      ++r.count;
      r.matches += matches;
    }
  }
  return r;
}

long lines_in(const std::string& path) {
  std::ifstream in(path);
  long n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

}  // namespace

int can_receivers(const std::string& iface) {
  return all_receivers(iface).count;
}

Candump::Candump(std::string iface) : iface_(std::move(iface)) {
  static int serial = 0;
  log_ = "/tmp/candump_" + std::to_string(::getpid()) + "_" + std::to_string(serial++) + ".log";
}

Candump::~Candump() {
  if (pid_ > 0) (void)stop();
}

std::string Candump::start() {
  if (pid_ > 0) return "candump already running";
  const int before = can_receivers(iface_);
  pid_ = ::fork();
  if (pid_ < 0) return "fork failed";
  if (pid_ == 0) {
    const int fd = ::open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0 || ::dup2(fd, STDOUT_FILENO) < 0) _exit(126);
    // Line-buffered, so that the log grows frame by frame and stop() can see it go quiet.
    ::execlp("stdbuf", "stdbuf", "-oL", "candump", "-L", iface_.c_str(),
             static_cast<char*>(nullptr));
    _exit(127);
  }
  const bool bound = wait_until(
      [&] {
        int status = 0;
        if (::waitpid(pid_, &status, WNOHANG) == pid_) {
          pid_ = -1;
          return true;
        }
        return can_receivers(iface_) > before;
      },
      std::chrono::seconds(10));
  if (pid_ < 0) return "candump exited at once (is can-utils in the guest?)";
  if (!bound) return "candump did not bind to " + iface_ + " within 10 s";
  return {};
}

std::vector<LoggedFrame> Candump::stop(std::vector<std::string>* bad) {
  std::vector<LoggedFrame> frames;
  if (pid_ > 0) {
    // SIGINT ends candump at once, with frames still unread on its socket. So first wait until
    // it has logged every frame the kernel delivered to it (candump is the only receiver
    // without a filter while it runs) and nothing new has come for 200 ms.
    long seen = -1;
    auto quiet_since = std::chrono::steady_clock::now();
    (void)wait_until(
        [&] {
          const long logged = lines_in(log_);
          const auto now = std::chrono::steady_clock::now();
          if (logged != seen) {
            seen = logged;
            quiet_since = now;
          }
          return logged >= all_receivers(iface_).matches &&
                 now - quiet_since >= std::chrono::milliseconds(200);
        },
        std::chrono::seconds(10));
    ::kill(pid_, SIGINT);
    int status = 0;
    const bool exited = wait_until([&] { return ::waitpid(pid_, &status, WNOHANG) == pid_; },
                                   std::chrono::seconds(10));
    if (!exited) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status, 0);
      if (bad != nullptr) bad->push_back("candump ignored SIGINT for 10 s");
    }
    pid_ = -1;
  }
  std::ifstream in(log_);
  std::string line;
  while (std::getline(in, line)) {
    auto f = parse_candump_line(line);
    if (!f.is_ok()) {
      if (bad != nullptr) bad->push_back(f.status().message());
      continue;
    }
    LoggedFrame l;
    l.time_s = std::strtod(line.c_str() + 1, nullptr);
    l.frame = *f;
    frames.push_back(l);
  }
  std::remove(log_.c_str());
  return frames;
}

}  // namespace panonav::vm
