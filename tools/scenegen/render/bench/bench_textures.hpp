// SPDX-License-Identifier: Apache-2.0
// Textures drawn in code for the benchmark's room, so that it needs no files: each tiles
// seamlessly (its noise repeats with the image) and is sRGB like a photo texture.
#pragma once

#include <cstdint>

#include "triangle_scene.hpp"

namespace panonav::scenegen::bench {

TextureImage plank_texture(int size, std::uint64_t seed);    // floor boards, 4 across
TextureImage plaster_texture(int size, std::uint64_t seed);  // a faintly mottled wall
TextureImage fabric_texture(int size, std::uint64_t seed);   // a woven upholstery
TextureImage grain_texture(int size, std::uint64_t seed);    // furniture wood
TextureImage rug_texture(int size, std::uint64_t seed);      // a patterned rug with a border
TextureImage picture_texture(int size, std::uint64_t seed);  // a framed abstract painting

}  // namespace panonav::scenegen::bench
