// SPDX-License-Identifier: Apache-2.0
#include "linux/v4l2_camera.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>

#include "linux/v4l2_formats.hpp"

namespace panonav {
namespace {

constexpr std::int64_t kNsPerMs = 1000000;

// The errors with which the kernel says the device itself is gone (unplugged, reset).
bool device_gone(int err) {
  return err == ENODEV || err == ENXIO || err == EIO;
}

std::string errno_text(int err) {
  return std::strerror(err);
}

std::string size_text(int w, int h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

std::string format_text(PixelFormat f, int w, int h) {
  return std::string(pixel_format_name(f)) + " " + size_text(w, h);
}

// poll() takes whole milliseconds; round up so that a wait never ends before its deadline.
int poll_ms(std::int64_t left_ns) {
  if (left_ns <= 0) return 0;
  const std::int64_t ms = (left_ns + kNsPerMs - 1) / kNsPerMs;
  return static_cast<int>(std::min<std::int64_t>(ms, INT_MAX));
}

}  // namespace

V4l2Camera::V4l2Camera(V4l2CameraOptions options, V4l2Sys& sys)
    : options_(std::move(options)), sys_(sys) {}

V4l2Camera::~V4l2Camera() {
  stop();
}

Result<std::unique_ptr<V4l2Camera>> V4l2Camera::create(V4l2CameraOptions options, V4l2Sys& sys) {
  const std::string dev = "V4L2 '" + options.device + "'";
  if (options.device.empty()) return invalid_argument("V4L2: no device path given");
  if (options.width <= 0 || options.height <= 0 || options.width > 16384 ||
      options.height > 16384) {
    return invalid_argument(dev + ": size " + size_text(options.width, options.height) +
                            " is outside 1..16384");
  }
  if (options.buffers < 2 || options.buffers > kMaxBuffers) {
    return invalid_argument(dev + ": " + std::to_string(options.buffers) + " buffers; use 2.." +
                            std::to_string(kMaxBuffers));
  }
  if (options.max_held < 1 || options.max_held >= options.buffers) {
    return invalid_argument(dev + ": max_held " + std::to_string(options.max_held) +
                            " must be 1.." + std::to_string(options.buffers - 1) +
                            " so that the driver always has a buffer to fill");
  }
  if (v4l2_fourcc_of(options.format) == 0) {
    return invalid_argument(dev + ": unknown pixel format " +
                            std::to_string(static_cast<int>(options.format)));
  }
  if (options.reopen_initial.count() <= 0 || options.reopen_max < options.reopen_initial) {
    return invalid_argument(dev + ": reopen backoff must satisfy 0 < initial <= max");
  }
  return std::unique_ptr<V4l2Camera>(new V4l2Camera(std::move(options), sys));
}

std::string V4l2Camera::where() const {
  return "V4L2 '" + options_.device + "'" + (card_.empty() ? "" : " (" + card_ + ")");
}

int V4l2Camera::xioctl(unsigned long request, void* arg) {
  int r;
  do {
    r = sys_.ioctl(fd_, request, arg);
  } while (r < 0 && errno == EINTR);
  return r;
}

Status V4l2Camera::start() {
  if (started_) return failed_precondition(where() + ": start() while already started");
  have_format_ = false;
  PANONAV_RETURN_IF_ERROR(open_device());
  started_ = true;
  lost_ = false;
  backoff_ns_ = options_.reopen_initial.count() * kNsPerMs;
  return Status::ok();
}

Status V4l2Camera::open_device() {
  // O_NONBLOCK: DQBUF answers EAGAIN instead of waiting, so one next() can drain the queue.
  // The path is opened as given, so a by-id symlink is followed again on every reopen.
  const int fd = sys_.open(options_.device.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    if (err == ENOENT || err == ENOTDIR) return not_found(where() + ": no such device");
    if (err == EACCES || err == EPERM) {
      return io_error(where() + ": permission denied (is the user in group 'video'?)");
    }
    return io_error(where() + ": open: " + errno_text(err));
  }
  fd_ = fd;
  Status s = check_capabilities();
  if (s.is_ok()) s = negotiate_format();
  if (s.is_ok()) s = map_buffers();
  if (s.is_ok()) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (xioctl(VIDIOC_STREAMON, &type) < 0) {
      s = io_error(where() + ": VIDIOC_STREAMON: " + errno_text(errno));
    } else {
      streaming_ = true;
    }
  }
  if (!s.is_ok()) close_device();
  return s;
}

Status V4l2Camera::check_capabilities() {
  v4l2_capability cap{};
  if (xioctl(VIDIOC_QUERYCAP, &cap) < 0) {
    const int err = errno;
    if (err == ENOTTY || err == EINVAL) {
      return unsupported(where() + ": not a V4L2 device (VIDIOC_QUERYCAP: " + errno_text(err) +
                         ")");
    }
    return io_error(where() + ": VIDIOC_QUERYCAP: " + errno_text(err));
  }
  card_ = std::string(reinterpret_cast<const char*>(cap.card),
                      strnlen(reinterpret_cast<const char*>(cap.card), sizeof(cap.card)));
  // device_caps describes this node; capabilities the whole physical device.
  const std::uint32_t caps =
      (cap.capabilities & V4L2_CAP_DEVICE_CAPS) != 0u ? cap.device_caps : cap.capabilities;
  if ((caps & V4L2_CAP_VIDEO_CAPTURE) == 0u) {
    if ((caps & V4L2_CAP_VIDEO_CAPTURE_MPLANE) != 0u) {
      return unsupported(where() + ": only multi-planar capture, which this backend does not do");
    }
    return unsupported(where() +
                       ": not a video capture node (a UVC camera's second node carries "
                       "metadata; try the other /dev/videoN or the by-id 'video-index0' link)");
  }
  if ((caps & V4L2_CAP_STREAMING) == 0u) {
    return unsupported(where() + ": no streaming (mmap) I/O");
  }
  return Status::ok();
}

Status V4l2Camera::negotiate_format() {
  const PixelFormat want = options_.format;
  v4l2_format f{};
  f.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  f.fmt.pix.width = static_cast<std::uint32_t>(options_.width);
  f.fmt.pix.height = static_cast<std::uint32_t>(options_.height);
  f.fmt.pix.pixelformat = v4l2_fourcc_of(want);
  f.fmt.pix.field = V4L2_FIELD_NONE;
  if (xioctl(VIDIOC_S_FMT, &f) < 0) {
    const int err = errno;
    if (err == EBUSY) {
      return io_error(where() + ": busy (another program is streaming from it)");
    }
    return unsupported(where() + ": VIDIOC_S_FMT " +
                       format_text(want, options_.width, options_.height) + ": " + errno_text(err) +
                       "; the device offers " + v4l2_describe_offers(sys_, fd_));
  }
  // S_FMT never fails for an unknown request: the driver picks the nearest it can do, so the
  // answer must be compared with the question.
  const int w = static_cast<int>(f.fmt.pix.width), h = static_cast<int>(f.fmt.pix.height);
  const bool format_ok = v4l2_fourcc_matches(want, f.fmt.pix.pixelformat);
  const bool size_ok = w == options_.width && h == options_.height;
  if (!format_ok || (!size_ok && !options_.accept_driver_size)) {
    return unsupported(where() + ": asked for " +
                       format_text(want, options_.width, options_.height) + ", the driver offers " +
                       v4l2_fourcc_text(f.fmt.pix.pixelformat) + " " + size_text(w, h) +
                       "; the device offers " + v4l2_describe_offers(sys_, fd_));
  }
  if (w <= 0 || h <= 0) return unsupported(where() + ": the driver chose size " + size_text(w, h));
  CameraFormat got;
  got.format = want;
  got.width = w;
  got.height = h;
  if (want == PixelFormat::kMjpeg) {
    got.row_stride = 0;
    got.max_frame_bytes = f.fmt.pix.sizeimage;
    if (got.max_frame_bytes == 0) {
      return unsupported(where() + ": the driver reports 0 bytes per MJPEG frame");
    }
  } else {
    const std::size_t min_stride = static_cast<std::size_t>(w) * v4l2_bytes_per_pixel(want);
    got.row_stride = f.fmt.pix.bytesperline == 0 ? min_stride : f.fmt.pix.bytesperline;
    if (got.row_stride < min_stride) {
      return unsupported(where() + ": the driver's row stride " + std::to_string(got.row_stride) +
                         " is below " + std::to_string(min_stride) + " bytes for " +
                         format_text(want, w, h));
    }
    got.max_frame_bytes = pixel_format_frame_bytes(want, w, h, got.row_stride);
    if (f.fmt.pix.sizeimage < got.max_frame_bytes) {
      return unsupported(where() + ": the driver's frame size " +
                         std::to_string(f.fmt.pix.sizeimage) + " is below the " +
                         std::to_string(got.max_frame_bytes) + " bytes of " +
                         format_text(want, w, h));
    }
  }
  if (have_format_) {
    // A reopened device must deliver what the pipeline was sized for.
    if (got.width != format_.width || got.height != format_.height ||
        got.row_stride != format_.row_stride || got.max_frame_bytes != format_.max_frame_bytes) {
      return unsupported(where() + ": after reopening it offers " + format_text(want, w, h) +
                         " (stride " + std::to_string(got.row_stride) + "), not the " +
                         format_text(format_.format, format_.width, format_.height) +
                         " streamed before");
    }
  } else {
    format_ = got;
    have_format_ = true;
  }
  return Status::ok();
}

Status V4l2Camera::map_buffers() {
  v4l2_requestbuffers rb{};
  rb.count = static_cast<std::uint32_t>(options_.buffers);
  rb.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  rb.memory = V4L2_MEMORY_MMAP;
  if (xioctl(VIDIOC_REQBUFS, &rb) < 0) {
    return io_error(where() + ": VIDIOC_REQBUFS " + std::to_string(options_.buffers) + ": " +
                    errno_text(errno));
  }
  // The driver may grant more than asked (its minimum) or fewer (memory); more than we can
  // track are simply never queued.
  const int granted = static_cast<int>(std::min<std::uint32_t>(rb.count, kMaxBuffers));
  if (granted <= options_.max_held) {
    return resource_exhausted(where() + ": the driver granted " + std::to_string(rb.count) +
                              " buffers; at least " + std::to_string(options_.max_held + 1) +
                              " are needed");
  }
  for (int i = 0; i < granted; ++i) {
    v4l2_buffer b{};
    b.index = static_cast<std::uint32_t>(i);
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    if (xioctl(VIDIOC_QUERYBUF, &b) < 0) {
      return io_error(where() + ": VIDIOC_QUERYBUF " + std::to_string(i) + ": " +
                      errno_text(errno));
    }
    if (b.length < format_.max_frame_bytes && options_.format != PixelFormat::kMjpeg) {
      return unsupported(where() + ": buffer " + std::to_string(i) + " has " +
                         std::to_string(b.length) + " bytes, a frame needs " +
                         std::to_string(format_.max_frame_bytes));
    }
    void* p = sys_.mmap(b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_,
                        static_cast<off_t>(b.m.offset));
    if (p == MAP_FAILED) {
      return io_error(where() + ": mmap of buffer " + std::to_string(i) + ": " + errno_text(errno));
    }
    buffers_[static_cast<std::size_t>(i)] = {p, b.length, false};
    buffer_count_ = i + 1;
  }
  for (int i = 0; i < buffer_count_; ++i) {
    v4l2_buffer b{};
    b.index = static_cast<std::uint32_t>(i);
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    if (xioctl(VIDIOC_QBUF, &b) < 0) {
      return io_error(where() + ": VIDIOC_QBUF " + std::to_string(i) + ": " + errno_text(errno));
    }
  }
  return Status::ok();
}

void V4l2Camera::close_device() {
  if (fd_ < 0) return;
  if (streaming_) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    (void)xioctl(VIDIOC_STREAMOFF, &type);  // fails on a vanished device; closing still frees
    streaming_ = false;
  }
  for (int i = 0; i < buffer_count_; ++i) {
    Buffer& b = buffers_[static_cast<std::size_t>(i)];
    if (b.address != nullptr) (void)sys_.munmap(b.address, b.length);
    b = Buffer{};
  }
  buffer_count_ = 0;
  (void)sys_.close(fd_);
  fd_ = -1;
}

void V4l2Camera::stop() {
  close_device();
  started_ = false;
  lost_ = false;
  held_ = 0;
}

Status V4l2Camera::lose(const char* call, int err) {
  lost_ = true;
  ++stats_.errors;
  backoff_ns_ = options_.reopen_initial.count() * kNsPerMs;
  next_reopen_ns_ = sys_.now_ns() + backoff_ns_;
  // Held frames still point into the mappings; those go when the last one is released.
  if (held_ == 0) close_device();
  return io_error(where() + ": device lost (" + call + ": " + errno_text(err) + "); reopening");
}

Status V4l2Camera::reopen(std::int64_t deadline_ns) {
  if (held_ > 0) {
    return failed_precondition(where() + ": device lost; release the held frames to reopen it");
  }
  close_device();
  std::string last_failure;
  while (true) {
    const std::int64_t now = sys_.now_ns();
    if (now < next_reopen_ns_) {
      if (next_reopen_ns_ > deadline_ns) {
        // Sleeping out the caller's timeout keeps a caller that loops on next() from spinning.
        sys_.sleep_ns(deadline_ns - now);
        return io_error(where() + ": device lost; " +
                        (last_failure.empty() ? "" : "reopening failed: " + last_failure + "; ") +
                        "next attempt in " +
                        std::to_string((next_reopen_ns_ - deadline_ns) / kNsPerMs) + " ms");
      }
      sys_.sleep_ns(next_reopen_ns_ - now);
      continue;
    }
    const Status s = open_device();
    if (s.is_ok()) {
      lost_ = false;
      ++stats_.reopens;
      backoff_ns_ = options_.reopen_initial.count() * kNsPerMs;
      return Status::ok();
    }
    ++stats_.errors;
    last_failure = s.message();
    backoff_ns_ = std::min(backoff_ns_ * 2, options_.reopen_max.count() * kNsPerMs);
    next_reopen_ns_ = sys_.now_ns() + backoff_ns_;
    if (sys_.now_ns() >= deadline_ns) {
      return io_error(where() + ": device lost; reopening failed: " + last_failure);
    }
  }
}

Status V4l2Camera::requeue(std::uint32_t index) {
  v4l2_buffer b{};
  b.index = index;
  b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  b.memory = V4L2_MEMORY_MMAP;
  if (xioctl(VIDIOC_QBUF, &b) < 0) {
    const int err = errno;
    if (device_gone(err)) return lose("VIDIOC_QBUF", err);
    ++stats_.errors;
    return io_error(where() + ": VIDIOC_QBUF " + std::to_string(index) + ": " + errno_text(err));
  }
  return Status::ok();
}

bool V4l2Camera::usable(const v4l2_buffer& b) const {
  if ((b.flags & V4L2_BUF_FLAG_ERROR) != 0u) return false;
  if (b.bytesused > buffers_[b.index].length) return false;
  // format().max_frame_bytes is a promise (recordings size their records by it), so a JPEG
  // larger than the driver's sizeimage is refused rather than handed out.
  if (format_.format == PixelFormat::kMjpeg) {
    return b.bytesused > 0 && b.bytesused <= format_.max_frame_bytes;
  }
  // A short raw frame would be read past its end by the conversion.
  return b.bytesused >= format_.max_frame_bytes;
}

Status V4l2Camera::take_newest(Frame* frame, bool* got) {
  *got = false;
  v4l2_buffer newest{};
  bool have = false;
  // At most one pass over the ring: a fast camera must not keep this loop going forever.
  for (int n = 0; n < buffer_count_; ++n) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    if (xioctl(VIDIOC_DQBUF, &b) < 0) {
      const int err = errno;
      if (err == EAGAIN) break;
      if (device_gone(err)) return lose("VIDIOC_DQBUF", err);
      ++stats_.errors;
      if (have) (void)requeue(newest.index);
      return io_error(where() + ": VIDIOC_DQBUF: " + errno_text(err));
    }
    if (b.index >= static_cast<std::uint32_t>(buffer_count_)) {
      ++stats_.errors;
      continue;  // not ours to requeue
    }
    if (!usable(b)) {
      ++stats_.errors;
      PANONAV_RETURN_IF_ERROR(requeue(b.index));
      continue;
    }
    if (have) {
      ++stats_.dropped;
      PANONAV_RETURN_IF_ERROR(requeue(newest.index));
    }
    newest = b;
    have = true;
  }
  if (!have) return Status::ok();
  Buffer& buf = buffers_[newest.index];
  buf.held = true;
  ++held_;
  ++stats_.frames;
  frame->data = static_cast<const std::uint8_t*>(buf.address);
  frame->bytes_used = newest.bytesused;
  frame->format = format_.format;
  frame->width = format_.width;
  frame->height = format_.height;
  frame->row_stride = format_.row_stride;
  frame->sequence = newest.sequence;
  frame->slot = newest.index;
  const bool monotonic =
      (newest.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
  // A driver without monotonic capture stamps gets the dequeue time instead: later than the
  // capture, but in the same clock domain as everything else.
  frame->timestamp_ns = monotonic
                            ? static_cast<std::int64_t>(newest.timestamp.tv_sec) * 1000000000 +
                                  static_cast<std::int64_t>(newest.timestamp.tv_usec) * 1000
                            : sys_.now_ns();
  *got = true;
  return Status::ok();
}

Status V4l2Camera::next(Frame* frame, std::chrono::milliseconds timeout) {
  if (!started_) return failed_precondition(where() + ": next() before start()");
  if (held_ >= options_.max_held) {
    return failed_precondition(where() + ": next() while holding " + std::to_string(held_) +
                               " frames (max_held " + std::to_string(options_.max_held) +
                               "); release one first");
  }
  const std::int64_t deadline = sys_.now_ns() + timeout.count() * kNsPerMs;
  if (lost_) PANONAV_RETURN_IF_ERROR(reopen(deadline));
  while (true) {
    const std::int64_t left = deadline - sys_.now_ns();
    pollfd p{fd_, POLLIN, 0};
    const int r = sys_.poll(&p, 1, poll_ms(left));
    if (r < 0) {
      const int err = errno;
      if (err == EINTR) continue;
      if (device_gone(err)) return lose("poll", err);
      ++stats_.errors;
      return io_error(where() + ": poll: " + errno_text(err));
    }
    if (r > 0) {
      bool got = false;
      PANONAV_RETURN_IF_ERROR(take_newest(frame, &got));
      if (got) return Status::ok();
      // POLLERR with nothing to dequeue: the driver has stopped streaming on its own.
      if ((p.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0) {
        return lose("poll", (p.revents & POLLNVAL) != 0 ? EBADF : EIO);
      }
    }
    if (sys_.now_ns() >= deadline) {
      ++stats_.timeouts;
      return {kCameraTimeout,
              where() + ": no frame within " + std::to_string(timeout.count()) + " ms"};
    }
  }
}

Status V4l2Camera::release(Frame* frame) {
  if (frame == nullptr || frame->slot >= static_cast<std::uint32_t>(kMaxBuffers) ||
      !buffers_[frame->slot].held) {
    return failed_precondition(where() + ": release() of a frame that is not held");
  }
  const std::uint32_t slot = frame->slot;
  buffers_[slot].held = false;
  --held_;
  *frame = Frame{};
  if (lost_) {
    if (held_ == 0) close_device();
    return Status::ok();
  }
  return requeue(slot);
}

}  // namespace panonav
