// SPDX-License-Identifier: Apache-2.0
// A JPEG encode and decode in memory (libjpeg): the blocking and ringing of a camera's stream.
#pragma once

#include <cstdint>
#include <vector>

#include "panonav/status.hpp"

namespace panonav::scenegen {

// `rgb` (H x W x 3) replaced by its JPEG at `quality` (1-100, 4:2:0 chroma as cameras write),
// decoded again. Internal with libjpeg's message when it fails; InvalidArgument for a size
// that does not match `rgb`.
Status jpeg_round_trip(std::vector<std::uint8_t>& rgb, int width, int height, int quality);

}  // namespace panonav::scenegen
