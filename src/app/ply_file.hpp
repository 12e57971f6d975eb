// SPDX-License-Identifier: Apache-2.0
// A frame as a coloured point cloud file (docs/USER_GUIDE.md, "Seeing the room in 3-D"): PLY,
// binary little-endian, one vertex per usable depth pixel with float x, y, z (metres, robot
// frame), uchar red, green, blue and uchar label (the class id, whatever the colours are), so
// that any PLY viewer opens it. Written atomically through base/file_io.hpp.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "nav/free_space_options.hpp"
#include "nav/point_cloud.hpp"
#include "panonav/status.hpp"
#include "vision/image.hpp"

namespace panonav::app {

enum class CloudColors : std::uint8_t {
  kRgb,       // the network input's pixel (the panorama as the engine saw it)
  kSemantic,  // the class's colour (vision/colormap.hpp, as in semantic.png)
};

// "rgb" or "semantic"; InvalidArgument naming the value otherwise.
Result<CloudColors> parse_cloud_colors(const std::string& name);

// What a frame's cloud is made of; every map is width x height of the depth.
struct CloudFrame {
  vision::DepthView depth;
  vision::LabelView labels;
  const float* rgb = nullptr;  // H x W x 3 floats in [0, 1], tightly packed: the network input
  nav::FreeSpaceOptions mount;
  float depth_scale = 1.0f;  // FreeSpace::diagnostics().depth_scale of this frame
};

// The PLY file's bytes: the header (with `comments`, one line each, no newlines in them) and
// the vertices, little-endian whatever the host.
struct CloudFile {
  std::vector<std::uint8_t> bytes;
  std::size_t points = 0;
};
Result<CloudFile> encode_cloud(const CloudFrame& frame, CloudColors colors,
                               std::span<const std::string> comments);

// encode_cloud, written to `path` (never through a symlink nor onto one of `inputs`). Returns
// the number of points.
Result<std::size_t> write_cloud(const std::string& path, const CloudFrame& frame,
                                CloudColors colors, std::span<const std::string> inputs);

}  // namespace panonav::app
