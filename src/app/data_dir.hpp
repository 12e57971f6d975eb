// SPDX-License-Identifier: Apache-2.0
// The program's own data (the demo model, the sample frames, docs/USER_GUIDE.md "Installed
// files"): found first relative to the working directory, as in a source checkout, then in the
// installed tree beside the running program (bin/../share/panonav), so that an installed or
// packaged panonav runs `panonav replay` from any directory and the binary holds no build path.
#pragma once

#include <string>

namespace panonav::app {

// The installed data folder of the running program ("" where /proc/self/exe cannot be read).
std::string installed_data_dir();

// `relative` (e.g. "models/demo-lite-int8.safetensors") if it exists from the working
// directory, else the installed copy if that exists, else "".
std::string find_data_file(const std::string& relative);

}  // namespace panonav::app
