// SPDX-License-Identifier: Apache-2.0
// FreeSpace::compute() time per frame on one thread, against the 1 ms budget for 512x256
// (issue 4). The scene is the ray-cast room of the unit tests with a box in it, so every pixel
// takes the realistic path (floor, wall, ceiling, obstacle). Prints median and best of the runs.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "nav/free_space.hpp"
#include "nav/room_scene.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double run(const char* name, const panonav::nav::FreeSpaceOptions& o, int w, int h, int frames) {
  panonav::testing::Room room;
  room.front = 3.0;
  room.left = 1.5;
  room.boxes.push_back({{1.0, -0.2, 0.0}, {1.4, 0.2, 0.5}});
  panonav::testing::Pose pose;
  pose.x = o.offset_x_m;
  pose.y = o.offset_y_m;
  const panonav::testing::Maps m = panonav::testing::render(room, pose, w, h);
  auto fs = panonav::nav::FreeSpace::create(o, w, h);
  if (!fs) {
    std::fprintf(stderr, "%s\n", fs.status().to_string().c_str());
    return -1;
  }
  panonav::SectorScan scan;
  std::vector<double> ms;
  for (int i = 0; i < frames + 5; ++i) {
    const auto t0 = Clock::now();
    const panonav::Status s = fs->compute(m.depth_view(), m.label_view(), scan);
    const auto t1 = Clock::now();
    if (!s.is_ok()) {
      std::fprintf(stderr, "%s\n", s.to_string().c_str());
      return -1;
    }
    if (i >= 5) ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  const double median = ms[ms.size() / 2];
  std::printf("%-28s %5dx%-5d %3d sectors  median %7.3f ms  best %7.3f ms  %s\n", name, w, h,
              o.sectors, median, ms.front(),
              (w == 512 && h == 256)
                  ? (median <= 1.0 ? "(<= 1 ms target: met)" : "(<= 1 ms target: MISSED)")
                  : "");
  return median;
}

}  // namespace

int main() {
  panonav::nav::FreeSpaceOptions centred;
  panonav::nav::FreeSpaceOptions offset;
  offset.offset_x_m = 0.15f;
  offset.offset_y_m = -0.05f;
  run("camera over robot centre", centred, 512, 256, 200);
  run("camera offset (sector/point)", offset, 512, 256, 200);
  run("camera over robot centre", centred, 256, 128, 200);
  run("camera over robot centre", centred, 1024, 512, 50);
  return 0;
}
