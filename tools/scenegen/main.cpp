// SPDX-License-Identifier: Apache-2.0
// panonav-scenegen: synthetic 360-degree indoor scenes with exact ground truth (docs/SCENEGEN.md).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "cli_args.hpp"
#include "photoreal_main.hpp"
#include "ray_caster.hpp"
#include "scene_generator.hpp"
#include "scene_writer.hpp"
#include "sector_truth.hpp"

namespace {

using namespace panonav::scenegen;

int bench(const CliArgs& a) {
  // At least a second of work so the rate is stable; generation and sectors are included because
  // a data set needs them too, file encoding is not (it depends on the disk and zlib).
  const int count = a.count > 1 ? a.count : 50;
  const SectorTruthOptions options;
  std::size_t checksum = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < count; ++i) {
    const Scene s = generate_scene(a.seed + static_cast<std::uint64_t>(i));
    const Panorama p = render(s, a.width, a.height);
    checksum += p.labels[p.labels.size() / 2] + exact_sectors(s, options).size();
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "scenegen bench: %d panoramas %dx%d in %.3f s on one thread: %.1f panoramas/s "
      "(target 20/s) [checksum %zu]\n",
      count, a.width, a.height, secs, count / secs, checksum);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  auto parsed = parse_cli_args(args);
  if (!parsed) {
    std::fprintf(stderr, "panonav-scenegen: %s\n%s", parsed.status().message().c_str(), kUsage);
    return 2;
  }
  const CliArgs& a = *parsed;
  if (a.help) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (a.bench) return a.photoreal ? photoreal_bench(a) : bench(a);
  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  if (ec || !std::filesystem::is_directory(a.out)) {
    std::fprintf(stderr, "panonav-scenegen: cannot create folder %s: %s\n", a.out.c_str(),
                 ec ? ec.message().c_str() : "not a folder");
    return 1;
  }
  if (a.photoreal) return photoreal_write(a);
  const SectorTruthOptions options;
  for (int i = 0; i < a.count; ++i) {
    const panonav::Status st =
        make_scene(a.out, i, a.seed + static_cast<std::uint64_t>(i), a.width, a.height, options);
    if (!st) {
      std::fprintf(stderr, "panonav-scenegen: %s\n", st.to_string().c_str());
      return 1;
    }
  }
  std::printf("wrote %d scenes to %s\n", a.count, a.out.c_str());
  return 0;
}
