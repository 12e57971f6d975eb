// SPDX-License-Identifier: Apache-2.0
#include "vision/preprocessor.hpp"

#include <algorithm>
#include <string>
#include <utility>

namespace panonav::vision {
namespace {

// Everything one frame's row fetches need; lives on process()'s stack for one call.
struct FrameRows {
  const std::uint8_t* data = nullptr;
  std::size_t stride = 0;
  const std::uint8_t* chroma = nullptr;  // NV12: start of the UV plane
  int width = 0;
  const YuvCoefficients* coefficients = nullptr;
  const YuvPlanarKernels* kernels = nullptr;
  ImageView rgb;                        // a whole RGB frame (RGB24, decoded or converted)
  const FisheyeRemap* remap = nullptr;  // fisheye: rows of the panorama over `rgb`
};

const std::uint8_t* fetch_rgb(void* context, int y, std::uint8_t*) {
  return static_cast<const FrameRows*>(context)->rgb.row(y);
}

// Converted rows go to the resize as planes, which the SIMD converters write directly.
const std::uint8_t* fetch_yuyv(void* context, int y, std::uint8_t* scratch) {
  const auto* f = static_cast<const FrameRows*>(context);
  const auto w = static_cast<std::size_t>(f->width);
  f->kernels->yuyv(f->data + static_cast<std::size_t>(y) * f->stride, f->width, *f->coefficients,
                   scratch, scratch + w, scratch + 2 * w);
  return scratch;
}

const std::uint8_t* fetch_nv12(void* context, int y, std::uint8_t* scratch) {
  const auto* f = static_cast<const FrameRows*>(context);
  const auto w = static_cast<std::size_t>(f->width);
  f->kernels->nv12(f->data + static_cast<std::size_t>(y) * f->stride,
                   f->chroma + static_cast<std::size_t>(y / 2) * f->stride, f->width,
                   *f->coefficients, scratch, scratch + w, scratch + 2 * w);
  return scratch;
}

// The remap reads the sensor image anywhere, so YUV frames are first converted whole, each row
// as three planes (the SIMD converters' layout), which the remap reads directly.
void convert_whole(const FrameRows& f, PixelFormat format, int height, MutableImageView rgb) {
  const auto w = static_cast<std::size_t>(f.width);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* row = f.data + static_cast<std::size_t>(y) * f.stride;
    std::uint8_t* out = rgb.row(y);
    if (format == PixelFormat::kYuyv) {
      f.kernels->yuyv(row, f.width, *f.coefficients, out, out + w, out + 2 * w);
    } else {
      f.kernels->nv12(row, f.chroma + static_cast<std::size_t>(y / 2) * f.stride, f.width,
                      *f.coefficients, out, out + w, out + 2 * w);
    }
  }
}

const std::uint8_t* fetch_remap(void* context, int y, std::uint8_t* scratch) {
  const auto* f = static_cast<const FrameRows*>(context);
  f->remap->remap_row(f->rgb, y, scratch);
  return scratch;
}

const std::uint8_t* fetch_remap_planar(void* context, int y, std::uint8_t* scratch) {
  const auto* f = static_cast<const FrameRows*>(context);
  f->remap->remap_row_planar(f->rgb.data, f->rgb.row_stride, y, scratch);
  return scratch;
}

ResizeFilter axis_filter(PreprocessFilter f, int in, int out) {
  switch (f) {
    case PreprocessFilter::kArea:
      return ResizeFilter::kArea;
    case PreprocessFilter::kBilinear:
      return ResizeFilter::kBilinear;
    case PreprocessFilter::kBicubic:
      return ResizeFilter::kBicubic;
    case PreprocessFilter::kAuto:
      break;
  }
  return out < in ? ResizeFilter::kArea : ResizeFilter::kBilinear;
}

std::size_t min_stride(PixelFormat format, int width) {
  const auto w = static_cast<std::size_t>(width);
  switch (format) {
    case PixelFormat::kRgb24:
      return w * 3;
    case PixelFormat::kYuyv:
      return w * 2;
    case PixelFormat::kNv12:
      return w;
    case PixelFormat::kMjpeg:
      return 0;
  }
  return 0;
}

// Bytes up to the last pixel of the last row (of the chroma plane for NV12).
std::size_t min_bytes(PixelFormat format, int width, int height, std::size_t stride) {
  const auto h = static_cast<std::size_t>(height);
  const std::size_t row = min_stride(format, width);
  if (format == PixelFormat::kNv12) return stride * h + stride * ((h + 1) / 2 - 1) + row;
  return stride * (h - 1) + row;
}

std::string frame_name(const PreprocessOptions& o) {
  return std::string(pixel_format_name(o.format)) + " " + std::to_string(o.width) + "x" +
         std::to_string(o.height);
}

Status validate(const PreprocessOptions& o) {
  const std::string name = "preprocess " + frame_name(o);
  if (o.format != PixelFormat::kRgb24 && o.format != PixelFormat::kYuyv &&
      o.format != PixelFormat::kNv12 && o.format != PixelFormat::kMjpeg) {
    return invalid_argument("preprocess: unknown pixel format " +
                            std::to_string(static_cast<int>(o.format)));
  }
  if (o.width <= 0 || o.height <= 0 || o.width > (1 << 15) || o.height > (1 << 15)) {
    return invalid_argument(name + ": frame size must be in [1, 32768]");
  }
  if (o.isa && !kernels::isa_usable(*o.isa)) {
    return unsupported(name + ": this CPU or build cannot run ISA " + kernels::isa_name(*o.isa));
  }
  if ((o.format == PixelFormat::kYuyv || o.format == PixelFormat::kNv12) && o.width % 2 != 0) {
    return invalid_argument(name + ": width must be even (chroma is shared by pixel pairs)");
  }
  const std::size_t least = min_stride(o.format, o.width);
  if (o.format != PixelFormat::kMjpeg && o.row_stride != 0 && o.row_stride < least) {
    return invalid_argument(name + ": row stride " + std::to_string(o.row_stride) +
                            " is below the minimum " + std::to_string(least));
  }
  if (o.yuv_range != YuvRange::kLimited && o.yuv_range != YuvRange::kFull) {
    return invalid_argument(name + ": unknown YUV range");
  }
  if (o.target_width <= 0 || o.target_height <= 0 || o.target_width > (1 << 15) ||
      o.target_height > (1 << 15)) {
    return invalid_argument(name + ": target size " + std::to_string(o.target_width) + "x" +
                            std::to_string(o.target_height) + " must be in [1, 32768]");
  }
  if (o.fisheye) {
    if (o.fisheye->image_width != o.width || o.fisheye->image_height != o.height) {
      return invalid_argument(name + ": the fisheye calibration is for " +
                              std::to_string(o.fisheye->image_width) + "x" +
                              std::to_string(o.fisheye->image_height) + " images");
    }
    if (o.mjpeg_dct_downscale) {
      return invalid_argument(name +
                              ": mjpeg_dct_downscale cannot be combined with a fisheye "
                              "calibration (it is in full-size pixels)");
    }
    if (o.equirect_width < 0 || o.equirect_width == 1 || o.equirect_width > (1 << 15)) {
      return invalid_argument(name + ": equirect_width " + std::to_string(o.equirect_width) +
                              " must be 0 (automatic) or in [2, 32768]");
    }
  }
  return Status::ok();
}

// The largest libjpeg scale denominator whose output still covers the target.
int dct_scale_denom(const PreprocessOptions& o) {
  if (o.format != PixelFormat::kMjpeg || !o.mjpeg_dct_downscale) return 1;
  int best = 1;
  for (int d : {2, 4, 8}) {
    if ((o.width + d - 1) / d >= o.target_width && (o.height + d - 1) / d >= o.target_height) {
      best = d;
    }
  }
  return best;
}

}  // namespace

Result<Preprocessor> Preprocessor::create(const PreprocessOptions& options) {
  PANONAV_RETURN_IF_ERROR(validate(options));
  Preprocessor p;
  p.options_ = options;
  const PreprocessOptions& o = p.options_;
  p.stride_ = o.row_stride != 0 ? o.row_stride : min_stride(o.format, o.width);
  if (o.format != PixelFormat::kMjpeg) {
    p.min_frame_bytes_ = min_bytes(o.format, o.width, o.height, p.stride_);
  }
  p.coefficients_ = yuv_coefficients(o.yuv_range);
  p.kernels_ =
      o.isa ? yuv_planar_kernels(p.coefficients_, *o.isa) : yuv_planar_kernels(p.coefficients_);

  const MjpegDecoderOptions jpeg_options{o.width, o.height, o.allow_progressive_jpeg,
                                         dct_scale_denom(o)};
  // The image the resize starts from: the frame, the panorama, or the scaled JPEG decode.
  int resize_w = o.width;
  int resize_h = o.height;
  int rgb_w = o.width;
  int rgb_h = o.height;
  if (o.format == PixelFormat::kMjpeg) {
    rgb_w = resize_w = MjpegDecoder::output_width(jpeg_options);
    rgb_h = resize_h = MjpegDecoder::output_height(jpeg_options);
  }
  if (o.fisheye) {
    const int ew = o.equirect_width != 0 ? o.equirect_width : std::min(o.width, 2 * o.target_width);
    PANONAV_ASSIGN_OR_RETURN(FisheyeRemap remap, FisheyeRemap::create(*o.fisheye, ew, ew / 2));
    p.remap_ = std::move(remap);
    resize_w = ew;
    resize_h = ew / 2;
  }
  // A whole RGB frame is needed when rows cannot be converted one at a time in order: the
  // JPEG decoder writes its own rows, and the remap reads the sensor image anywhere.
  const bool whole_rgb =
      o.format == PixelFormat::kMjpeg || (o.fisheye && o.format != PixelFormat::kRgb24);
  p.rgb_width_ = rgb_w;
  p.rgb_height_ = rgb_h;
  if (whole_rgb) {
    p.rgb_stride_ = align_up(static_cast<std::size_t>(rgb_w) * kRgbChannels);
    p.rgb_ = AlignedBuffer(p.rgb_stride_ * static_cast<std::size_t>(rgb_h));
    if (p.rgb_.failed()) {
      return resource_exhausted("preprocess " + frame_name(o) + ": out of memory for the frame");
    }
  }
  if (o.format == PixelFormat::kMjpeg) {
    PANONAV_ASSIGN_OR_RETURN(MjpegDecoder jpeg, MjpegDecoder::create(jpeg_options));
    p.jpeg_ = std::move(jpeg);
  }
  RowResizeSpec spec;
  spec.src_width = resize_w;
  spec.src_height = resize_h;
  spec.dst_width = o.target_width;
  spec.dst_height = o.target_height;
  spec.filter_x = axis_filter(o.filter, resize_w, o.target_width);
  spec.filter_y = axis_filter(o.filter, resize_h, o.target_height);
  spec.planar = !o.fisheye && (o.format == PixelFormat::kYuyv || o.format == PixelFormat::kNv12);
  spec.isa = o.isa;
  PANONAV_ASSIGN_OR_RETURN(RowResizer resizer, RowResizer::create(spec));
  p.resizer_ = std::move(resizer);
  return p;
}

std::size_t Preprocessor::allocated_bytes() const {
  std::size_t bytes = rgb_.size() + resizer_.allocated_bytes();
  if (jpeg_) {
    const int denom = dct_scale_denom(options_);
    bytes += MjpegDecoder::arena_bytes(
        {options_.width, options_.height, options_.allow_progressive_jpeg, denom});
  }
  if (remap_) bytes += remap_->allocated_bytes();
  return bytes;
}

Status Preprocessor::process(const std::uint8_t* data, std::size_t bytes,
                             MutableFloatImageView out) {
  const PreprocessOptions& o = options_;
  if (out.data == nullptr || out.width != o.target_width || out.height != o.target_height ||
      out.row_stride < static_cast<std::size_t>(o.target_width) * kRgbChannels) {
    return invalid_argument("preprocess: output view must be " + std::to_string(o.target_width) +
                            "x" + std::to_string(o.target_height) +
                            " with a row stride of at least " +
                            std::to_string(o.target_width * kRgbChannels) + " floats");
  }
  if (data == nullptr) return invalid_argument("preprocess " + frame_name(o) + ": no frame data");
  if (o.format != PixelFormat::kMjpeg && bytes < min_frame_bytes_) {
    return data_loss("preprocess " + frame_name(o) + ": frame has " + std::to_string(bytes) +
                     " bytes, needs " + std::to_string(min_frame_bytes_) + " (stride " +
                     std::to_string(stride_) + ")");
  }
  FrameRows f;
  f.data = data;
  f.stride = stride_;
  f.width = o.width;
  f.coefficients = &coefficients_;
  f.kernels = &kernels_;
  f.remap = remap_ ? &*remap_ : nullptr;
  MutableImageView whole{reinterpret_cast<std::uint8_t*>(rgb_.data()), rgb_width_, rgb_height_,
                         rgb_stride_};
  FetchRgbRow fetch = fetch_rgb;
  switch (o.format) {
    case PixelFormat::kRgb24:
      f.rgb = {data, o.width, o.height, stride_};
      break;
    case PixelFormat::kYuyv:
      fetch = fetch_yuyv;
      break;
    case PixelFormat::kNv12:
      f.chroma = data + stride_ * static_cast<std::size_t>(o.height);
      fetch = fetch_nv12;
      break;
    case PixelFormat::kMjpeg:
      PANONAV_RETURN_IF_ERROR(jpeg_->decode(data, bytes, whole));
      f.rgb = whole;
      break;
  }
  if (remap_) {
    fetch = fetch_remap;
    if (o.format == PixelFormat::kYuyv || o.format == PixelFormat::kNv12) {
      convert_whole(f, o.format, o.height, whole);
      f.rgb = whole;
      fetch = fetch_remap_planar;
    }
  }
  resizer_.run(fetch, &f, out);
  return Status::ok();
}

}  // namespace panonav::vision
