// SPDX-License-Identifier: Apache-2.0
// The self-mask image a configuration names (`self_mask_image`, docs/SECTORS.md "The robot's
// own body"), loaded at the size of the maps FreeSpace sees: `panonav mask` writes one at the
// size it was asked for, and one camera's mask must serve a model of any input size.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "nav/free_space_options.hpp"
#include "panonav/status.hpp"

namespace panonav::app {

// A grey PNG or JPEG, value >= 128 = body (0 / 255 as `panonav mask` writes; the threshold
// survives JPEG's ringing). Another size of the same aspect ratio (within 1 %) is resampled
// nearest-neighbour at pixel centres; another aspect ratio is a mask for another camera or
// crop, and an error naming both sizes. So is a colour image (most likely a frame with the
// body painted, which `panonav mask --painted` turns into a mask).
Result<std::vector<std::uint8_t>> load_self_mask(const std::string& path, int width, int height);

// What load_self_mask checks that does not depend on the maps' size (the file reads, and is
// grey), for `panonav run --check`, which loads no model.
Status check_self_mask_file(const std::string& path);

// When options.self_mask_image is set and no mask is attached yet: loads it into *storage and
// points options.self_mask at it (storage must outlive FreeSpace::create, which copies it).
// Errors name the file.
Status attach_self_mask(nav::FreeSpaceOptions& options, int width, int height,
                        std::vector<std::uint8_t>* storage);

}  // namespace panonav::app
