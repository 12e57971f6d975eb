// SPDX-License-Identifier: Apache-2.0
#include "vision/colormap.hpp"

#include <array>
#include <cmath>
#include <string>

namespace panonav::vision {
namespace {

constexpr std::array<Rgb8, kFredsnetClassCount> kFredsnet = {{
    {0, 0, 0},        // <UNK>
    {100, 0, 0},      // beam
    {0, 0, 100},      // board
    {255, 0, 0},      // bookcase
    {123, 123, 255},  // ceiling
    {255, 123, 123},  // chair
    {200, 200, 200},  // clutter
    {0, 100, 0},      // column
    {100, 220, 100},  // door
    {123, 255, 123},  // floor
    {0, 0, 255},      // sofa
    {0, 255, 0},      // table
    {50, 30, 100},    // wall
    {200, 200, 220},  // window
}};

// HSV with hue in 1/1536 turns (256 steps per sextant), saturation and value in 0..255, integer
// only so that the table is a compile-time constant and the same on every target.
constexpr Rgb8 hsv(int hue, int sat, int val) {
  const int sector = hue / 256;
  const int f = hue % 256;
  const auto p = static_cast<std::uint8_t>(val * (255 - sat) / 255);
  const auto q = static_cast<std::uint8_t>(val * (255 * 255 - sat * f) / (255 * 255));
  const auto t = static_cast<std::uint8_t>(val * (255 * 255 - sat * (255 - f)) / (255 * 255));
  const auto v = static_cast<std::uint8_t>(val);
  switch (sector) {
    case 0:
      return {v, t, p};
    case 1:
      return {q, v, p};
    case 2:
      return {p, v, t};
    case 3:
      return {p, q, v};
    case 4:
      return {t, p, v};
    default:
      return {v, p, q};
  }
}

// Labels past the palette: the hue advances by 1085/1536 of a turn per label and three
// saturation/brightness tiers are taken in turn. Step and offset were picked by search
// so that the first 18 extra colours (models with up to 32 classes) lie at least 90 apart (sum
// of channel differences) from each other and from the authors' palette, and all 256 differ.
constexpr Rgb8 generated_color(int k) {
  constexpr int kHueStep = 1085;
  constexpr int kHueOffset = 192;
  constexpr int kTiers[3][2] = {{230, 255}, {255, 170}, {150, 215}};  // {saturation, value}
  const int tier = k % 3;
  return hsv((k * kHueStep + kHueOffset) % 1536, kTiers[tier][0], kTiers[tier][1]);
}

constexpr std::array<Rgb8, 256> make_label_table() {
  std::array<Rgb8, 256> table{};
  for (int i = 0; i < kFredsnetClassCount; ++i) table[i] = kFredsnet[i];
  for (int i = kFredsnetClassCount; i < 256; ++i) {
    table[i] = generated_color(i - kFredsnetClassCount);
  }
  return table;
}

constexpr std::array<Rgb8, 256> kLabelTable = make_label_table();

constexpr std::array<Rgb8, kDepthPaletteSize> kDepth = {{
#include "vision/depth_palette.inc"
}};

constexpr Rgb8 kInvalid = {0, 0, 0};

Status check_sizes(const char* what, int w, int h, const void* in_data, MutableImageView out) {
  if (w != out.width || h != out.height) {
    return invalid_argument(std::string(what) + ": input is " + std::to_string(w) + "x" +
                            std::to_string(h) + ", output " + std::to_string(out.width) + "x" +
                            std::to_string(out.height));
  }
  if (w > 0 && h > 0 && (in_data == nullptr || out.data == nullptr)) {
    return invalid_argument(std::string(what) + ": a view has no data");
  }
  return Status::ok();
}

void put(std::uint8_t* p, Rgb8 c) {
  p[0] = c.r;
  p[1] = c.g;
  p[2] = c.b;
}

}  // namespace

std::span<const Rgb8, kFredsnetClassCount> fredsnet_palette() {
  return kFredsnet;
}

Rgb8 label_color(std::uint8_t label) {
  return kLabelTable[label];
}

Status colorize_labels(LabelView labels, MutableImageView out) {
  PANONAV_RETURN_IF_ERROR(
      check_sizes("colorize_labels", labels.width, labels.height, labels.data, out));
  for (int y = 0; y < labels.height; ++y) {
    const std::uint8_t* in = labels.row(y);
    std::uint8_t* o = out.row(y);
    for (int x = 0; x < labels.width; ++x, o += kRgbChannels) put(o, kLabelTable[in[x]]);
  }
  return Status::ok();
}

std::span<const Rgb8, kDepthPaletteSize> depth_palette() {
  return kDepth;
}

Rgb8 depth_color(float depth_m, float max_m) {
  // Written so that NaN fails the test too.
  if (!(depth_m > 0.0f) || std::isinf(depth_m) || !(max_m > 0.0f) || std::isinf(max_m)) {
    return kInvalid;
  }
  const float t = depth_m / max_m;
  if (t >= 1.0f) return kDepth[kDepthPaletteSize - 1];
  const auto i = static_cast<int>(t * static_cast<float>(kDepthPaletteSize - 1) + 0.5f);
  return kDepth[i];
}

Status colorize_depth(DepthView depth, float max_m, MutableImageView out) {
  if (!(max_m > 0.0f) || std::isinf(max_m)) {
    return invalid_argument("colorize_depth: max_m " + std::to_string(max_m) +
                            " is not a positive finite range");
  }
  PANONAV_RETURN_IF_ERROR(
      check_sizes("colorize_depth", depth.width, depth.height, depth.data, out));
  for (int y = 0; y < depth.height; ++y) {
    const float* in = depth.row(y);
    std::uint8_t* o = out.row(y);
    for (int x = 0; x < depth.width; ++x, o += kRgbChannels) put(o, depth_color(in[x], max_m));
  }
  return Status::ok();
}

}  // namespace panonav::vision
