// SPDX-License-Identifier: Apache-2.0
// panonav embedded in a robot program, with the installed headers only (docs/API.md): frames
// from a camera (a replay folder here; a V4L2 device with --v4l2) through the network to
// free-space sectors, sent over CAN (a candump log here; SocketCAN with --socketcan IFACE).
//   embed MODEL FRAMES_DIR CAN_LOG [--mount-height M] [--v4l2 /dev/videoN] [--socketcan can0]
#include <panonav/cameras.hpp>
#include <panonav/can_buses.hpp>
#include <panonav/can_scan_sender.hpp>
#include <panonav/engine.hpp>
#include <panonav/free_space.hpp>
#include <panonav/model.hpp>
#include <panonav/preprocess.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

int fail(const panonav::Status& s) {
  std::fprintf(stderr, "embed: %s\n", s.to_string().c_str());
  return 1;
}

// The nearest obstacle sector, or -1.
int nearest_obstacle(const panonav::SectorScan& scan) {
  int best = -1;
  for (int i = 0; i < scan.count; ++i) {
    const panonav::Sector& s = scan.sectors[static_cast<std::size_t>(i)];
    if (s.state != panonav::SectorState::kObstacle) continue;
    if (best < 0 || s.range_m < scan.sectors[static_cast<std::size_t>(best)].range_m) best = i;
  }
  return best;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace panonav;
  if (argc < 4) {
    std::fprintf(stderr,
                 "usage: embed MODEL FRAMES_DIR CAN_LOG [--mount-height M] "
                 "[--v4l2 DEVICE] [--socketcan IFACE]\n");
    return 2;
  }
  CameraOptions camera_options;
  camera_options.backend = CameraBackend::kReplay;
  camera_options.device = argv[2];
  camera_options.realtime_pacing = false;  // as fast as the pipeline goes
  CanBusOptions bus_options;
  bus_options.backend = CanBusBackend::kLog;
  bus_options.log_path = argv[3];
  FreeSpaceOptions free_space_options;
  free_space_options.mount_height_m = 0.5f;  // the sample scenes' camera
  for (int i = 4; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--mount-height") == 0) {
      free_space_options.mount_height_m = std::strtof(argv[i + 1], nullptr);
    } else if (std::strcmp(argv[i], "--v4l2") == 0) {
      camera_options.backend = CameraBackend::kV4l2;
      camera_options.device = argv[i + 1];
    } else if (std::strcmp(argv[i], "--socketcan") == 0) {
      bus_options.backend = CanBusBackend::kSocketCan;
      bus_options.interface = argv[i + 1];
    } else {
      std::fprintf(stderr, "embed: unknown option '%s'\n", argv[i]);
      return 2;
    }
  }

  // Everything is allocated here, before the first frame.
  auto model = Model::load(argv[1]);
  if (!model) return fail(model.status());
  EngineOptions engine_options;
  engine_options.threads = 2;
  auto engine = Engine::create(*model, engine_options);
  if (!engine) return fail(engine.status());
  const int w = model->config().input_w, h = model->config().input_h;
  auto camera = open_camera(camera_options);
  if (!camera) return fail(camera.status());
  if (Status s = (*camera)->start(); !s) return fail(s);
  const CameraFormat format = (*camera)->format();
  PreprocessOptions pre_options;
  pre_options.format = format.format;
  pre_options.width = format.width;
  pre_options.height = format.height;
  pre_options.row_stride = format.row_stride;
  pre_options.target_width = w;
  pre_options.target_height = h;
  auto pre = Preprocessor::create(pre_options);
  if (!pre) return fail(pre.status());
  auto free_space = FreeSpace::create(free_space_options, w, h);
  if (!free_space) return fail(free_space.status());
  auto bus = open_can_bus(bus_options);
  if (!bus) return fail(bus.status());
  CanScanSender sender(**bus, CanScanSenderOptions{});
  std::vector<float> input(static_cast<std::size_t>(w) * h * 3);
  SectorScan scan;

  for (int frames = 0;;) {
    Frame frame;
    const Status got = (*camera)->next(&frame, std::chrono::milliseconds(1000));
    if (is_camera_end_of_stream(got)) break;
    if (!got) {  // a quiet camera or one bad frame: go on with the next
      std::fprintf(stderr, "embed: %s\n", got.to_string().c_str());
      if (is_camera_timeout(got) || got.code() == StatusCode::kDataLoss) continue;
      return fail(got);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const MutableFloatImageView view{input.data(), w, h, static_cast<std::size_t>(w) * 3};
    const Status pre_status = pre->process(frame.data, frame.bytes_used, view);
    scan.timestamp_ns = static_cast<std::uint64_t>(frame.timestamp_ns);
    scan.sequence = static_cast<std::uint32_t>(frame.sequence);
    (void)(*camera)->release(&frame);
    if (!pre_status) {
      std::fprintf(stderr, "embed: %s\n", pre_status.to_string().c_str());
      continue;
    }
    InferenceOutputs out;
    if (Status s = engine->run(input.data(), 0, &out); !s) return fail(s);
    const DepthView depth{out.depth, w, h, static_cast<std::size_t>(w)};
    const LabelView labels{out.labels, w, h, static_cast<std::size_t>(w)};
    if (Status s = free_space->compute(depth, labels, scan); !s) return fail(s);
    if (Status s = sender.send(scan); !s) return fail(s);
    const auto ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0);
    (void)sender.send_status(0, static_cast<std::uint32_t>(std::lround(ms.count())));
    const int near = nearest_obstacle(scan);
    int free = 0;
    for (int i = 0; i < scan.count; ++i) {
      free += scan.sectors[static_cast<std::size_t>(i)].state == SectorState::kFree;
    }
    std::printf(
        "frame %d: %d of %d sectors free, nearest obstacle %s%.2f m at %.0f deg, "
        "depth scale %.2f, %.1f ms\n",
        frames++, free, scan.count, near < 0 ? "none " : "",
        near < 0 ? 0.0 : scan.sectors[static_cast<std::size_t>(near)].range_m,
        near < 0 ? 0.0 : scan.centre_angle_rad(near) * 180.0 / M_PI,
        free_space->diagnostics().depth_scale, ms.count());
  }
  // The motor controller stops on this scan: always the last frame sent.
  const Status stopped = sender.send_stop();
  const Status flushed = (*bus)->flush();
  (*camera)->stop();
  return !stopped ? fail(stopped) : !flushed ? fail(flushed) : 0;
}
