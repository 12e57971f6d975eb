// SPDX-License-Identifier: Apache-2.0
// libpng's simplified API: no setjmp here, and it reads into our buffers directly. A 16-bit
// grey file without a gAMA chunk is taken as linear, so PNG_FORMAT_LINEAR_Y gives the stored
// values unchanged (the scenegen tests read their depth files back the same way).
#include <png.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "eval/scene_images.hpp"

namespace panonav::eval {
namespace {

enum class Want { kRgb, kGray8, kGray16 };

std::string size_text(png_uint_32 w, png_uint_32 h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

Status read_png(const std::string& path, Want want, int width, int height, void* buffer) {
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&img, path.c_str()) == 0) {
    const std::string why = img.message;
    png_image_free(&img);
    return data_loss(path + ": not a readable PNG: " + why);
  }
  const bool colour = (img.format & PNG_FORMAT_FLAG_COLOR) != 0;
  const bool alpha = (img.format & PNG_FORMAT_FLAG_ALPHA) != 0;
  const bool sixteen = (img.format & PNG_FORMAT_FLAG_LINEAR) != 0;
  std::string wrong;
  if (want == Want::kGray16 && (colour || alpha || !sixteen)) {
    wrong = "a depth image must be 16-bit grey (1/512 m per unit)";
  } else if (want == Want::kGray8 && (colour || alpha || sixteen)) {
    wrong =
        "a label image must be 8-bit grey class ids (a colour image is probably the "
        "semantic visualisation)";
  } else if (img.width != static_cast<png_uint_32>(width) ||
             img.height != static_cast<png_uint_32>(height)) {
    wrong = "is " + size_text(img.width, img.height) + ", expected " +
            size_text(static_cast<png_uint_32>(width), static_cast<png_uint_32>(height));
  }
  if (!wrong.empty()) {
    png_image_free(&img);
    return invalid_argument(path + ": " + wrong);
  }
  img.format = want == Want::kRgb     ? PNG_FORMAT_RGB
               : want == Want::kGray8 ? PNG_FORMAT_GRAY
                                      : PNG_FORMAT_LINEAR_Y;
  if (png_image_finish_read(&img, nullptr, buffer, 0, nullptr) == 0) {
    const std::string why = img.message;
    png_image_free(&img);
    return data_loss(path + ": corrupt or truncated PNG: " + why);
  }
  png_image_free(&img);
  return Status::ok();
}

}  // namespace

Status read_scene_images(const SceneFiles& files, SceneImages& out) {
  PANONAV_RETURN_IF_ERROR(read_png(files.rgb, Want::kRgb, out.width, out.height, out.rgb.data()));
  PANONAV_RETURN_IF_ERROR(
      read_png(files.depth, Want::kGray16, out.width, out.height, out.units.data()));
  PANONAV_RETURN_IF_ERROR(
      read_png(files.labels, Want::kGray8, out.width, out.height, out.labels.data()));
  for (std::size_t i = 0; i < out.units.size(); ++i) {
    const std::uint16_t u = out.units[i];
    out.depth[i] = u == kInvalidDepthUnits
                       ? std::numeric_limits<float>::quiet_NaN()
                       : static_cast<float>(static_cast<double>(u) / kDepthUnitsPerMetre);
  }
  return Status::ok();
}

}  // namespace panonav::eval
