// SPDX-License-Identifier: Apache-2.0
// The build without yaml-cpp: the daemon's configuration cannot be read.
#include "app/daemon_config.hpp"

namespace panonav::app {

bool daemon_config_available() {
  return false;
}

Result<DaemonConfig> parse_daemon_config(std::string_view, const std::string& name) {
  return unsupported(name +
                     ": this build has no YAML support (install libyaml-cpp-dev and "
                     "configure again)");
}

Result<DaemonConfig> read_daemon_config(const std::string& path) {
  return parse_daemon_config({}, path);
}

}  // namespace panonav::app
