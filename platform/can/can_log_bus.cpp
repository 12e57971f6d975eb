// SPDX-License-Identifier: Apache-2.0
#include "can/can_log_bus.hpp"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <limits>
#include <utility>

#include "base/file_io.hpp"

namespace panonav {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";
// Longest line: "(" 20 "." 6 ") " iface(<=16) " " 8 "##" 1 128 "\n" stays below this.
constexpr size_t kLineMax = 200;

std::uint64_t realtime_us() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool valid_fd_length(size_t n) {
  return n <= 8 || n == 12 || n == 16 || n == 20 || n == 24 || n == 32 || n == 48 || n == 64;
}

}  // namespace

size_t format_candump_line(const CanFrame& frame, std::uint64_t time_us, const char* iface,
                           char* out, size_t capacity) {
  if (capacity == 0) return 0;
  int n = std::snprintf(out, capacity, "(%llu.%06llu) %.16s %03X#",
                        static_cast<unsigned long long>(time_us / 1000000u),
                        static_cast<unsigned long long>(time_us % 1000000u), iface,
                        static_cast<unsigned>(frame.id));
  if (n < 0 || static_cast<size_t>(n) >= capacity) return 0;
  size_t pos = static_cast<size_t>(n);
  const size_t len = std::min<size_t>(frame.len, frame.data.size());
  const size_t need = (frame.fd ? 2 : 0) + 2 * len + 2;
  if (pos + need > capacity) return 0;
  if (frame.fd) {
    out[pos++] = '#';
    out[pos++] = '0';  // no BRS/ESI flags
  }
  for (size_t i = 0; i < len; ++i) {
    out[pos++] = kHex[frame.data[i] >> 4];
    out[pos++] = kHex[frame.data[i] & 0xF];
  }
  out[pos++] = '\n';
  out[pos] = '\0';
  return pos;
}

Result<CanFrame> parse_candump_line(const std::string& line) {
  auto bad = [&](const char* why) {
    return data_loss(std::string("candump line '") + line.substr(0, 80) + "': " + why);
  };
  const size_t close = line.find(") ");
  if (line.empty() || line[0] != '(' || close == std::string::npos) return bad("no (time)");
  const size_t iface_end = line.find(' ', close + 2);
  if (iface_end == std::string::npos) return bad("no interface");
  size_t p = iface_end + 1;
  CanFrame f;
  size_t digits = 0;
  std::uint32_t id = 0;
  while (p < line.size() && line[p] != '#') {
    const int v = hex_value(line[p]);
    if (v < 0 || ++digits > 8) return bad("bad ID");
    id = (id << 4) | static_cast<std::uint32_t>(v);
    ++p;
  }
  if (p >= line.size() || digits == 0) return bad("no '#'");
  f.id = id;
  ++p;
  if (p < line.size() && line[p] == '#') {
    f.fd = true;
    if (p + 1 >= line.size() || hex_value(line[p + 1]) < 0) return bad("no CAN FD flags");
    p += 2;
  } else if (p < line.size() && line[p] == 'R') {
    return bad("remote frames are not part of the protocol");
  }
  size_t len = 0;
  while (p < line.size() && line[p] != '\n' && line[p] != '\r' && line[p] != ' ') {
    if (p + 1 >= line.size()) return bad("odd number of hex digits");
    const int hi = hex_value(line[p]);
    const int lo = hex_value(line[p + 1]);
    if (hi < 0 || lo < 0) return bad("bad data byte");
    if (len >= (f.fd ? 64u : 8u)) return bad("too many data bytes");
    f.data[len++] = static_cast<std::uint8_t>((hi << 4) | lo);
    p += 2;
  }
  if (f.fd && !valid_fd_length(len)) return bad("not a CAN FD length");
  f.len = static_cast<std::uint8_t>(len);
  return f;
}

CanLogBus::CanLogBus(std::FILE* file, std::string path, std::string iface, Clock clock, bool writer)
    : file_(file),
      path_(std::move(path)),
      iface_(std::move(iface)),
      clock_(std::move(clock)),
      writer_(writer) {}

CanLogBus::CanLogBus(CanLogBus&& other) noexcept
    : file_(std::exchange(other.file_, nullptr)),
      path_(std::move(other.path_)),
      iface_(std::move(other.iface_)),
      clock_(std::move(other.clock_)),
      writer_(other.writer_),
      torn_(other.torn_),
      line_(other.line_),
      counters_(other.counters_) {}

CanLogBus& CanLogBus::operator=(CanLogBus&& other) noexcept {
  if (this != &other) {
    if (file_ != nullptr) std::fclose(file_);
    file_ = std::exchange(other.file_, nullptr);
    path_ = std::move(other.path_);
    iface_ = std::move(other.iface_);
    clock_ = std::move(other.clock_);
    writer_ = other.writer_;
    torn_ = other.torn_;
    line_ = other.line_;
    counters_ = other.counters_;
  }
  return *this;
}

CanLogBus::~CanLogBus() {
  if (file_ != nullptr) std::fclose(file_);
}

Result<CanLogBus> CanLogBus::create_writer(const std::string& path, std::string iface,
                                           Clock clock) {
  if (iface.empty() || iface.size() > 16 || iface.find(' ') != std::string::npos) {
    return invalid_argument("CAN log: interface name '" + iface +
                            "' must be 1..16 characters without spaces");
  }
  // A missing folder is made (config/replay.yaml logs to out/run/ of a fresh checkout): a log
  // that cannot start is a daemon that cannot start.
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !std::filesystem::exists(parent, ec)) {
    std::filesystem::create_directories(parent, ec);
    if (ec) {
      return io_error("CAN log: " + path + ": cannot make its folder " + parent.string() + ": " +
                      ec.message());
    }
  }
  // Never through a symlink, only onto a regular file; send() writes with write(2) on its
  // descriptor, so the stream's buffer is never used.
  auto f = open_append_output(path);
  if (!f) return Status(f.status().code(), "CAN log: " + f.status().message());
  if (!clock) clock = realtime_us;
  return CanLogBus(*f, path, std::move(iface), std::move(clock), true);
}

Result<CanLogBus> CanLogBus::open_reader(const std::string& path) {
  // Read a line at a time, so any size takes one line of memory: no bound but the type check.
  auto in = open_input(path, std::numeric_limits<std::uint64_t>::max());
  if (!in) return Status(in.status().code(), "CAN log: " + in.status().message());
  std::FILE* f = ::fdopen(in->fd.get(), "r");
  if (f == nullptr)
    return io_error("CAN log: " + path + ": cannot open a stream: " + std::strerror(errno));
  in->fd.release();
  return CanLogBus(f, path, "", {}, false);
}

Status CanLogBus::send(const CanFrame& frame) {
  if (!writer_) return failed_precondition("CAN log '" + path_ + "' was opened for reading");
  // One write(2) of the whole line per frame: nothing waits in this process, so a frame that
  // send() reported sent is in the file whatever happens to the process next.
  char buf[kLineMax + 1];
  const size_t lead = torn_ ? 1 : 0;  // ends the line a failed write left unfinished
  buf[0] = '\n';
  const size_t n =
      format_candump_line(frame, clock_(), iface_.c_str(), buf + lead, sizeof(buf) - lead);
  if (n == 0) return invalid_argument("CAN log: frame does not fit a candump line");
  const size_t total = lead + n;
  size_t done = 0;
  int err = 0;
  while (done < total) {
    const ssize_t k = ::write(::fileno(file_), buf + done, total - done);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) {
      err = k < 0 ? errno : EIO;
      break;
    }
    done += static_cast<size_t>(k);
  }
  if (done < total) {
    // Part of this frame's line went out (a full disk, the file size limit): the next frame
    // starts a line of its own. Nothing written at all leaves the state as it was.
    if (done > lead) {
      torn_ = true;
    } else if (done == lead) {
      torn_ = false;
    }
    ++counters_.frames_dropped;
    return io_error("CAN log: write to '" + path_ + "' failed: " + std::strerror(err));
  }
  torn_ = false;
  ++counters_.frames_sent;
  return Status::ok();
}

Result<CanFrame> CanLogBus::receive(std::chrono::milliseconds) {
  if (writer_) return failed_precondition("CAN log '" + path_ + "' was opened for writing");
  char buf[kLineMax];
  while (std::fgets(buf, sizeof(buf), file_) != nullptr) {
    ++line_;
    if (buf[0] == '\n' || buf[0] == '#') continue;
    auto r = parse_candump_line(buf);
    if (!r.is_ok()) {
      return data_loss(path_ + ":" + std::to_string(line_) + ": " + r.status().message());
    }
    return r;
  }
  return end_of_stream("CAN log '" + path_ + "': end of file");
}

Status CanLogBus::flush() {
  // Each frame was written in full by send(): nothing is held here.
  return Status::ok();
}

}  // namespace panonav
