// SPDX-License-Identifier: Apache-2.0
#include "photoreal_main.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "assets/asset_library.hpp"
#include "mesh_sector_truth.hpp"
#include "photoreal_writer.hpp"

namespace panonav::scenegen {
namespace {

struct Setup {
  EmbreeDevice device;
  AssetLibrary lib;
};

Result<Setup> open_setup(const CliArgs& a) {
  PANONAV_ASSIGN_OR_RETURN(EmbreeDevice device, EmbreeDevice::create());
  // Texture detail finer than the panorama's own pixels is filtered away anyway: at the
  // training size a floor texture of 256 px is as good as one of 512, and cheaper to decode.
  AssetOptions ao;
  ao.surface_texture_side = a.width <= 256 ? 256 : 512;
  PANONAV_ASSIGN_OR_RETURN(AssetLibrary lib, AssetLibrary::open(default_asset_paths(), ao));
  return Setup{std::move(device), std::move(lib)};
}

// One render thread per scene and a scene per worker: the room, its BVH and its sectors are
// single-threaded work that overlaps this way, and a scene's bits do not depend on the threads
// that draw it (render/photoreal_renderer.hpp).
PhotorealOptions options_of(const CliArgs& a) {
  PhotorealOptions o;
  o.width = a.width;
  o.height = a.height;
  o.threads = 1;
  return o;
}

// Calls job(i) for i in [0, count) on `workers` threads; the first error stops the rest.
Status run_scenes(int count, int workers, const std::function<Status(int)>& job) {
  std::atomic<int> next{0};
  std::mutex m;
  Status first = Status::ok();
  std::atomic<bool> failed{false};
  const auto work = [&] {
    for (int i = next++; i < count && !failed; i = next++) {
      Status st = job(i);
      if (!st) {
        const std::lock_guard<std::mutex> lock(m);
        if (!failed.exchange(true)) first = std::move(st);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  return first;
}

}  // namespace

int photoreal_write(const CliArgs& a) {
  auto setup = open_setup(a);
  if (!setup) {
    std::fprintf(stderr, "panonav-scenegen: %s\n", setup.status().to_string().c_str());
    return 1;
  }
  const PhotorealOptions o = options_of(a);
  const Status st = run_scenes(a.count, a.threads, [&](int i) -> Status {
    const std::uint64_t seed = a.seed + static_cast<std::uint64_t>(i);
    Status s = write_photoreal_scene(setup->device, setup->lib, a.out, i, seed, o);
    if (!s) {
      return Status(s.code(), "scene " + std::to_string(i) + " (seed " + std::to_string(seed) +
                                  "): " + s.message());
    }
    return s;
  });
  if (!st) {
    std::fprintf(stderr, "panonav-scenegen: %s\n", st.to_string().c_str());
    return 1;
  }
  std::printf("wrote %d photoreal scenes to %s\n", a.count, a.out.c_str());
  return 0;
}

int photoreal_bench(const CliArgs& a) {
  // Everything a data set needs but the file encoding: the room, its furniture (loaded models
  // are cached, as in a long run), the render with all effects, the exact sectors.
  auto setup = open_setup(a);
  if (!setup) {
    std::fprintf(stderr, "panonav-scenegen: %s\n", setup.status().to_string().c_str());
    return 1;
  }
  const PhotorealOptions o = options_of(a);
  const int count = a.count > 1 ? a.count : 40;
  double gen_s = 0.0, bvh_s = 0.0, render_s = 0.0, effects_s = 0.0, sectors_s = 0.0;
  std::size_t checksum = 0;
  std::mutex m;
  const auto t0 = std::chrono::steady_clock::now();
  const Status st = run_scenes(count, a.threads, [&](int i) -> Status {
    const auto g0 = std::chrono::steady_clock::now();
    PANONAV_ASSIGN_OR_RETURN(FurnishedScene fs,
                             furnished_scene(setup->lib, a.seed + static_cast<std::uint64_t>(i)));
    const auto g1 = std::chrono::steady_clock::now();
    PANONAV_ASSIGN_OR_RETURN(
        PhotorealPanorama pano,
        render_photoreal(setup->device, fs.scene, photoreal_render_options(fs.scene.seed, o)));
    const auto s0 = std::chrono::steady_clock::now();
    const std::size_t sum =
        exact_mesh_sectors(fs.scene, o.sectors).size() + pano.labels[pano.labels.size() / 2];
    const auto s1 = std::chrono::steady_clock::now();
    const std::lock_guard<std::mutex> lock(m);
    checksum += sum;
    gen_s += std::chrono::duration<double>(g1 - g0).count();
    sectors_s += std::chrono::duration<double>(s1 - s0).count();
    bvh_s += pano.timings.bvh_s + pano.timings.textures_s;
    render_s += pano.timings.render_s;
    effects_s += pano.timings.effects_s;
    return Status::ok();
  });
  if (!st) {
    std::fprintf(stderr, "panonav-scenegen: %s\n", st.to_string().c_str());
    return 1;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double rate = count / secs;
  std::printf(
      "scenegen photoreal bench: %d panoramas %dx%d in %.2f s, %d scenes at a time: %.1f "
      "panoramas/s (target >= 10/s: %s)\n"
      "  per panorama, thread time: room and furniture %.1f ms, BVH and textures %.1f ms, rays "
      "%.1f ms, film and effects %.1f ms, sectors %.1f ms [checksum %zu]\n",
      count, a.width, a.height, secs, a.threads, rate, rate >= 10.0 ? "met" : "NOT met",
      1e3 * gen_s / count, 1e3 * bvh_s / count, 1e3 * render_s / count, 1e3 * effects_s / count,
      1e3 * sectors_s / count, checksum);
  return 0;
}

}  // namespace panonav::scenegen
