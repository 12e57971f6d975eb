// SPDX-License-Identifier: Apache-2.0
// The daemon's frame pipeline: four threads and two newest-wins hand-overs.
//
//   capture thread     camera.next() -> preprocess into a model-input buffer -> release
//        | NewestSlot (one slot: a newer frame overwrites an untaken one; counted)
//   inference thread   engine + free-space sectors (Perception)
//        | NewestSlot
//   CAN thread         the only writer on the bus: scans, heartbeats, the final stop scan
//   timer thread       asks for a heartbeat at a fixed rate; logs statistics periodically
//
// Faults are kept as the protocol's health bits and are sent in every heartbeat: camera
// (no usable frame for a camera timeout: silence, unplug, only bad frames; one bad frame alone
// is counted and logged, and the frames around it go on normally), inference (engine or sectors
// error), bus (sends failing for longer than tx_timeout, or the controller bus-off / error passive)
// and latency (over budget, or no scan at all for `stall`). While the camera, inference or bus bit
// is set every scan is fail-safe: all sectors unknown. Each bit clears by itself when its stage
// works again.
//
// After start() the per-frame path allocates nothing and takes no lock: hand-overs are atomic
// exchanges, waits are futex waits (std::atomic::wait); only the timer thread uses a mutex.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "app/error_log.hpp"
#include "app/latency_histogram.hpp"
#include "app/newest_slot.hpp"
#include "app/scene_inference.hpp"
#include "app/view_tap.hpp"
#include "base/aligned_buffer.hpp"
#include "kernels/dispatch.hpp"
#include "panonav/camera.hpp"
#include "panonav/can_bus.hpp"
#include "panonav/can_scan_sender.hpp"
#include "vision/preprocessor.hpp"

namespace panonav::app {

struct PipelineOptions {
  std::chrono::milliseconds camera_timeout{500};
  // True when Frame::timestamp_ns is CLOCK_MONOTONIC capture time (V4L2, libcamera): latency
  // is then measured from it. Replays and mocks carry recorded times, so latency is measured
  // from the moment next() returned the frame.
  bool camera_clock_monotonic = false;
  vision::PreprocessFilter filter = vision::PreprocessFilter::kAuto;
  // The preprocessing loops' ISA: the engine's, so that --isa / model.isa pick both; unset:
  // the process's choice (PANONAV_ISA, else the best this CPU runs).
  std::optional<kernels::Isa> isa;
  CanScanSenderOptions can;
  std::chrono::milliseconds tx_timeout{50};
  double status_hz = 10.0;
  std::chrono::milliseconds latency_budget{0};  // 0: no latency fault
  std::chrono::milliseconds stall{2000};
  double stats_period_s = 10.0;  // 0: no statistics lines
  // Offline and tests: the capture thread waits until the previous frame's scan is sent, so
  // every frame is processed and none is overwritten.
  bool lockstep = false;
  std::function<void(const char* line)> log;  // statistics and error lines; default: stderr
  std::function<Status()> flush;              // called after the stop scan, e.g. SocketCAN's
  // The live view's tap (app/view_tap.hpp), offered every good result; null: no view.
  ViewTap* view_tap = nullptr;
};

// Counters since start(); each is read atomically.
struct PipelineStats {
  std::uint64_t frames_captured = 0;  // frames the camera delivered
  std::uint64_t camera_dropped = 0;   // frames the camera backend skipped (its stats().dropped)
  std::uint64_t overwritten = 0;      // hand-over: frames replaced before inference took them
  std::uint64_t camera_timeouts = 0;
  std::uint64_t camera_errors = 0;  // next() failures other than timeouts (unplug, I/O)
  std::uint64_t bad_frames = 0;     // frames the preprocessor refused
  std::uint64_t frames_inferred = 0;
  std::uint64_t inference_errors = 0;
  std::uint64_t scans_sent = 0;  // every scan the CAN thread sent, fail-safe ones included
  // Hand-over: scans replaced by a newer one before the CAN thread took them (a stalled bus
  // thread); scans_sent + scans_overwritten counts every scan the inference thread produced.
  std::uint64_t scans_overwritten = 0;
  std::uint64_t failsafe_scans = 0;
  std::uint64_t status_sent = 0;
  std::uint64_t can_errors = 0;                                 // sends that failed
  std::uint8_t faults = 0;                                      // PANONAV_CAN_HEALTH_* now
  float depth_scale = std::numeric_limits<float>::quiet_NaN();  // the last frame's; NaN: none
};

class Pipeline {
 public:
  // Starts `camera` and builds the preprocessor from its format to the model's input; every
  // buffer is allocated here. All references must outlive the pipeline.
  static Result<std::unique_ptr<Pipeline>> create(Camera& camera, SceneInference& inference,
                                                  CanBus& bus, PipelineOptions options);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  // Starts the four threads.
  Status start();
  // Stops the threads, sends the stop scan as the last frame, flushes, stops the camera.
  // Idempotent; the destructor calls it. Returns the first error of the stop scan or flush.
  Status stop();

  // The camera reported the end of its stream and every frame it gave has been processed.
  bool finished() const { return inference_done_.load(std::memory_order_acquire); }
  // A scan went out within the stall time (what feeds the systemd watchdog).
  bool alive() const;
  std::uint8_t faults() const { return faults_.load(std::memory_order_relaxed); }
  PipelineStats stats() const;
  void latency(LatencyHistogram::Snapshot* out) const { latency_.snapshot(out); }
  // One log line: "stats 10.0 s: 29.9 fps in, ... latency p50 .. p99 .. max .. ms, faults none
  // (...)" for the interval from `before` to `now` into `out` (kLineBytes); allocates nothing.
  static constexpr std::size_t kLineBytes = 512;
  static void describe(const PipelineStats& now, const PipelineStats& before, double seconds,
                       const LatencyHistogram::Snapshot& period, char* out);

 private:
  struct FrameSlot {
    AlignedBuffer input;         // model input, H x W x 3 floats
    bool has_frame = false;      // false: a camera fault marker, no pixels
    std::int64_t origin_ns = 0;  // where latency is measured from (steady clock)
    std::int64_t camera_ns = 0;  // Frame::timestamp_ns
  };
  struct ScanSlot {
    SectorScan scan;
    bool valid = false;  // scan holds a good result
    std::int64_t origin_ns = 0;
    std::int64_t camera_ns = 0;
  };
  struct Counter {
    std::atomic<std::uint64_t> n{0};
    void add(std::uint64_t k = 1) { n.fetch_add(k, std::memory_order_relaxed); }
    std::uint64_t get() const { return n.load(std::memory_order_relaxed); }
  };

  Pipeline(Camera& camera, SceneInference& inference, CanBus& bus, PipelineOptions options,
           vision::Preprocessor pre);
  void capture_loop();
  void inference_loop();
  void can_loop();
  void timer_loop();
  void publish_marker(std::int64_t now_ns);
  // After a frame that could not be used: a marker (so fail-safe scans go out) only once the
  // camera has given nothing usable for a camera timeout; one bad frame alone costs nothing
  // but its own count, and never displaces the good frame before it.
  void after_bad_frame(std::int64_t now_ns);
  void send_scan(ScanSlot& slot);
  void send_status();
  void note_send(const Status& s, std::int64_t now_ns);
  void set_fault(std::uint8_t bit, bool on);
  std::uint8_t health() const;

  Camera& camera_;
  CanBus& bus_;
  PipelineOptions options_;
  vision::Preprocessor pre_;
  SceneInference& model_;
  CanScanSender sender_;
  int sectors_ = 0;

  FrameSlot frames_[NewestSlot::kBuffers];
  ScanSlot scans_[NewestSlot::kBuffers];
  NewestSlot frame_slot_;
  NewestSlot scan_slot_;

  std::atomic<bool> stop_capture_{false};
  std::atomic<bool> stop_can_{false};
  std::atomic<bool> camera_ended_{false};
  std::atomic<bool> inference_done_{false};
  std::atomic<bool> status_due_{false};
  std::atomic<std::uint8_t> faults_{0};
  // Lockstep: scans sent, and a word that changes whenever the capture thread should look.
  std::atomic<std::uint64_t> scans_done_{0};
  std::atomic<std::uint32_t> progress_{0};
  std::uint64_t published_ = 0;         // capture thread's
  std::int64_t last_published_ns_ = 0;  // capture thread's: a frame or a marker
  std::unique_ptr<ErrorLog> errors_;    // capture thread's

  // CAN thread's own state.
  std::uint32_t scan_sequence_ = 0;
  std::uint64_t last_sent_ts_ns_ = 0;
  std::int64_t last_sent_at_ns_ = 0;
  std::int64_t failing_since_ns_ = 0;  // 0: the last send worked
  std::atomic<std::int64_t> last_scan_at_ns_{0};
  std::atomic<std::uint32_t> last_latency_ms_{0};

  // The inference thread's PerceptionReport, for the timer thread: the stats line's depth
  // scale, and the mount check's one log line per episode (logged by the timer thread, which
  // does all the pipeline's routine logging).
  void note_report(const PerceptionReport& r);
  void log_mount_check(char* line);
  bool mount_suspect_ = false;  // inference thread's
  std::atomic<float> depth_scale_{std::numeric_limits<float>::quiet_NaN()};
  std::atomic<float> mount_roll_{0.0f}, mount_pitch_{0.0f};
  std::atomic<float> configured_roll_{0.0f}, configured_pitch_{0.0f};
  std::atomic<bool> mount_log_pending_{false};
  LatencyHistogram latency_;

  Counter frames_captured_, camera_dropped_, camera_timeouts_, camera_errors_, bad_frames_,
      frames_inferred_, inference_errors_, scans_sent_, failsafe_scans_, status_sent_, can_errors_;

  std::mutex timer_mutex_;
  std::condition_variable timer_cv_;
  bool stop_timer_ = false;  // under timer_mutex_

  std::thread capture_thread_, inference_thread_, can_thread_, timer_thread_;
  bool started_ = false;
  bool stopped_ = false;
  Status stop_status_;
};

}  // namespace panonav::app
