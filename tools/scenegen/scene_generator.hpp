// SPDX-License-Identifier: Apache-2.0
// Random scenes, fixed by the seed alone.
#pragma once

#include <cstdint>

#include "scene.hpp"

namespace panonav::scenegen {

Scene generate_scene(std::uint64_t seed);

}  // namespace panonav::scenegen
