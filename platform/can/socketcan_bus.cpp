// SPDX-License-Identifier: Apache-2.0
#include "can/socketcan_bus.hpp"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace panonav {
namespace {

bool interface_gone(int err) {
  return err == ENETDOWN || err == ENODEV || err == ENXIO;
}

std::string errno_text(int err) {
  return std::strerror(err);
}

}  // namespace

SocketCanBus::SocketCanBus(SocketCanOptions options)
    : options_(std::move(options)), queue_(options_.queue_frames) {}

SocketCanBus::~SocketCanBus() {
  close_socket();
}

Result<std::unique_ptr<SocketCanBus>> SocketCanBus::open(SocketCanOptions options) {
  if (options.interface.empty() || options.interface.size() >= IFNAMSIZ) {
    return invalid_argument("SocketCAN: interface name '" + options.interface + "' must be 1.." +
                            std::to_string(IFNAMSIZ - 1) + " characters");
  }
  std::unique_ptr<SocketCanBus> bus(new SocketCanBus(std::move(options)));
  PANONAV_RETURN_IF_ERROR(bus->open_socket());
  return bus;
}

Status SocketCanBus::open_socket() {
  const std::string& name = options_.interface;
  const unsigned index = if_nametoindex(name.c_str());
  if (index == 0) return not_found("SocketCAN: no interface '" + name + "': " + errno_text(errno));
  const int s = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (s < 0) return io_error("SocketCAN: socket() for '" + name + "': " + errno_text(errno));
  auto fail = [&](const std::string& what) {
    const int err = errno;
    ::close(s);
    return io_error("SocketCAN '" + name + "': " + what + ": " + errno_text(err));
  };
  if (options_.fd) {
    ifreq ifr{};
    std::strncpy(ifr.ifr_name, name.c_str(), IFNAMSIZ - 1);
    if (::ioctl(s, SIOCGIFMTU, &ifr) < 0) return fail("SIOCGIFMTU");
    if (ifr.ifr_mtu != CANFD_MTU) {
      ::close(s);
      return unsupported("SocketCAN '" + name + "' is not CAN FD capable (MTU " +
                         std::to_string(ifr.ifr_mtu) + "); set fd = false or its MTU to 72");
    }
    const int on = 1;
    if (::setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof(on)) < 0) {
      return fail("CAN_RAW_FD_FRAMES");
    }
  }
  std::vector<can_filter> filters;
  filters.reserve(options_.receive_filters.size());
  for (const auto& f : options_.receive_filters) filters.push_back({f.id, f.mask});
  if (::setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, filters.empty() ? nullptr : filters.data(),
                   static_cast<socklen_t>(filters.size() * sizeof(can_filter))) < 0) {
    return fail("CAN_RAW_FILTER");
  }
  const can_err_mask_t errs =
      CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_RESTARTED | CAN_ERR_ACK | CAN_ERR_TX_TIMEOUT;
  if (::setsockopt(s, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errs, sizeof(errs)) < 0) {
    return fail("CAN_RAW_ERR_FILTER");
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) < 0) return fail("bind");
  fd_ = s;
  return Status::ok();
}

void SocketCanBus::close_socket() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

Status SocketCanBus::maybe_reopen() {
  if (fd_ >= 0) return Status::ok();
  const auto now = std::chrono::steady_clock::now();
  if (now - last_open_try_ < options_.reopen_interval) {
    return io_error("SocketCAN '" + options_.interface + "' is down; retrying");
  }
  last_open_try_ = now;
  PANONAV_RETURN_IF_ERROR(open_socket());
  ++counters_.reopened;
  return Status::ok();
}

void SocketCanBus::on_error_frame(std::uint32_t id, const std::uint8_t* data) {
  ++counters_.error_frames;
  if ((id & CAN_ERR_BUSOFF) != 0u) {
    ++counters_.bus_off;
    faulted_ = true;
  }
  if ((id & CAN_ERR_CRTL) != 0u &&
      (data[1] & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0u) {
    ++counters_.error_passive;
    faulted_ = true;
  }
  if ((id & CAN_ERR_RESTARTED) != 0u) faulted_ = false;
}

// Only error frames reach a pure sender (its data filter is empty), so this drains just those.
void SocketCanBus::drain_errors() {
  if (fd_ < 0 || !options_.receive_filters.empty()) return;
  canfd_frame f;
  while (::read(fd_, &f, sizeof(f)) > 0) {
    if ((f.can_id & CAN_ERR_FLAG) != 0u) on_error_frame(f.can_id, f.data);
  }
}

Status SocketCanBus::flush() {
  PANONAV_RETURN_IF_ERROR(maybe_reopen());
  drain_errors();
  while (!queue_.empty()) {
    const CanFrame& q = queue_.front();
    canfd_frame f{};
    f.can_id = q.id > CAN_SFF_MASK ? (q.id | CAN_EFF_FLAG) : q.id;
    f.len = q.len;
    std::memcpy(f.data, q.data.data(), q.len);
    const size_t size = q.fd ? CANFD_MTU : CAN_MTU;
    const ssize_t n = ::write(fd_, &f, size);
    if (n == static_cast<ssize_t>(size)) {
      ++counters_.frames_sent;
      queue_.pop();
      continue;
    }
    const int err = errno;
    if (err == EAGAIN || err == EWOULDBLOCK) return Status::ok();  // later, never block
    if (err == ENOBUFS) {
      cut_scan_ = queue_.front_scan();
      queue_.drop_oldest_scan();
      return Status::ok();
    }
    if (interface_gone(err)) {
      // What is queued is out of date by the time the interface is back.
      if (queue_.back_scan() == queue_.current_scan()) cut_scan_ = queue_.current_scan();
      while (!queue_.empty()) queue_.drop_oldest_scan();
      close_socket();
      return io_error("SocketCAN '" + options_.interface + "' went down: " + errno_text(err));
    }
    queue_.pop();
    ++counters_.frames_dropped;
    return io_error("SocketCAN '" + options_.interface + "': write: " + errno_text(err));
  }
  return Status::ok();
}

Status SocketCanBus::send(const CanFrame& frame) {
  if (frame.len > (frame.fd ? 64 : 8)) {
    return invalid_argument("SocketCAN: frame of " + std::to_string(frame.len) + " bytes");
  }
  if (frame.fd && !options_.fd) {
    return failed_precondition("SocketCAN '" + options_.interface + "' was opened without CAN FD");
  }
  if (fd_ < 0) {
    Status s = maybe_reopen();
    if (!s.is_ok()) {
      // Nothing goes out while the interface is down, and a frame kept for later would be
      // stale by the time it is back: its scan is dropped (and counted once).
      if (cut_scan_ != queue_.current_scan()) {
        cut_scan_ = queue_.current_scan();
        ++counters_.scans_dropped;
      }
      ++counters_.frames_dropped;
      return s;
    }
  }
  if (queue_.current_scan() == cut_scan_) {
    ++counters_.frames_dropped;
    return flush();
  }
  queue_.push(frame);
  return flush();
}

Result<CanFrame> SocketCanBus::receive(std::chrono::milliseconds timeout) {
  PANONAV_RETURN_IF_ERROR(maybe_reopen());
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(left.count() < 0 ? 0 : left.count()));
    if (r == 0)
      return deadline_exceeded("SocketCAN '" + options_.interface + "': no frame in time");
    if (r < 0 && errno == EINTR) continue;
    if (r < 0)
      return io_error("SocketCAN '" + options_.interface + "': poll: " + errno_text(errno));
    canfd_frame f{};
    const ssize_t n = ::read(fd_, &f, sizeof(f));
    if (n < 0) {
      const int err = errno;
      if (err == EAGAIN || err == EINTR) continue;
      if (interface_gone(err)) close_socket();
      return io_error("SocketCAN '" + options_.interface + "': read: " + errno_text(err));
    }
    if ((f.can_id & CAN_ERR_FLAG) != 0u) {
      on_error_frame(f.can_id, f.data);
      continue;
    }
    if (n != CAN_MTU && n != CANFD_MTU) continue;
    CanFrame out;
    out.id =
        (f.can_id & CAN_EFF_FLAG) != 0u ? (f.can_id & CAN_EFF_MASK) : (f.can_id & CAN_SFF_MASK);
    out.fd = n == CANFD_MTU;
    out.len = f.len;
    std::memcpy(out.data.data(), f.data, f.len);
    return out;
  }
}

CanBusCounters SocketCanBus::counters() const {
  CanBusCounters c = counters_;
  c.frames_dropped += queue_.frames_dropped();
  c.scans_dropped += queue_.scans_dropped();
  return c;
}

}  // namespace panonav
