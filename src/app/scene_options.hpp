// SPDX-License-Identifier: Apache-2.0
// The free-space options for one scenegen scene. `eval` and `replay --truth` both compare the
// model's sectors with the scene's exact ones, which is only fair when both are computed with the
// same camera mount and sector options; one function keeps the two commands from drifting apart.
#pragma once

#include "eval/scene_meta.hpp"
#include "nav/free_space_options.hpp"

namespace panonav::app {

// `base` with the scene's camera (mount height, pitch, roll) and the options its exact sectors
// were computed with (sector count, obstacle band, range) put in; every other option is kept.
nav::FreeSpaceOptions scene_free_space_options(nav::FreeSpaceOptions base,
                                               const eval::SceneMeta& scene);

}  // namespace panonav::app
