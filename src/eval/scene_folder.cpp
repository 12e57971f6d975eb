// SPDX-License-Identifier: Apache-2.0
#include "eval/scene_folder.hpp"

#include <algorithm>
#include <filesystem>
#include <system_error>

namespace panonav::eval {
namespace {

namespace fs = std::filesystem;

constexpr int kStemDigits = 6;

// "NNNNNN.json" exactly: other files (a README, a training list) may share the folder.
bool is_scene_json(const std::string& name) {
  if (name.size() != kStemDigits + 5 || name.compare(kStemDigits, 5, ".json") != 0) return false;
  return std::all_of(name.begin(), name.begin() + kStemDigits,
                     [](char c) { return c >= '0' && c <= '9'; });
}

}  // namespace

Result<std::vector<SceneFiles>> list_scenes(const std::string& dir, std::size_t limit) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return not_found(dir + ": no such folder");
  std::vector<std::string> stems;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (is_scene_json(name)) stems.push_back(name.substr(0, kStemDigits));
  }
  if (ec) return io_error(dir + ": cannot list: " + ec.message());
  if (stems.empty()) {
    return not_found(dir +
                     ": no scenes (NNNNNN.json with its images); render some with "
                     "panonav-scenegen --out " +
                     dir);
  }
  std::sort(stems.begin(), stems.end());
  std::vector<SceneFiles> scenes;
  scenes.reserve(stems.size());
  for (const std::string& stem : stems) {
    const std::string base = (fs::path(dir) / stem).string();
    SceneFiles f{base + ".json", base + "_rgb.png", base + "_depth.png", base + "_labels.png"};
    for (const std::string* p : {&f.rgb, &f.depth, &f.labels}) {
      if (!fs::is_regular_file(*p, ec)) return not_found(*p + ": no such file");
    }
    scenes.push_back(std::move(f));
  }
  if (limit > 0 && scenes.size() > limit) scenes.resize(limit);
  return scenes;
}

}  // namespace panonav::eval
