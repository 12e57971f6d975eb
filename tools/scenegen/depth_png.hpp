// SPDX-License-Identifier: Apache-2.0
// Depth as a 16-bit grey PNG in the Stanford2D3DS encoding: 1/512 m per unit, 65535 = invalid.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "panonav/status.hpp"

namespace panonav::scenegen {

inline constexpr std::uint16_t kInvalidDepth = 65535;
inline constexpr double kDepthUnitsPerMetre = 512.0;

// Nearest unit; non-finite, non-positive or too far (>= 65535 units) depths are invalid.
std::uint16_t encode_depth(float metres);

// Creates or replaces `path`; leaves no partial file on failure.
Status write_depth_png16(const std::string& path, const std::vector<float>& depth, int width,
                         int height);

}  // namespace panonav::scenegen
