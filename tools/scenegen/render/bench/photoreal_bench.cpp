// SPDX-License-Identifier: Apache-2.0
// panonav-photoreal-bench: renders the benchmark room (bench_room.hpp) N times, each time from
// another camera pose and seed with a fresh BVH, as the generator would, and prints
// panoramas/s against the target of 10 panoramas/s at 256 x 128 on 2 cores.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <sys/resource.h>

#include "codecs/image_file.hpp"
#include "render/bench/bench_room.hpp"
#include "render/photoreal_renderer.hpp"

namespace {

using panonav::scenegen::RenderOptions;

constexpr const char* kUsage =
    "usage: panonav-photoreal-bench [--count N] [--width W] [--height H] [--threads T]\n"
    "         [--spp S] [--light-samples L] [--bounces B] [--bounce-samples K]\n"
    "         [--filter RADIUS] [--seed S] [--effects]\n"
    "         [--bvh low|medium|high] [--out FILE.png [--zoom Z]]\n"
    "Renders the benchmark room N times (default 30) at W x H (256 x 128) and prints\n"
    "panoramas/s; --effects draws random camera effects per panorama; --out writes the first\n"
    "panorama's colour (and FILE_depth.png, FILE_mask.png beside it).\n";

struct Args {
  int count = 30;
  std::uint64_t seed = 1;
  bool effects = false;
  int zoom = 1;  // --out written this many times larger (nearest pixel), to look at
  std::string out;
  RenderOptions options;
};

// CPU seconds of all of this process's threads: on a shared machine the wall time depends on
// what else runs, the CPU time far less.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

bool parse_int(const char* text, int lo, int hi, int& out) {
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || v < lo || v > hi) return false;
  out = static_cast<int>(v);
  return true;
}

bool parse(int argc, char** argv, Args& a) {
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--effects") {
      a.effects = true;
      continue;
    }
    if (i + 1 >= argc) return false;
    const char* value = argv[++i];
    int seed = 0;
    bool ok = true;
    if (flag == "--count") {
      ok = parse_int(value, 1, 100000, a.count);
    } else if (flag == "--width") {
      ok = parse_int(value, 2, 16384, a.options.width);
    } else if (flag == "--height") {
      ok = parse_int(value, 1, 8192, a.options.height);
    } else if (flag == "--threads") {
      ok = parse_int(value, 1, 256, a.options.threads);
    } else if (flag == "--spp") {
      ok = parse_int(value, 1, 4096, a.options.samples_per_pixel);
    } else if (flag == "--light-samples") {
      ok = parse_int(value, 1, 256, a.options.light_samples);
    } else if (flag == "--bounce-samples") {
      ok = parse_int(value, 1, 4096, a.options.bounce_samples);
    } else if (flag == "--filter") {
      ok = parse_int(value, 0, 64, a.options.indirect_filter_radius);
    } else if (flag == "--bounces") {
      ok = parse_int(value, 0, 16, a.options.bounces);
    } else if (flag == "--seed") {
      ok = parse_int(value, 0, 1 << 30, seed);
      a.seed = static_cast<std::uint64_t>(seed);
    } else if (flag == "--bvh") {
      const std::string q = value;
      ok = q == "low" || q == "medium" || q == "high";
      a.options.bvh_quality = q == "low"    ? panonav::scenegen::BvhQuality::kLow
                              : q == "high" ? panonav::scenegen::BvhQuality::kHigh
                                            : panonav::scenegen::BvhQuality::kMedium;
    } else if (flag == "--zoom") {
      ok = parse_int(value, 1, 16, a.zoom);
    } else if (flag == "--out") {
      a.out = value;
    } else {
      ok = false;
    }
    if (!ok) return false;
  }
  return true;
}

panonav::Status write_outputs(const std::string& path,
                              const panonav::scenegen::PhotorealPanorama& p, int zoom) {
  namespace vision = panonav::vision;
  const auto w = static_cast<std::size_t>(p.width);
  const auto zw = w * zoom;
  std::vector<std::uint8_t> big(zw * p.height * zoom * 3);
  for (std::size_t y = 0; y < static_cast<std::size_t>(p.height) * zoom; ++y) {
    for (std::size_t x = 0; x < zw; ++x) {
      for (int c = 0; c < 3; ++c) {
        big[(y * zw + x) * 3 + c] = p.rgb[((y / zoom) * w + x / zoom) * 3 + c];
      }
    }
  }
  PANONAV_RETURN_IF_ERROR(panonav::codecs::write_png_rgb(
      path, vision::ImageView{big.data(), p.width * zoom, p.height * zoom, zw * 3}));
  const std::string stem =
      path.size() > 4 && path.ends_with(".png") ? path.substr(0, path.size() - 4) : path;
  // Depth as grey, 0 at the camera to white at 8 m, to look at; the training files have their
  // own 16-bit encoding (docs/SCENEGEN.md).
  std::vector<std::uint8_t> depth(w * p.height), mask(w * p.height);
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const float d = p.depth[i];
    depth[i] = d < 8.0f ? static_cast<std::uint8_t>(d / 8.0f * 255.0f) : 255;
    mask[i] = static_cast<std::uint8_t>(p.robot_mask[i] * 255);
  }
  PANONAV_RETURN_IF_ERROR(panonav::codecs::write_png_gray(
      stem + "_depth.png", vision::GrayView{depth.data(), p.width, p.height, w}));
  return panonav::codecs::write_png_gray(stem + "_mask.png",
                                         vision::GrayView{mask.data(), p.width, p.height, w});
}

}  // namespace

int main(int argc, char** argv) {
  using namespace panonav::scenegen;
  Args a;
  if (!parse(argc, argv, a)) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  auto device = EmbreeDevice::create();
  if (!device) {
    std::fprintf(stderr, "%s\n", device.status().to_string().c_str());
    return 1;
  }
  RenderTimings total;
  double scene_s = 0.0, wall_s = 0.0, cpu_s = 0.0;
  std::size_t triangles = 0;
  for (int i = 0; i < a.count; ++i) {
    const std::uint64_t seed = a.seed + static_cast<std::uint64_t>(i);
    auto t0 = std::chrono::steady_clock::now();
    const TriangleScene scene = bench::bench_room(seed);
    auto t1 = std::chrono::steady_clock::now();
    RenderOptions options = a.options;
    if (a.effects) {
      options.effects = random_camera_effects(seed);
      options.film = random_film_options(seed);
    }
    const double cpu0 = cpu_seconds();
    auto result = render_photoreal(*device, scene, options);
    auto t2 = std::chrono::steady_clock::now();
    cpu_s += cpu_seconds() - cpu0;
    if (!result) {
      std::fprintf(stderr, "%s\n", result.status().to_string().c_str());
      return 1;
    }
    scene_s += std::chrono::duration<double>(t1 - t0).count();
    wall_s += std::chrono::duration<double>(t2 - t1).count();
    const RenderTimings& t = result->timings;
    total.bvh_s += t.bvh_s;
    total.textures_s += t.textures_s;
    total.render_s += t.render_s;
    total.effects_s += t.effects_s;
    if (i == 0) {
      for (const TriangleMesh& m : scene.meshes) triangles += m.indices.size() / 3;
      if (!a.out.empty()) {
        const panonav::Status s = write_outputs(a.out, *result, a.zoom);
        if (!s.is_ok()) {
          std::fprintf(stderr, "%s\n", s.to_string().c_str());
          return 1;
        }
      }
    }
  }
  const double n = a.count;
  const double rate = n / wall_s;
  const RenderOptions& o = a.options;
  std::printf(
      "photoreal bench: %d panoramas %d x %d, %zu triangles, %d threads, spp %d, "
      "light samples %d, bounces %d on %d samples, filter radius %d, effects %s\n",
      a.count, o.width, o.height, triangles, o.threads, o.samples_per_pixel, o.light_samples,
      o.bounces, std::min(o.bounce_samples, o.samples_per_pixel), o.indirect_filter_radius,
      a.effects ? "random" : "neutral");
  std::printf("  %.2f panoramas/s (%.1f ms each); target >= 10 panoramas/s on 2 cores: %s\n", rate,
              1e3 * wall_s / n, rate >= 10.0 ? "met" : "not met");
  std::printf("  CPU %.1f ms per panorama over %d threads: %.2f panoramas/s on %d idle cores\n",
              1e3 * cpu_s / n, o.threads, o.threads * n / cpu_s, o.threads);
  if (rate < 0.8 * o.threads * n / cpu_s) {
    std::printf(
        "  (the wall time is well above CPU time / threads: other work shares the cores)\n");
  }
  std::printf(
      "  per panorama: BVH build %.2f ms, textures %.2f ms, rendering %.2f ms, "
      "effects %.2f ms; building the room in code (not counted) %.2f ms\n",
      1e3 * total.bvh_s / n, 1e3 * total.textures_s / n, 1e3 * total.render_s / n,
      1e3 * total.effects_s / n, 1e3 * scene_s / n);
  return 0;
}
