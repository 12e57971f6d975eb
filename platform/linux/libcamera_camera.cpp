// SPDX-License-Identifier: Apache-2.0
// Written against libcamera 0.0.3 (Debian 12), whose API the later 0.x releases keep for what is
// used here: CameraManager, generateConfiguration/validate/configure, FrameBufferAllocator,
// Request with reuse(ReuseBuffers), and the requestCompleted/disconnected signals.
#include "linux/libcamera_camera.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <sys/mman.h>
#include <unistd.h>

#include <libcamera/libcamera.h>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <vector>

namespace panonav {
namespace {

namespace lc = libcamera;

lc::PixelFormat libcamera_format(PixelFormat f) {
  switch (f) {
    case PixelFormat::kYuyv:
      return lc::formats::YUYV;
    case PixelFormat::kNv12:
      return lc::formats::NV12;
    case PixelFormat::kRgb24:
      // libcamera names formats after DRM: BGR888 is R, G, B in memory order.
      return lc::formats::BGR888;
    case PixelFormat::kMjpeg:
      return lc::formats::MJPEG;
  }
  return {};
}

std::string size_text(const lc::Size& s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

// "YUYV 640x480 1280x720; MJPEG 1920x1080" from what the stream configuration can do.
std::string describe(const lc::StreamConfiguration& sc) {
  std::string out;
  for (const lc::PixelFormat& pf : sc.formats().pixelformats()) {
    if (!out.empty()) out += "; ";
    out += pf.toString();
    // append(), not `" " + ...`: GCC 12 warns falsely on the latter at -O3.
    for (const lc::Size& s : sc.formats().sizes(pf)) out.append(" ").append(size_text(s));
  }
  return out.empty() ? "nothing" : out;
}

}  // namespace

struct LibcameraCamera::Impl {
  struct Slot {
    std::unique_ptr<lc::Request> request;
    lc::FrameBuffer* buffer = nullptr;
    void* map = nullptr;
    std::size_t map_length = 0;
    const std::uint8_t* data = nullptr;
    bool held = false;
  };

  LibcameraOptions options;
  std::unique_ptr<lc::CameraManager> manager;
  std::shared_ptr<lc::Camera> camera;
  std::unique_ptr<lc::CameraConfiguration> config;
  std::unique_ptr<lc::FrameBufferAllocator> allocator;
  lc::Stream* stream = nullptr;
  std::array<Slot, kMaxBuffers> slots;
  int slot_count = 0;
  int event_fd = -1;
  bool acquired = false;
  bool running = false;
  int held = 0;
  CameraFormat format;
  CameraStats stats;
  // Written by libcamera's thread, read by next(): one slot for the newest completed request.
  std::atomic<int> ready{-1};
  std::atomic<std::uint64_t> dropped{0};
  std::atomic<bool> disconnected{false};

  std::string where() const {
    return "libcamera '" + (camera ? camera->id() : options.camera_id) + "'";
  }

  void on_complete(lc::Request* r) {
    if (r->status() == lc::Request::RequestCancelled) return;
    const int index = static_cast<int>(r->cookie());
    const int stale = ready.exchange(index);
    if (stale >= 0) {
      // Nobody took it: hand it straight back (queueRequest is thread-safe in libcamera).
      dropped.fetch_add(1, std::memory_order_relaxed);
      requeue(stale);
    }
    const std::uint64_t one = 1;
    (void)!::write(event_fd, &one, sizeof(one));
  }

  void on_disconnect() {
    disconnected = true;
    const std::uint64_t one = 1;
    (void)!::write(event_fd, &one, sizeof(one));
  }

  int requeue(int index) {
    lc::Request* r = slots[static_cast<std::size_t>(index)].request.get();
    r->reuse(lc::Request::ReuseBuffers);
    return camera->queueRequest(r);
  }

  Status configure();
  Status map_and_queue();
  void teardown();
};

LibcameraCamera::LibcameraCamera(LibcameraOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
}

LibcameraCamera::~LibcameraCamera() {
  stop();
}

std::string LibcameraCamera::library_version() {
  return lc::CameraManager::version();
}

Result<std::unique_ptr<LibcameraCamera>> LibcameraCamera::create(LibcameraOptions options) {
  if (options.width <= 0 || options.height <= 0 || options.width > 16384 ||
      options.height > 16384) {
    return invalid_argument("libcamera: size " + std::to_string(options.width) + "x" +
                            std::to_string(options.height) + " is outside 1..16384");
  }
  if (options.buffers < 2 || options.buffers > kMaxBuffers) {
    return invalid_argument("libcamera: " + std::to_string(options.buffers) + " buffers; use 2.." +
                            std::to_string(kMaxBuffers));
  }
  return std::unique_ptr<LibcameraCamera>(new LibcameraCamera(std::move(options)));
}

Status LibcameraCamera::start() {
  Impl& d = *impl_;
  if (d.running) return failed_precondition(d.where() + ": start() while already started");
  d.manager = std::make_unique<lc::CameraManager>();
  if (const int r = d.manager->start(); r < 0) {
    d.manager.reset();
    return io_error("libcamera: the camera manager did not start: " + std::string(strerror(-r)));
  }
  const std::vector<std::shared_ptr<lc::Camera>> cameras = d.manager->cameras();
  if (cameras.empty()) {
    d.teardown();
    return not_found("libcamera: no camera found (libcamera " + library_version() + ")");
  }
  d.camera = d.options.camera_id.empty() ? cameras.front() : d.manager->get(d.options.camera_id);
  if (!d.camera) {
    std::string ids;
    for (const auto& c : cameras) ids += (ids.empty() ? "" : ", ") + c->id();
    d.teardown();
    return not_found("libcamera: no camera '" + d.options.camera_id + "'; found " + ids);
  }
  if (d.camera->acquire() < 0) {
    const std::string w = d.where();
    d.teardown();
    return io_error(w + ": busy (another program has acquired it)");
  }
  d.acquired = true;
  Status s = d.configure();
  if (s.is_ok()) s = d.map_and_queue();
  if (!s.is_ok()) d.teardown();
  return s;
}

Status LibcameraCamera::Impl::configure() {
  const lc::StreamRole role = options.raw_role ? lc::StreamRole::Raw : lc::StreamRole::Viewfinder;
  config = camera->generateConfiguration({role});
  if (!config || config->empty()) {
    return unsupported(where() + ": no configuration for the " +
                       (options.raw_role ? "raw" : "viewfinder") + " role");
  }
  lc::StreamConfiguration& sc = config->at(0);
  const lc::PixelFormat want = libcamera_format(options.format);
  const lc::Size want_size(static_cast<unsigned>(options.width),
                           static_cast<unsigned>(options.height));
  sc.pixelFormat = want;
  sc.size = want_size;
  sc.bufferCount = static_cast<unsigned>(options.buffers);
  const lc::CameraConfiguration::Status v = config->validate();
  const std::string asked =
      std::string(pixel_format_name(options.format)) + " " + size_text(want_size);
  if (v == lc::CameraConfiguration::Invalid) {
    return unsupported(where() + ": asked for " + asked + ", which is invalid; it offers " +
                       describe(sc));
  }
  if (sc.pixelFormat != want || (sc.size != want_size && !options.accept_driver_size)) {
    return unsupported(where() + ": asked for " + asked + ", libcamera offers " +
                       sc.pixelFormat.toString() + " " + size_text(sc.size) +
                       "; the camera offers " + describe(sc));
  }
  if (const int r = camera->configure(config.get()); r < 0) {
    return io_error(where() + ": configure: " + std::string(strerror(-r)));
  }
  stream = sc.stream();
  format.format = options.format;
  format.width = static_cast<int>(sc.size.width);
  format.height = static_cast<int>(sc.size.height);
  format.row_stride = options.format == PixelFormat::kMjpeg ? 0 : sc.stride;
  format.max_frame_bytes =
      options.format == PixelFormat::kMjpeg
          ? sc.frameSize
          : pixel_format_frame_bytes(options.format, format.width, format.height, sc.stride);
  if (format.max_frame_bytes == 0)
    return unsupported(where() + ": libcamera reports 0-byte frames");
  return Status::ok();
}

Status LibcameraCamera::Impl::map_and_queue() {
  allocator = std::make_unique<lc::FrameBufferAllocator>(camera);
  if (allocator->allocate(stream) < 0) return io_error(where() + ": cannot allocate buffers");
  const auto& buffers = allocator->buffers(stream);
  if (buffers.size() < 2) {
    return resource_exhausted(where() + ": libcamera allocated " + std::to_string(buffers.size()) +
                              " buffers; 2 are needed");
  }
  slot_count = static_cast<int>(std::min<std::size_t>(buffers.size(), kMaxBuffers));
  for (int i = 0; i < slot_count; ++i) {
    Slot& slot = slots[static_cast<std::size_t>(i)];
    slot.buffer = buffers[static_cast<std::size_t>(i)].get();
    const auto& planes = slot.buffer->planes();
    // The frame view is one contiguous block (NV12: Y then UV), so every plane must live in
    // the first plane's dmabuf, each right after the one before.
    const int fd = planes[0].fd.get();
    std::size_t end = planes[0].offset + planes[0].length;
    for (std::size_t p = 1; p < planes.size(); ++p) {
      if (planes[p].fd.get() != fd || planes[p].offset != end) {
        return unsupported(where() + ": buffer planes are not contiguous in one dmabuf");
      }
      end = planes[p].offset + planes[p].length;
    }
    if (end - planes[0].offset < format.max_frame_bytes) {
      return unsupported(where() + ": buffer of " + std::to_string(end - planes[0].offset) +
                         " bytes for frames of " + std::to_string(format.max_frame_bytes));
    }
    void* m = ::mmap(nullptr, end, PROT_READ, MAP_SHARED, fd, 0);
    if (m == MAP_FAILED) return io_error(where() + ": mmap: " + std::string(strerror(errno)));
    slot.map = m;
    slot.map_length = end;
    slot.data = static_cast<const std::uint8_t*>(m) + planes[0].offset;
    slot.request = camera->createRequest(static_cast<std::uint64_t>(i));
    if (!slot.request || slot.request->addBuffer(stream, slot.buffer) < 0) {
      return io_error(where() + ": cannot create request " + std::to_string(i));
    }
  }
  event_fd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (event_fd < 0) return io_error(where() + ": eventfd: " + std::string(strerror(errno)));
  camera->requestCompleted.connect(this, &Impl::on_complete);
  camera->disconnected.connect(this, &Impl::on_disconnect);
  if (const int r = camera->start(); r < 0) {
    return io_error(where() + ": start: " + std::string(strerror(-r)));
  }
  running = true;
  for (int i = 0; i < slot_count; ++i) {
    if (const int r = camera->queueRequest(slots[static_cast<std::size_t>(i)].request.get());
        r < 0) {
      return io_error(where() + ": queueRequest: " + std::string(strerror(-r)));
    }
  }
  return Status::ok();
}

void LibcameraCamera::Impl::teardown() {
  if (running) camera->stop();  // completes every queued request as cancelled
  running = false;
  if (camera) {
    camera->requestCompleted.disconnect(this);
    camera->disconnected.disconnect(this);
  }
  for (Slot& s : slots) {
    if (s.map != nullptr) ::munmap(s.map, s.map_length);
    s = Slot{};
  }
  slot_count = 0;
  held = 0;
  ready = -1;
  allocator.reset();
  config.reset();
  if (acquired) camera->release();
  acquired = false;
  camera.reset();
  if (manager) manager->stop();
  manager.reset();
  if (event_fd >= 0) ::close(event_fd);
  event_fd = -1;
}

void LibcameraCamera::stop() {
  impl_->teardown();
}

Status LibcameraCamera::next(Frame* frame, std::chrono::milliseconds timeout) {
  Impl& d = *impl_;
  if (!d.running) return failed_precondition(d.where() + ": next() before start()");
  if (d.held >= 1) return failed_precondition(d.where() + ": next() while holding a frame");
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    if (d.disconnected) {
      ++d.stats.errors;
      return io_error(d.where() + ": camera disconnected");
    }
    const int index = d.ready.exchange(-1);
    if (index >= 0) {
      Impl::Slot& slot = d.slots[static_cast<std::size_t>(index)];
      const lc::FrameMetadata& md = slot.buffer->metadata();
      if (md.status != lc::FrameMetadata::FrameSuccess) {
        ++d.stats.errors;
        d.requeue(index);
        continue;
      }
      std::size_t used = 0;
      for (const auto& p : md.planes()) used += p.bytesused;
      slot.held = true;
      ++d.held;
      ++d.stats.frames;
      frame->data = slot.data;
      frame->bytes_used = used;
      frame->format = d.format.format;
      frame->width = d.format.width;
      frame->height = d.format.height;
      frame->row_stride = d.format.row_stride;
      frame->timestamp_ns = static_cast<std::int64_t>(md.timestamp);
      frame->sequence = md.sequence;
      frame->slot = static_cast<std::uint32_t>(index);
      return Status::ok();
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      ++d.stats.timeouts;
      return {kCameraTimeout,
              d.where() + ": no frame within " + std::to_string(timeout.count()) + " ms"};
    }
    pollfd p{d.event_fd, POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(left.count()));
    if (r > 0) {
      std::uint64_t count = 0;
      (void)!::read(d.event_fd, &count, sizeof(count));
    } else if (r < 0 && errno != EINTR) {
      ++d.stats.errors;
      return io_error(d.where() + ": poll: " + std::string(strerror(errno)));
    }
  }
}

Status LibcameraCamera::release(Frame* frame) {
  Impl& d = *impl_;
  if (frame == nullptr || frame->slot >= static_cast<std::uint32_t>(d.slot_count) ||
      !d.slots[frame->slot].held) {
    return failed_precondition(d.where() + ": release() of a frame that is not held");
  }
  const int index = static_cast<int>(frame->slot);
  d.slots[frame->slot].held = false;
  --d.held;
  *frame = Frame{};
  if (const int r = d.requeue(index); r < 0) {
    ++d.stats.errors;
    return io_error(d.where() + ": queueRequest: " + std::string(strerror(-r)));
  }
  return Status::ok();
}

CameraFormat LibcameraCamera::format() const {
  return impl_->format;
}

CameraStats LibcameraCamera::stats() const {
  CameraStats s = impl_->stats;
  s.dropped = impl_->dropped.load(std::memory_order_relaxed);
  return s;
}

}  // namespace panonav
