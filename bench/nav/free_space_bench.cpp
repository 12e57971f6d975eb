// SPDX-License-Identifier: Apache-2.0
// FreeSpace::compute() time per frame on one thread (Google Benchmark), against the 1 ms
// budget for 512x256 (issues 4 and 17). The scene is the ray-cast room of the unit tests with a
// box in it, so every pixel takes a realistic path (floor, wall, ceiling, obstacle); the "full"
// case adds what issue 17 brought: depth 30 % too long (the scale fit and the flat-gap walk
// both work), a body mask at the nadir and mislabelled floor rows. After the runs a summary
// prints each case's median and best and whether 512x256 met the target.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "nav/free_space.hpp"
#include "nav/room_scene.hpp"

namespace {

using Clock = std::chrono::steady_clock;
namespace pt = panonav::testing;

struct Case {
  const char* name;
  bool offset;
  bool full;
};

constexpr Case kCases[] = {
    {"centred", false, false},
    {"offset (sector per point)", true, false},
    {"full: scaled depth, mask, noisy labels", false, true},
};

std::map<std::string, std::vector<double>>& timings() {
  static std::map<std::string, std::vector<double>> t;
  return t;
}

void bm_compute(benchmark::State& state) {
  const Case& c = kCases[state.range(0)];
  const int w = static_cast<int>(state.range(1));
  const int h = w / 2;
  pt::Room room;
  room.front = 3.0;
  room.left = 1.5;
  room.boxes.push_back({{1.0, -0.2, 0.0}, {1.4, 0.2, 0.5}});
  panonav::nav::FreeSpaceOptions o;
  if (c.offset) {
    o.offset_x_m = 0.15f;
    o.offset_y_m = -0.05f;
  }
  if (c.full) {
    pt::Box body{{-0.2, -0.2, 0.0}, {0.2, 0.2, 0.25}, pt::kChair};
    body.body = true;
    room.boxes.push_back(body);
  }
  pt::Pose pose;
  pose.x = o.offset_x_m;
  pose.y = o.offset_y_m;
  pt::Maps m = pt::render(room, pose, w, h);
  if (c.full) {
    m = m.scaled(1.3f);
    for (int u = 0; u < w; ++u) {
      for (int v = h - h / 4; v < h - h / 4 + 4; ++v) {
        m.labels[static_cast<std::size_t>(v) * w + u] = pt::kWall;
      }
    }
    o.self_mask = m.body_view();
  }
  auto fs = panonav::nav::FreeSpace::create(o, w, h);
  if (!fs) {
    state.SkipWithError(fs.status().to_string().c_str());
    return;
  }
  panonav::SectorScan scan;
  std::vector<double>& ms =
      timings()[std::string(c.name) + " " + std::to_string(w) + "x" + std::to_string(h)];
  ms.clear();
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const panonav::Status s = fs->compute(m.depth_view(), m.label_view(), scan);
    const auto t1 = Clock::now();
    if (!s.is_ok()) {
      state.SkipWithError(s.to_string().c_str());
      return;
    }
    benchmark::DoNotOptimize(scan);
    state.PauseTiming();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    state.ResumeTiming();
  }
  state.counters["depth_scale"] = fs->diagnostics().depth_scale;
}

void args(benchmark::internal::Benchmark* b) {
  for (int c = 0; c < 3; ++c) b->Args({c, 512});
  b->Args({0, 256});
  b->Args({0, 1024});
  b->Args({2, 1024});
  b->Unit(benchmark::kMillisecond)->MinTime(0.5);
}
BENCHMARK(bm_compute)->Apply(args);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::printf("\nper frame, one thread (target <= 1 ms at 512x256):\n");
  for (auto& [name, ms] : timings()) {
    if (ms.empty()) continue;
    std::sort(ms.begin(), ms.end());
    const double median = ms[ms.size() / 2];
    const bool target = name.find("512x256") != std::string::npos;
    std::printf("  %-50s median %7.3f ms  best %7.3f ms  %s\n", name.c_str(), median, ms.front(),
                !target         ? ""
                : median <= 1.0 ? "(<= 1 ms: met)"
                                : "(<= 1 ms: MISSED)");
  }
  return 0;
}
