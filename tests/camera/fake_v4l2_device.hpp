// SPDX-License-Identifier: Apache-2.0
// A scripted V4L2 capture device behind V4l2Sys, strict like a real driver: it answers
// QUERYCAP/ENUM_FMT/ENUM_FRAMESIZES/S_FMT/REQBUFS/QUERYBUF/QBUF/DQBUF/STREAMON/STREAMOFF, maps
// its own buffer memory, keeps the driver's incoming and done queues, and refuses what a driver
// refuses (a buffer queued twice, DQBUF before STREAMON, an mmap at an offset it never gave).
// Tests make frames arrive with deliver(), inject errno values per call, unplug and replug it,
// and read back a log of the calls. The clock is fake: poll timeouts and sleeps advance it.
// After warm-up nothing here allocates (fixed rings) when the log is off.
#pragma once

#include <linux/videodev2.h>
#include <poll.h>
#include <sys/mman.h>

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "linux/v4l2_sys.hpp"

namespace panonav_test {

class FakeV4l2Device : public panonav::V4l2Sys {
 public:
  enum class Call : int { kOpen, kPoll, kDqbuf, kQbuf, kStreamOn, kSFmt, kReqbufs, kCount };

  struct Offer {
    std::uint32_t fourcc;
    std::vector<std::pair<int, int>> sizes;
  };

  // --- configuration (before start) -----------------------------------------------------
  std::string path = "/dev/video0";
  std::string card = "Fake Cam";
  std::uint32_t caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
  std::vector<Offer> offers = {{V4L2_PIX_FMT_YUYV, {{640, 480}, {1280, 720}}},
                               {V4L2_PIX_FMT_MJPEG, {{1920, 1080}}}};
  int stride_pad = 0;     // extra bytes per row the driver adds
  int grant_buffers = 0;  // REQBUFS grants this many (0: as asked)
  int buffer_extra = 0;   // buffers are this much longer than sizeimage (drivers round up)
  std::uint32_t timestamp_flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
  std::int64_t frame_interval_ns = 33000000;
  bool auto_deliver = false;  // a frame arrives one interval into every poll wait that has none
  bool log_enabled = true;

  // --- state the tests read ----------------------------------------------------------------
  std::vector<std::string> log;
  std::vector<std::string> opened_paths;
  std::vector<std::int64_t> sleeps;
  int protocol_errors = 0;  // calls a real driver would refuse (the backend's bugs)
  std::uint32_t next_sequence = 0;
  std::int64_t clock_ns = 1000000000;

  FakeV4l2Device() { buffers_.reserve(64); }

  // Makes `n` frames arrive: each fills the oldest queued buffer (bytes: the sequence number
  // as 8 little-endian bytes, then the low byte of it repeated) or is lost when none is queued.
  void deliver(int n, std::uint32_t bytesused = 0, std::uint32_t flags = 0) {
    for (int i = 0; i < n; ++i) {
      clock_ns += frame_interval_ns;
      const std::uint32_t seq = next_sequence++;
      if (!streaming_ || queued_.empty()) continue;
      const int idx = queued_.pop();
      Buffer& b = buffers_[static_cast<std::size_t>(idx)];
      std::memset(b.memory.data(), static_cast<int>(seq & 0xFFu), b.memory.size());
      const std::uint64_t s64 = seq;
      std::memcpy(b.memory.data(), &s64, sizeof(s64));
      b.sequence = seq;
      b.timestamp_ns = clock_ns;
      b.bytesused = bytesused != 0 ? bytesused : static_cast<std::uint32_t>(sizeimage_);
      b.flags = flags;
      b.state = State::kDone;
      done_.push(idx);
    }
  }

  // The next call of `call` fails with `err` (queued: several faults apply in order).
  void fail(Call call, int err, int times = 1) {
    for (int i = 0; i < times; ++i) faults_[static_cast<std::size_t>(call)].push_back(err);
  }

  void unplug() {
    present_ = false;
    dead_fd_ = fd_;
    streaming_ = false;
  }
  void replug() { present_ = true; }

  int open_fds() const { return fd_ >= 0 ? 1 : 0; }
  // Mappings made and not unmapped (closing the fd does not end a mapping).
  int live_mappings() const { return mapped_count_; }
  int queued_count() const { return queued_.size(); }
  int done_count() const { return done_.size(); }
  bool streaming() const { return streaming_; }

  // --- V4l2Sys ---------------------------------------------------------------------------
  int open(const char* p, int) override {
    note("open");
    opened_paths.emplace_back(p);
    if (int e = take_fault(Call::kOpen)) return fail_with(e);
    if (!present_ || path != p) return fail_with(ENOENT);
    if (fd_ >= 0) return fail_with(EBUSY);  // one opener, as many UVC drivers
    fd_ = next_fd_++;
    return fd_;
  }

  int close(int fd) override {
    note("close");
    if (fd == dead_fd_) {
      release_all();
      dead_fd_ = -1;
      fd_ = -1;
      return 0;
    }
    if (fd != fd_) return protocol(EBADF);
    release_all();
    fd_ = -1;
    return 0;
  }

  void* mmap(std::size_t length, int, int flags, int fd, off_t offset) override {
    note("mmap");
    if (fd != fd_ || (flags & MAP_SHARED) == 0) {
      errno = EINVAL;
      ++protocol_errors;
      return MAP_FAILED;
    }
    for (Buffer& b : buffers_) {
      if (b.offset == static_cast<std::uint32_t>(offset) && b.memory.size() == length &&
          !b.mapped) {
        b.mapped = true;
        ++mapped_count_;
        return b.memory.data();
      }
    }
    errno = EINVAL;
    ++protocol_errors;
    return MAP_FAILED;
  }

  int munmap(void* address, std::size_t length) override {
    note("munmap");
    for (Buffer& b : buffers_) {
      if (b.mapped && b.memory.data() == address && b.memory.size() == length) {
        b.mapped = false;
        --mapped_count_;
        return 0;
      }
    }
    return protocol(EINVAL);
  }

  int poll(pollfd* fds, nfds_t count, int timeout_ms) override {
    note("poll");
    if (count != 1) return protocol(EINVAL);
    fds[0].revents = 0;
    if (int e = take_fault(Call::kPoll)) return fail_with(e);
    if (fds[0].fd == dead_fd_ && dead_fd_ >= 0) {
      fds[0].revents = POLLERR | POLLHUP;
      return 1;
    }
    if (fds[0].fd != fd_) return protocol(EBADF);
    if (done_.empty() && auto_deliver && frame_interval_ns <= timeout_ms * 1000000LL) {
      deliver(1);
    } else if (done_.empty()) {
      clock_ns += static_cast<std::int64_t>(timeout_ms) * 1000000;
      return 0;
    }
    if (done_.empty()) return 0;
    fds[0].revents = POLLIN;
    return 1;
  }

  std::int64_t now_ns() override { return clock_ns; }
  void sleep_ns(std::int64_t ns) override {
    if (log_enabled) sleeps.push_back(ns);
    clock_ns += ns;
  }

  int ioctl(int fd, unsigned long request, void* arg) override {
    if (fd == dead_fd_ && dead_fd_ >= 0) {
      note(ioctl_name(request));
      return fail_with(ENODEV);
    }
    if (fd != fd_) return protocol(EBADF);
    switch (request) {
      case VIDIOC_QUERYCAP:
        return querycap(static_cast<v4l2_capability*>(arg));
      case VIDIOC_ENUM_FMT:
        return enum_fmt(static_cast<v4l2_fmtdesc*>(arg));
      case VIDIOC_ENUM_FRAMESIZES:
        return enum_sizes(static_cast<v4l2_frmsizeenum*>(arg));
      case VIDIOC_S_FMT:
        return s_fmt(static_cast<v4l2_format*>(arg));
      case VIDIOC_REQBUFS:
        return reqbufs(static_cast<v4l2_requestbuffers*>(arg));
      case VIDIOC_QUERYBUF:
        return querybuf(static_cast<v4l2_buffer*>(arg));
      case VIDIOC_QBUF:
        return qbuf(static_cast<v4l2_buffer*>(arg));
      case VIDIOC_DQBUF:
        return dqbuf(static_cast<v4l2_buffer*>(arg));
      case VIDIOC_STREAMON:
        note("STREAMON");
        if (int e = take_fault(Call::kStreamOn)) return fail_with(e);
        if (buffers_.empty()) return protocol(EINVAL);
        streaming_ = true;
        return 0;
      case VIDIOC_STREAMOFF:
        note("STREAMOFF");
        streaming_ = false;
        // The driver takes every buffer back (dequeued state), as the kernel does.
        while (!queued_.empty())
          buffers_[static_cast<std::size_t>(queued_.pop())].state = State::kUser;
        while (!done_.empty()) buffers_[static_cast<std::size_t>(done_.pop())].state = State::kUser;
        return 0;
      default:
        note("ioctl?");
        return fail_with(ENOTTY);
    }
  }

 private:
  enum class State { kUser, kQueued, kDone };
  struct Buffer {
    std::vector<std::uint8_t> memory;
    std::uint32_t offset = 0;
    bool mapped = false;
    State state = State::kUser;
    std::uint32_t sequence = 0;
    std::uint32_t bytesused = 0;
    std::uint32_t flags = 0;
    std::int64_t timestamp_ns = 0;
  };
  // A fixed ring of buffer indices: the fake allocates nothing per frame.
  struct Ring {
    std::array<int, 64> items{};
    int head = 0, n = 0;
    bool empty() const { return n == 0; }
    int size() const { return n; }
    void push(int v) { items[static_cast<std::size_t>((head + n++) % 64)] = v; }
    int pop() {
      const int v = items[static_cast<std::size_t>(head)];
      head = (head + 1) % 64;
      --n;
      return v;
    }
  };

  static const char* ioctl_name(unsigned long r) {
    switch (r) {
      case VIDIOC_QUERYCAP:
        return "QUERYCAP";
      case VIDIOC_S_FMT:
        return "S_FMT";
      case VIDIOC_REQBUFS:
        return "REQBUFS";
      case VIDIOC_QUERYBUF:
        return "QUERYBUF";
      case VIDIOC_QBUF:
        return "QBUF";
      case VIDIOC_DQBUF:
        return "DQBUF";
      case VIDIOC_STREAMON:
        return "STREAMON";
      case VIDIOC_STREAMOFF:
        return "STREAMOFF";
      default:
        return "ioctl";
    }
  }

  void note(const char* what) {
    if (log_enabled) log.emplace_back(what);
  }
  static int fail_with(int err) {
    errno = err;
    return -1;
  }
  int protocol(int err) {
    ++protocol_errors;
    return fail_with(err);
  }
  int take_fault(Call c) {
    auto& q = faults_[static_cast<std::size_t>(c)];
    if (q.empty()) return 0;
    const int e = q.front();
    q.erase(q.begin());
    return e;
  }
  void release_all() {
    streaming_ = false;
    buffers_.clear();
    queued_ = Ring{};
    done_ = Ring{};
  }

  const Offer* find_offer(std::uint32_t fourcc) const {
    for (const Offer& o : offers) {
      if (o.fourcc == fourcc) return &o;
    }
    return nullptr;
  }

  int querycap(v4l2_capability* c) {
    note("QUERYCAP");
    *c = v4l2_capability{};
    std::strncpy(reinterpret_cast<char*>(c->driver), "fake", sizeof(c->driver) - 1);
    std::strncpy(reinterpret_cast<char*>(c->card), card.c_str(), sizeof(c->card) - 1);
    c->capabilities = caps | V4L2_CAP_DEVICE_CAPS;
    c->device_caps = caps;
    return 0;
  }

  int enum_fmt(v4l2_fmtdesc* d) {
    if (d->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || d->index >= offers.size())
      return fail_with(EINVAL);
    d->pixelformat = offers[d->index].fourcc;
    return 0;
  }

  int enum_sizes(v4l2_frmsizeenum* s) {
    const Offer* o = find_offer(s->pixel_format);
    if (o == nullptr || s->index >= o->sizes.size()) return fail_with(EINVAL);
    s->type = V4L2_FRMSIZE_TYPE_DISCRETE;
    s->discrete.width = static_cast<std::uint32_t>(o->sizes[s->index].first);
    s->discrete.height = static_cast<std::uint32_t>(o->sizes[s->index].second);
    return 0;
  }

  // Like a driver: never refuses, answers with the nearest it can do (here: the requested
  // fourcc if offered, else the first; the requested size if offered, else the format's first).
  int s_fmt(v4l2_format* f) {
    note("S_FMT");
    if (int e = take_fault(Call::kSFmt)) return fail_with(e);
    if (f->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return protocol(EINVAL);
    if (!buffers_.empty()) return fail_with(EBUSY);
    const Offer* o = find_offer(f->fmt.pix.pixelformat);
    if (o == nullptr) o = &offers.front();
    std::pair<int, int> size = o->sizes.front();
    for (const auto& s : o->sizes) {
      if (s.first == static_cast<int>(f->fmt.pix.width) &&
          s.second == static_cast<int>(f->fmt.pix.height)) {
        size = s;
      }
    }
    f->fmt.pix.pixelformat = o->fourcc;
    f->fmt.pix.width = static_cast<std::uint32_t>(size.first);
    f->fmt.pix.height = static_cast<std::uint32_t>(size.second);
    f->fmt.pix.field = V4L2_FIELD_NONE;
    std::size_t stride = 0, image = 0;
    const auto w = static_cast<std::size_t>(size.first), h = static_cast<std::size_t>(size.second);
    switch (o->fourcc) {
      case V4L2_PIX_FMT_YUYV:
        stride = 2 * w + stride_pad;
        image = stride * h;
        break;
      case V4L2_PIX_FMT_RGB24:
        stride = 3 * w + stride_pad;
        image = stride * h;
        break;
      case V4L2_PIX_FMT_NV12:
        stride = w + stride_pad;
        image = stride * h + stride * ((h + 1) / 2);
        break;
      default:
        stride = 0;
        image = w * h / 2;
        break;  // a generous JPEG bound
    }
    f->fmt.pix.bytesperline = static_cast<std::uint32_t>(stride);
    f->fmt.pix.sizeimage = static_cast<std::uint32_t>(image);
    sizeimage_ = image;
    return 0;
  }

  int reqbufs(v4l2_requestbuffers* r) {
    note("REQBUFS");
    if (int e = take_fault(Call::kReqbufs)) return fail_with(e);
    if (r->memory != V4L2_MEMORY_MMAP || r->type != V4L2_BUF_TYPE_VIDEO_CAPTURE)
      return protocol(EINVAL);
    if (streaming_) return fail_with(EBUSY);
    release_all();
    const std::uint32_t n =
        grant_buffers > 0 ? static_cast<std::uint32_t>(grant_buffers) : r->count;
    for (std::uint32_t i = 0; i < n; ++i) {
      Buffer b;
      b.memory.assign(sizeimage_ + static_cast<std::size_t>(buffer_extra), 0);
      b.offset = i * 0x100000u;
      buffers_.push_back(std::move(b));
    }
    r->count = n;
    return 0;
  }

  int querybuf(v4l2_buffer* b) {
    note("QUERYBUF");
    if (b->index >= buffers_.size() || b->memory != V4L2_MEMORY_MMAP) return protocol(EINVAL);
    const Buffer& x = buffers_[b->index];
    b->length = static_cast<std::uint32_t>(x.memory.size());
    b->m.offset = x.offset;
    return 0;
  }

  int qbuf(v4l2_buffer* b) {
    note("QBUF");
    if (int e = take_fault(Call::kQbuf)) return fail_with(e);
    if (b->index >= buffers_.size() || b->memory != V4L2_MEMORY_MMAP) return protocol(EINVAL);
    Buffer& x = buffers_[b->index];
    if (x.state != State::kUser) return protocol(EINVAL);  // queued twice
    x.state = State::kQueued;
    queued_.push(static_cast<int>(b->index));
    return 0;
  }

  int dqbuf(v4l2_buffer* b) {
    note("DQBUF");
    if (int e = take_fault(Call::kDqbuf)) return fail_with(e);
    if (!streaming_) return protocol(EINVAL);
    if (b->memory != V4L2_MEMORY_MMAP) return protocol(EINVAL);
    if (done_.empty()) return fail_with(EAGAIN);
    const int idx = done_.pop();
    Buffer& x = buffers_[static_cast<std::size_t>(idx)];
    x.state = State::kUser;
    b->index = static_cast<std::uint32_t>(idx);
    b->bytesused = x.bytesused;
    b->sequence = x.sequence;
    b->flags = x.flags | timestamp_flags;
    b->timestamp.tv_sec = static_cast<time_t>(x.timestamp_ns / 1000000000);
    b->timestamp.tv_usec = static_cast<suseconds_t>((x.timestamp_ns % 1000000000) / 1000);
    b->length = static_cast<std::uint32_t>(x.memory.size());
    return 0;
  }

  bool present_ = true;
  bool streaming_ = false;
  int fd_ = -1;
  int dead_fd_ = -1;
  int next_fd_ = 3;
  int mapped_count_ = 0;
  std::size_t sizeimage_ = 0;
  std::vector<Buffer> buffers_;
  Ring queued_, done_;
  std::array<std::vector<int>, static_cast<std::size_t>(Call::kCount)> faults_{};
};

}  // namespace panonav_test
