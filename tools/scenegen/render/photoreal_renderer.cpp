// SPDX-License-Identifier: Apache-2.0
#include "render/photoreal_renderer.hpp"

#include <atomic>
#include <chrono>
#include <cstddef>
#include <string>
#include <thread>
#include <vector>

#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#endif

#include "render/camera_effects.hpp"
#include "render/film.hpp"
#include "render/indirect_filter.hpp"
#include "render/material_lookup.hpp"
#include "render/path_tracer.hpp"
#include "render/sampling.hpp"

namespace panonav::scenegen {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

Status check_options(const RenderOptions& o) {
  if (o.width <= 0 || o.height <= 0 || o.width > 16384 || o.height > 8192) {
    return invalid_argument("panorama size " + std::to_string(o.width) + " x " +
                            std::to_string(o.height) + " is not within 1-16384 x 1-8192");
  }
  if (o.samples_per_pixel < 1 || o.samples_per_pixel > 4096 || o.light_samples < 1 ||
      o.light_samples > 256) {
    return invalid_argument("samples per pixel (" + std::to_string(o.samples_per_pixel) +
                            ") and light samples (" + std::to_string(o.light_samples) +
                            ") must be 1-4096 and 1-256");
  }
  if (o.bounces < 0 || o.bounces > 16) {
    return invalid_argument("bounces " + std::to_string(o.bounces) + " is not within 0-16");
  }
  if (o.bounce_samples < 1 || o.indirect_filter_radius < 0 || o.indirect_filter_radius > 64) {
    return invalid_argument("bounce samples (" + std::to_string(o.bounce_samples) +
                            ") must be at least 1 and the filter radius (" +
                            std::to_string(o.indirect_filter_radius) + ") within 0-64");
  }
  if (o.threads < 1 || o.threads > 256) {
    return invalid_argument("threads " + std::to_string(o.threads) + " is not within 1-256");
  }
  return Status::ok();
}

// Denormals slow Embree's traversal and the shading down for no visible difference; the
// caller's floating-point mode is restored on the way out.
class FlushDenormals {
 public:
#if defined(__SSE__) || defined(__x86_64__)
  FlushDenormals() : saved_(_mm_getcsr()) {
    _mm_setcsr(saved_ | 0x8040u);
  }  // FTZ | DAZ
  ~FlushDenormals() {
    _mm_setcsr(saved_);
  }

 private:
  unsigned saved_;
#endif
};

// Rows handed out one at a time from a shared counter: rows differ in cost (the floor and the
// ceiling are cheap, furniture is not), so a fixed split would leave a thread idle.
void render_rows(const PathTracer& tracer, PhotorealPanorama& out, ColourParts& parts,
                 int threads) {
  const auto w = static_cast<std::size_t>(out.width);
  std::atomic<int> next{0};
  const auto work = [&] {
    const FlushDenormals flush;
    for (int v = next.fetch_add(1); v < out.height; v = next.fetch_add(1)) {
      const std::size_t i = static_cast<std::size_t>(v) * w;
      tracer.render_row(
          v, {&out.depth[i], &out.labels[i], &out.robot_mask[i], &parts.direct[3 * i],
              &parts.modulation[3 * i], &parts.incoming[3 * i], &parts.incoming_weight[i],
              &parts.position[3 * i], &parts.normal[3 * i]});
    }
  };
  std::vector<std::thread> helpers;
  for (int t = 1; t < threads; ++t) helpers.emplace_back(work);
  work();
  for (std::thread& t : helpers) t.join();
}

}  // namespace

Result<PhotorealPanorama> render_photoreal(const TriangleScene& scene,
                                           const RenderOptions& options) {
  PANONAV_RETURN_IF_ERROR(check_options(options));
  PANONAV_ASSIGN_OR_RETURN(EmbreeDevice device, EmbreeDevice::create());
  return render_photoreal(device, scene, options);
}

Result<PhotorealPanorama> render_photoreal(const EmbreeDevice& device, const TriangleScene& scene,
                                           const RenderOptions& options) {
  PANONAV_RETURN_IF_ERROR(check_options(options));
  PhotorealPanorama out;
  Clock::time_point start = Clock::now();
  PANONAV_ASSIGN_OR_RETURN(EmbreeScene embree,
                           EmbreeScene::build(device, scene, options.bvh_quality));
  out.timings.bvh_s = seconds_since(start);

  start = Clock::now();
  const MaterialLookup lookup(scene, options.box_repeats_per_metre);
  out.timings.textures_s = seconds_since(start);

  start = Clock::now();
  out.width = options.width;
  out.height = options.height;
  const std::size_t n = static_cast<std::size_t>(options.width) * options.height;
  out.depth.resize(n);
  out.labels.resize(n);
  out.robot_mask.resize(n);
  ColourParts parts;
  parts.width = options.width;
  parts.height = options.height;
  for (std::vector<float>* plane :
       {&parts.direct, &parts.modulation, &parts.incoming, &parts.position, &parts.normal}) {
    plane->resize(3 * n);
  }
  parts.incoming_weight.resize(n);
  parts.camera = {static_cast<float>(scene.camera.position[0]),
                  static_cast<float>(scene.camera.position[1]),
                  static_cast<float>(scene.camera.position[2])};
  const PathTracer tracer(scene, embree, lookup, options);
  render_rows(tracer, out, parts, options.threads);
  PANONAV_RETURN_IF_ERROR(device.check("tracing rays"));
  compose_colour(parts, options.indirect_filter_radius, options.threads, out.hdr);
  out.timings.render_s = seconds_since(start);

  start = Clock::now();
  std::vector<float> linear = out.hdr;
  expose(linear, exposure_factor(out.hdr, options.film),
         white_balance_gains(options.film.white_balance_kelvin));
  apply_linear_effects(options.effects, linear, out.width, out.height,
                       hash_key(scene.seed, 0xEFFEC7), options.threads);
  encode_srgb(linear, options.film, out.rgb);
  PANONAV_RETURN_IF_ERROR(apply_encoded_effects(options.effects, out.rgb, out.width, out.height));
  out.timings.effects_s = seconds_since(start);
  return out;
}

}  // namespace panonav::scenegen
