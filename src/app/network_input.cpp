// SPDX-License-Identifier: Apache-2.0
#include "app/network_input.hpp"

namespace panonav::app {

Result<vision::ResizeFilter> parse_resize_filter(const std::string& name) {
  if (name == "bicubic") return vision::ResizeFilter::kBicubic;
  if (name == "bilinear") return vision::ResizeFilter::kBilinear;
  if (name == "area") return vision::ResizeFilter::kArea;
  return invalid_argument("--resize must be bicubic, bilinear or area, got '" + name + "'");
}

Status image_to_network_input(const vision::RgbImage& image, int width, int height,
                              vision::ResizeFilter filter, std::vector<float>& input) {
  input.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  if (image.width() == width && image.height() == height) {
    const std::uint8_t* src = image.data();
    for (std::size_t k = 0; k < input.size(); ++k) input[k] = static_cast<float>(src[k]) / 255.0f;
    return Status::ok();
  }
  vision::ResizeSpec spec;
  spec.src_width = image.width();
  spec.src_height = image.height();
  spec.dst_width = width;
  spec.dst_height = height;
  spec.filter = filter;
  PANONAV_ASSIGN_OR_RETURN(vision::ResizePlan plan, vision::ResizePlan::create(spec));
  const vision::MutableFloatImageView dst{input.data(), width, height,
                                          static_cast<std::size_t>(width) * 3};
  return plan.run(image.view(), dst);
}

}  // namespace panonav::app
