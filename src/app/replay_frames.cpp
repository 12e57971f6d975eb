// SPDX-License-Identifier: Apache-2.0
#include "app/replay_frames.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

namespace panonav::app {
namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

bool is_image(const std::string& name) {
  std::string lower = name;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ends_with(lower, ".png") || ends_with(lower, ".jpg") || ends_with(lower, ".jpeg");
}

}  // namespace

Result<std::vector<ReplayFrame>> list_replay_frames(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return not_found(dir + ": no such folder of frames");
  std::vector<std::string> all, rgb;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file(ec)) continue;
    const std::string name = e.path().filename().string();
    if (!is_image(name)) continue;
    all.push_back(name);
    if (ends_with(name, "_rgb.png")) rgb.push_back(name);
  }
  if (ec) return io_error(dir + ": cannot list the folder: " + ec.message());
  // A scenegen folder also holds depth and label images, which are not frames.
  std::vector<std::string>& names = rgb.empty() ? all : rgb;
  std::sort(names.begin(), names.end());
  if (names.empty()) return not_found(dir + ": no .png, .jpg or .jpeg frames");
  std::vector<ReplayFrame> frames;
  for (const std::string& n : names) {
    ReplayFrame f;
    f.image = (fs::path(dir) / n).string();
    f.name = n;
    if (ends_with(n, "_rgb.png")) {
      const fs::path json = fs::path(dir) / (n.substr(0, n.size() - 8) + ".json");
      if (fs::exists(json, ec)) f.truth = json.string();
    }
    frames.push_back(std::move(f));
  }
  return frames;
}

}  // namespace panonav::app
