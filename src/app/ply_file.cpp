// SPDX-License-Identifier: Apache-2.0
#include "app/ply_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "base/file_io.hpp"
#include "vision/colormap.hpp"

namespace panonav::app {
namespace {

constexpr std::size_t kVertexBytes = 3 * 4 + 3 + 1;

// Byte by byte from the value's bits, so the file is little-endian on any host.
void put_f32(std::uint8_t* p, float f) {
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(bits >> (8 * i));
}

std::uint8_t to_byte(float x) {
  if (!(x > 0.0f)) return 0;  // NaN too
  return static_cast<std::uint8_t>(std::lround(std::min(x, 1.0f) * 255.0f));
}

}  // namespace

Result<CloudColors> parse_cloud_colors(const std::string& name) {
  if (name == "rgb") return CloudColors::kRgb;
  if (name == "semantic") return CloudColors::kSemantic;
  return invalid_argument("--cloud-colors must be rgb or semantic, not '" + name + "'");
}

Result<CloudFile> encode_cloud(const CloudFrame& frame, CloudColors colors,
                               std::span<const std::string> comments) {
  const vision::DepthView& depth = frame.depth;
  const vision::LabelView& labels = frame.labels;
  if (labels.data == nullptr || labels.width != depth.width || labels.height != depth.height) {
    return invalid_argument("point cloud: the label map is not the depth map's size");
  }
  if (colors == CloudColors::kRgb && frame.rgb == nullptr) {
    return invalid_argument("point cloud: rgb colours without the network input");
  }
  std::vector<nav::CloudPoint> points;
  PANONAV_RETURN_IF_ERROR(nav::depth_to_points(frame.mount, depth, frame.depth_scale,
                                               /*max_range_m=*/0.0f, &points));

  std::string header = "ply\nformat binary_little_endian 1.0\n";
  for (const std::string& c : comments) {
    if (c.find_first_of("\r\n") != std::string::npos) {
      return invalid_argument("point cloud: a comment with a line break");
    }
    header += "comment " + c + "\n";
  }
  header += "element vertex " + std::to_string(points.size()) +
            "\nproperty float x\nproperty float y\nproperty float z\n"
            "property uchar red\nproperty uchar green\nproperty uchar blue\n"
            "property uchar label\nend_header\n";

  CloudFile file;
  file.points = points.size();
  file.bytes.resize(header.size() + points.size() * kVertexBytes);
  std::memcpy(file.bytes.data(), header.data(), header.size());
  std::uint8_t* p = file.bytes.data() + header.size();
  const auto width = static_cast<std::uint32_t>(depth.width);
  for (const nav::CloudPoint& q : points) {
    const std::uint32_t u = q.pixel % width, v = q.pixel / width;
    const std::uint8_t label = labels.row(static_cast<int>(v))[u];
    put_f32(p, q.x);
    put_f32(p + 4, q.y);
    put_f32(p + 8, q.z);
    if (colors == CloudColors::kSemantic) {
      const vision::Rgb8 c = vision::label_color(label);
      p[12] = c.r;
      p[13] = c.g;
      p[14] = c.b;
    } else {
      const float* px = frame.rgb + static_cast<std::size_t>(q.pixel) * 3;
      for (int k = 0; k < 3; ++k) p[12 + k] = to_byte(px[k]);
    }
    p[15] = label;
    p += kVertexBytes;
  }
  return file;
}

Result<std::size_t> write_cloud(const std::string& path, const CloudFrame& frame,
                                CloudColors colors, std::span<const std::string> inputs) {
  // The scale and the mount in the header: a reader can check the geometry or undo the scale.
  char mount[256];
  std::snprintf(
      mount, sizeof mount,
      "panonav depth_scale %.9g mount_height_m %.9g roll_rad %.9g pitch_rad %.9g "
      "yaw_rad %.9g offset_x_m %.9g offset_y_m %.9g",
      static_cast<double>(frame.depth_scale), static_cast<double>(frame.mount.mount_height_m),
      static_cast<double>(frame.mount.roll_rad), static_cast<double>(frame.mount.pitch_rad),
      static_cast<double>(frame.mount.yaw_rad), static_cast<double>(frame.mount.offset_x_m),
      static_cast<double>(frame.mount.offset_y_m));
  const std::string comments[] = {
      "panonav point cloud: robot frame, REP 103 (x forward, y left, z up), metres",
      std::string("colors ") + (colors == CloudColors::kRgb ? "rgb" : "semantic"), mount};
  PANONAV_ASSIGN_OR_RETURN(CloudFile file, encode_cloud(frame, colors, comments));
  PANONAV_RETURN_IF_ERROR(write_output_file(path, file.bytes, inputs));
  return file.points;
}

}  // namespace panonav::app
