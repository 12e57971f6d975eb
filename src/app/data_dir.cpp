// SPDX-License-Identifier: Apache-2.0
#include "app/data_dir.hpp"

#include <filesystem>
#include <system_error>

namespace panonav::app {

std::string installed_data_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return "";
  return (exe.parent_path() / PANONAV_DATA_FROM_BIN).lexically_normal().string();
}

std::string find_data_file(const std::string& relative) {
  std::error_code ec;
  if (std::filesystem::exists(relative, ec)) return relative;
  const std::string dir = installed_data_dir();
  if (dir.empty()) return "";
  const std::string installed = dir + "/" + relative;
  return std::filesystem::exists(installed, ec) ? installed : "";
}

}  // namespace panonav::app
