// SPDX-License-Identifier: Apache-2.0
#include "app/pipeline.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <utility>

#include "panonav_can.h"

namespace panonav::app {
namespace {

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

constexpr std::uint8_t kFailSafeFaults =
    PANONAV_CAN_HEALTH_CAMERA | PANONAV_CAN_HEALTH_INFERENCE | PANONAV_CAN_HEALTH_BUS;
constexpr std::int64_t kMs = 1000000;

// After an error that returns at once (unplugged device), wait a little before asking again so
// the capture thread does not spin; the backend's own reopen backoff does the rest.
constexpr auto kErrorPause = std::chrono::milliseconds(10);

// The stop scan is tried this many times, this far apart, before stop() reports the failure.
constexpr int kStopAttempts = 20;
constexpr auto kStopRetryPause = std::chrono::milliseconds(5);

void fill_unknown(SectorScan& scan, int count) {
  scan.count = count;
  scan.angle_increment_rad = 6.28318530717958647692f / static_cast<float>(count);
  for (int i = 0; i < count; ++i) scan.sectors[static_cast<std::size_t>(i)] = Sector{};
}

}  // namespace

Result<std::unique_ptr<Pipeline>> Pipeline::create(Camera& camera, SceneInference& inference,
                                                   CanBus& bus, PipelineOptions options) {
  if (options.status_hz <= 0.0) return invalid_argument("pipeline: status rate must be > 0");
  PANONAV_RETURN_IF_ERROR(camera.start());
  const CameraFormat f = camera.format();
  vision::PreprocessOptions po;
  po.format = f.format;
  po.width = f.width;
  po.height = f.height;
  po.row_stride = f.row_stride;
  po.target_width = inference.input_width();
  po.target_height = inference.input_height();
  po.filter = options.filter;
  po.isa = options.isa;
  auto pre = vision::Preprocessor::create(po);
  if (!pre) {
    camera.stop();
    return pre.status();
  }
  std::unique_ptr<Pipeline> p(
      new Pipeline(camera, inference, bus, std::move(options), std::move(*pre)));
  const std::size_t bytes =
      static_cast<std::size_t>(po.target_width) * po.target_height * 3 * sizeof(float);
  for (FrameSlot& s : p->frames_) {
    s.input = AlignedBuffer(bytes);
    if (s.input.failed()) {
      camera.stop();
      return resource_exhausted("pipeline: no memory for the frame buffers");
    }
  }
  return p;
}

Pipeline::Pipeline(Camera& camera, SceneInference& inference, CanBus& bus, PipelineOptions options,
                   vision::Preprocessor pre)
    : camera_(camera),
      bus_(bus),
      options_(std::move(options)),
      pre_(std::move(pre)),
      model_(inference),
      sender_(bus, options_.can),
      sectors_(inference.sectors()) {
  if (!options_.log) {
    options_.log = [](const char* line) { std::fprintf(stderr, "%s\n", line); };
  }
  errors_ = std::make_unique<ErrorLog>(options_.log, 1000 * kMs);
}

Pipeline::~Pipeline() {
  (void)stop();
}

Status Pipeline::start() {
  if (started_) return failed_precondition("pipeline: started twice");
  started_ = true;
  const std::int64_t t = now_ns();
  last_scan_at_ns_.store(t);
  last_sent_at_ns_ = t;
  last_published_ns_ = t;
  can_thread_ = std::thread([this] { can_loop(); });
  inference_thread_ = std::thread([this] { inference_loop(); });
  capture_thread_ = std::thread([this] { capture_loop(); });
  timer_thread_ = std::thread([this] { timer_loop(); });
  return Status::ok();
}

Status Pipeline::stop() {
  if (stopped_) return stop_status_;
  stopped_ = true;
  if (started_) {
    // Upstream first, so that nothing new reaches the bus after the stop scan.
    stop_capture_.store(true);
    progress_.fetch_add(1);
    progress_.notify_all();
    capture_thread_.join();
    frame_slot_.wake();
    inference_thread_.join();
    {
      std::lock_guard<std::mutex> lock(timer_mutex_);
      stop_timer_ = true;
    }
    timer_cv_.notify_all();
    timer_thread_.join();
    stop_can_.store(true);
    scan_slot_.wake();
    can_thread_.join();  // sends the stop scan last
  }
  camera_.stop();
  return stop_status_;
}

void Pipeline::set_fault(std::uint8_t bit, bool on) {
  if (on) {
    faults_.fetch_or(bit, std::memory_order_relaxed);
  } else {
    faults_.fetch_and(static_cast<std::uint8_t>(~bit), std::memory_order_relaxed);
  }
}

bool Pipeline::alive() const {
  return now_ns() - last_scan_at_ns_.load(std::memory_order_relaxed) < options_.stall.count() * kMs;
}

std::uint8_t Pipeline::health() const {
  std::uint8_t h = faults_.load(std::memory_order_relaxed);
  if (started_ && !alive()) h |= PANONAV_CAN_HEALTH_LATENCY;
  return h;
}

// --- capture ------------------------------------------------------------------------------

void Pipeline::publish_marker(std::int64_t t) {
  FrameSlot& slot = frames_[frame_slot_.write_index()];
  slot.has_frame = false;
  slot.origin_ns = t;
  slot.camera_ns = 0;
  frame_slot_.publish();
  ++published_;
  last_published_ns_ = t;
}

void Pipeline::after_bad_frame(std::int64_t t) {
  if (t - last_published_ns_ < options_.camera_timeout.count() * kMs) return;
  set_fault(PANONAV_CAN_HEALTH_CAMERA, true);
  publish_marker(t);
}

void Pipeline::capture_loop() {
  while (!stop_capture_.load(std::memory_order_relaxed)) {
    if (options_.lockstep) {
      // Wait for the scan of everything published so far.
      for (;;) {
        const std::uint32_t seen = progress_.load(std::memory_order_acquire);
        if (stop_capture_.load() || scans_done_.load(std::memory_order_acquire) >= published_) {
          break;
        }
        progress_.wait(seen);
      }
      if (stop_capture_.load()) break;
    }
    Frame frame;
    const Status s = camera_.next(&frame, options_.camera_timeout);
    const std::int64_t t = now_ns();
    if (s.is_ok()) {
      frames_captured_.add();
      FrameSlot& slot = frames_[frame_slot_.write_index()];
      const vision::MutableFloatImageView view{
          reinterpret_cast<float*>(slot.input.data()), pre_.options().target_width,
          pre_.options().target_height, static_cast<std::size_t>(pre_.options().target_width) * 3};
      const Status p = pre_.process(frame.data, frame.bytes_used, view);
      slot.camera_ns = frame.timestamp_ns;
      slot.origin_ns = options_.camera_clock_monotonic ? frame.timestamp_ns : t;
      (void)camera_.release(&frame);  // a frame we hold is always ours to give back
      camera_dropped_.n.store(camera_.stats().dropped, std::memory_order_relaxed);
      if (p.is_ok()) {
        set_fault(PANONAV_CAN_HEALTH_CAMERA, false);
        slot.has_frame = true;
        frame_slot_.publish();
        ++published_;
        last_published_ns_ = t;
      } else {
        bad_frames_.add();
        errors_->report(
            "bad frame",
            "sequence " + std::to_string(frame.sequence) + ": " + p.message() + " (frame skipped)",
            t);
        after_bad_frame(t);
      }
      continue;
    }
    if (is_camera_end_of_stream(s)) {
      errors_->flush();
      camera_ended_.store(true, std::memory_order_release);
      frame_slot_.wake();
      return;
    }
    if (is_camera_timeout(s)) {
      camera_timeouts_.add();
      set_fault(PANONAV_CAN_HEALTH_CAMERA, true);
      publish_marker(t);  // the camera was silent for a timeout: a fail-safe scan goes out
      continue;
    }
    camera_errors_.add();
    errors_->report("camera error", s.message(), t);
    after_bad_frame(t);
    // A skipped frame (DataLoss) is read past at once; anything else may be a device that is
    // gone, which would fail again immediately.
    if (s.code() != StatusCode::kDataLoss) std::this_thread::sleep_for(kErrorPause);
  }
  errors_->flush();
}

// --- inference ----------------------------------------------------------------------------

void Pipeline::inference_loop() {
  for (;;) {
    const std::uint32_t seen = frame_slot_.wake_count();
    // Read the end before trying to take: the capture thread publishes its last frame before
    // it says it ended, so seeing the end first means that frame is visible to take() (read
    // after take(), a frame published in between would be left behind).
    const bool ended = stop_capture_.load() || camera_ended_.load(std::memory_order_acquire);
    if (frame_slot_.take()) {
      const FrameSlot& in = frames_[frame_slot_.read_index()];
      ScanSlot& out = scans_[scan_slot_.write_index()];
      out.origin_ns = in.origin_ns;
      out.camera_ns = in.camera_ns;
      out.valid = false;
      if (in.has_frame) {
        const Status s = model_.run(reinterpret_cast<const float*>(in.input.data()), out.scan);
        out.valid = s.is_ok();
        set_fault(PANONAV_CAN_HEALTH_INFERENCE, !s.is_ok());
        if (s.is_ok()) {
          frames_inferred_.add();
          note_report(model_.report());
          if (options_.view_tap != nullptr) {
            options_.view_tap->offer(reinterpret_cast<const float*>(in.input.data()),
                                     model_.last_outputs(), out.scan, model_.last_diagnostics(),
                                     in.camera_ns,
                                     static_cast<double>(now_ns() - in.origin_ns) * 1e-6);
          }
        } else {
          inference_errors_.add();
        }
      }
      scan_slot_.publish();
      continue;
    }
    if (ended) break;
    frame_slot_.wait(seen);
  }
  // Done only when the CAN thread has what we produced: it takes before it looks at stop.
  if (camera_ended_.load()) inference_done_.store(true, std::memory_order_release);
}

void Pipeline::note_report(const PerceptionReport& r) {
  depth_scale_.store(r.depth_scale, std::memory_order_relaxed);
  // The degraded-model bit (docs/PROTOCOL.md): the scans still go out, but the perception they
  // come from no longer matches the configured mount. It clears when the mount agrees again.
  set_fault(PANONAV_CAN_HEALTH_DEGRADED_MODEL, r.mount_suspect);
  if (r.mount_suspect && !mount_suspect_) {
    mount_roll_.store(r.mount_roll_rad, std::memory_order_relaxed);
    mount_pitch_.store(r.mount_pitch_rad, std::memory_order_relaxed);
    configured_roll_.store(r.configured_roll_rad, std::memory_order_relaxed);
    configured_pitch_.store(r.configured_pitch_rad, std::memory_order_relaxed);
    mount_log_pending_.store(true, std::memory_order_release);
  }
  mount_suspect_ = r.mount_suspect;
}

void Pipeline::log_mount_check(char* line) {
  if (!mount_log_pending_.exchange(false, std::memory_order_acquire)) return;
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  std::snprintf(line, kLineBytes,
                "mount check: camera looks %.1f deg rolled / %.1f deg pitched, configured %.1f / "
                "%.1f deg: knocked, or the mount section is wrong (health: degraded model)",
                mount_roll_.load(std::memory_order_relaxed) * kDeg,
                mount_pitch_.load(std::memory_order_relaxed) * kDeg,
                configured_roll_.load(std::memory_order_relaxed) * kDeg,
                configured_pitch_.load(std::memory_order_relaxed) * kDeg);
  options_.log(line);
}

// --- CAN ----------------------------------------------------------------------------------

void Pipeline::note_send(const Status& s, std::int64_t t) {
  if (s.is_ok() && !bus_.faulted()) {
    failing_since_ns_ = 0;
    set_fault(PANONAV_CAN_HEALTH_BUS, false);
    return;
  }
  if (!s.is_ok()) can_errors_.add();
  if (failing_since_ns_ == 0) failing_since_ns_ = t;
  if (bus_.faulted() || t - failing_since_ns_ >= options_.tx_timeout.count() * kMs) {
    set_fault(PANONAV_CAN_HEALTH_BUS, true);
  }
}

void Pipeline::send_scan(ScanSlot& slot) {
  SectorScan& scan = slot.scan;
  const bool failsafe = !slot.valid || (faults_.load() & kFailSafeFaults) != 0;
  if (failsafe) fill_unknown(scan, sectors_);
  const std::int64_t t = now_ns();
  // The receiver accepts only scans newer in timestamp and sequence than the last one: a
  // marker has no camera time, so it runs on from the last scan by the wall time between.
  std::uint64_t ts = slot.camera_ns > 0
                         ? static_cast<std::uint64_t>(slot.camera_ns)
                         : last_sent_ts_ns_ + static_cast<std::uint64_t>(t - last_sent_at_ns_);
  if (scan_sequence_ > 0 && ts < last_sent_ts_ns_ + static_cast<std::uint64_t>(kMs)) {
    ts = last_sent_ts_ns_ + static_cast<std::uint64_t>(kMs);
  }
  scan.timestamp_ns = ts;
  scan.sequence = scan_sequence_++;
  const Status s = sender_.send(scan);
  const std::int64_t done = now_ns();
  last_sent_ts_ns_ = ts;
  last_sent_at_ns_ = done;
  note_send(s, done);
  scans_sent_.add();
  if (failsafe) failsafe_scans_.add();
  last_scan_at_ns_.store(done, std::memory_order_relaxed);
  if (slot.valid) {
    const std::int64_t latency = done - slot.origin_ns;
    latency_.add(latency);
    last_latency_ms_.store(static_cast<std::uint32_t>(latency / kMs), std::memory_order_relaxed);
    if (options_.latency_budget.count() > 0) {
      set_fault(PANONAV_CAN_HEALTH_LATENCY, latency > options_.latency_budget.count() * kMs);
    }
  }
}

void Pipeline::send_status() {
  const Status s = sender_.send_status(health(), last_latency_ms_.load());
  note_send(s, now_ns());
  status_sent_.add();
}

void Pipeline::can_loop() {
  for (;;) {
    const std::uint32_t seen = scan_slot_.wake_count();
    const bool stopping = stop_can_.load();  // before take(), as in the inference loop
    bool worked = false;
    if (scan_slot_.take()) {
      send_scan(scans_[scan_slot_.read_index()]);
      scans_done_.fetch_add(1, std::memory_order_release);
      progress_.fetch_add(1, std::memory_order_release);
      progress_.notify_all();
      worked = true;
    }
    if (status_due_.exchange(false)) {
      send_status();
      worked = true;
    }
    if (worked) continue;
    if (stopping) break;
    scan_slot_.wait(seen);
  }
  // The stop scan is what tells the controller to stop: a bus that refuses it for a moment
  // (a full queue, a transient error) gets it again, each time as a newer scan.
  Status s = sender_.send_stop();
  for (int attempt = 1; !s.is_ok() && attempt < kStopAttempts; ++attempt) {
    can_errors_.add();
    std::this_thread::sleep_for(kStopRetryPause);
    s = sender_.send_stop();
  }
  if (s.is_ok() && options_.flush) s = options_.flush();
  stop_status_ = std::move(s);
}

// --- timer --------------------------------------------------------------------------------

void Pipeline::timer_loop() {
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / options_.status_hz));
  const auto stats_period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(options_.stats_period_s));
  auto next = Clock::now();
  auto stats_at = next + stats_period;
  auto stats_from = next;
  PipelineStats before = stats();
  auto snap_before = std::make_unique<LatencyHistogram::Snapshot>();
  auto snap_now = std::make_unique<LatencyHistogram::Snapshot>();
  auto snap_period = std::make_unique<LatencyHistogram::Snapshot>();
  char line[kLineBytes];
  std::unique_lock<std::mutex> lock(timer_mutex_);
  while (!stop_timer_) {
    status_due_.store(true);
    scan_slot_.wake();
    next += period;
    log_mount_check(line);
    if (options_.stats_period_s > 0 && Clock::now() >= stats_at) {
      const PipelineStats now = stats();
      latency_.snapshot(snap_now.get());
      const double secs = std::chrono::duration<double>(Clock::now() - stats_from).count();
      *snap_period = snap_now->diff(*snap_before);
      describe(now, before, secs, *snap_period, line);
      options_.log(line);
      before = now;
      std::swap(snap_before, snap_now);
      stats_from = Clock::now();
      stats_at += stats_period;
    }
    timer_cv_.wait_until(lock, next, [this] { return stop_timer_; });
  }
  log_mount_check(line);  // a suspect mount seen in the last frames before the stop
}

PipelineStats Pipeline::stats() const {
  PipelineStats s;
  s.frames_captured = frames_captured_.get();
  s.camera_dropped = camera_dropped_.get();
  s.overwritten = frame_slot_.overwritten();
  s.camera_timeouts = camera_timeouts_.get();
  s.camera_errors = camera_errors_.get();
  s.bad_frames = bad_frames_.get();
  s.frames_inferred = frames_inferred_.get();
  s.inference_errors = inference_errors_.get();
  s.scans_sent = scans_sent_.get();
  s.scans_overwritten = scan_slot_.overwritten();
  s.failsafe_scans = failsafe_scans_.get();
  s.status_sent = status_sent_.get();
  s.can_errors = can_errors_.get();
  s.faults = health();
  s.depth_scale = depth_scale_.load(std::memory_order_relaxed);
  return s;
}

void Pipeline::describe(const PipelineStats& now, const PipelineStats& before, double seconds,
                        const LatencyHistogram::Snapshot& period, char* out) {
  const double secs = seconds > 0 ? seconds : 1.0;
  char faults[48] = "";
  const struct {
    std::uint8_t bit;
    const char* name;
  } names[] = {{PANONAV_CAN_HEALTH_CAMERA, "camera"},
               {PANONAV_CAN_HEALTH_INFERENCE, "inference"},
               {PANONAV_CAN_HEALTH_LATENCY, "latency"},
               {PANONAV_CAN_HEALTH_DEGRADED_MODEL, "degraded"},
               {PANONAV_CAN_HEALTH_BUS, "bus"}};
  std::size_t used = 0;
  for (const auto& n : names) {
    if ((now.faults & n.bit) == 0) continue;
    const int k =
        std::snprintf(faults + used, sizeof faults - used, "%s%s", used == 0 ? "" : ",", n.name);
    if (k > 0) used += static_cast<std::size_t>(k);
  }
  char scale[32] = "none";
  if (std::isfinite(now.depth_scale)) {
    std::snprintf(scale, sizeof scale, "%.3f", static_cast<double>(now.depth_scale));
  }
  std::snprintf(out, kLineBytes,
                "stats %.1f s: %.1f fps in, %.1f fps inferred, dropped %" PRIu64
                " camera + %" PRIu64
                " hand-over, latency p50 %.1f p99 %.1f max %.1f ms, faults %s (timeouts %" PRIu64
                ", camera errors %" PRIu64 ", bad frames %" PRIu64 ", inference errors %" PRIu64
                ", CAN errors %" PRIu64 ", fail-safe scans %" PRIu64 "), depth scale %s",
                seconds, static_cast<double>(now.frames_captured - before.frames_captured) / secs,
                static_cast<double>(now.frames_inferred - before.frames_inferred) / secs,
                now.camera_dropped - before.camera_dropped, now.overwritten - before.overwritten,
                period.percentile_ms(50), period.percentile_ms(99), period.max_ms,
                used == 0 ? "none" : faults, now.camera_timeouts - before.camera_timeouts,
                now.camera_errors - before.camera_errors, now.bad_frames - before.bad_frames,
                now.inference_errors - before.inference_errors, now.can_errors - before.can_errors,
                now.failsafe_scans - before.failsafe_scans, scale);
}

}  // namespace panonav::app
