// SPDX-License-Identifier: Apache-2.0
#include "replay/image_folder_camera.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <system_error>

#include "codecs/image_file.hpp"
#include "replay/timestamps_file.hpp"

namespace panonav::replay {
namespace {

bool is_image_name(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg";
}

// scenegen folders keep each frame's ground truth beside it (NNNNNN_depth.png,
// NNNNNN_labels.png); only NNNNNN_rgb.png is a camera frame there.
bool is_scene_frame_name(const std::string& name) {
  constexpr const char* kSuffix = "_rgb.png";
  const std::size_t n = std::char_traits<char>::length(kSuffix);
  return name.size() > n && name.compare(name.size() - n, n, kSuffix) == 0;
}

std::string size_text(int w, int h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

}  // namespace

ImageFolderCamera::ImageFolderCamera(ImageFolderOptions options)
    : options_(std::move(options)), pacer_(options_.replay.pacing) {}

Result<std::unique_ptr<ImageFolderCamera>> ImageFolderCamera::open(ImageFolderOptions options) {
  const std::string folder = options.folder;  // a copy: options move into the camera
  if (!codecs::image_io_available()) {
    return unsupported(folder + ": this build has no PNG/JPEG support (PANONAV_WITH_IMAGE_IO)");
  }
  if (!(options.fps > 0.0) || options.fps > 1e6) {
    return invalid_argument(folder + ": frame rate " + std::to_string(options.fps) +
                            " must be in (0, 1e6]");
  }
  std::error_code ec;
  std::filesystem::directory_iterator it(folder, ec);
  if (ec) {
    if (ec == std::errc::no_such_file_or_directory) return not_found(folder + ": no such folder");
    return io_error(folder + ": cannot list: " + ec.message());
  }
  std::unique_ptr<ImageFolderCamera> cam(new ImageFolderCamera(std::move(options)));
  for (const auto& entry : it) {
    if (entry.is_regular_file(ec) && is_image_name(entry.path())) {
      cam->files_.push_back(entry.path().string());
    }
  }
  if (cam->files_.empty()) return not_found(folder + ": no .png, .jpg or .jpeg files");
  if (std::any_of(cam->files_.begin(), cam->files_.end(), [](const std::string& f) {
        return is_scene_frame_name(std::filesystem::path(f).filename().string());
      })) {
    std::erase_if(cam->files_, [](const std::string& f) {
      return !is_scene_frame_name(std::filesystem::path(f).filename().string());
    });
  }
  // Byte order of the names, so that frame_000010 follows frame_000009 (zero-padded numbers).
  std::sort(cam->files_.begin(), cam->files_.end());
  const std::size_t n = cam->files_.size();
  if (!cam->options_.timestamps.empty()) {
    PANONAV_ASSIGN_OR_RETURN(cam->timestamps_, read_timestamps_file(cam->options_.timestamps));
    if (cam->timestamps_.size() != n) {
      return invalid_argument(cam->options_.timestamps + " has " +
                              std::to_string(cam->timestamps_.size()) + " timestamps but " +
                              folder + " has " + std::to_string(n) + " frames");
    }
  } else {
    const double period = 1e9 / cam->options_.fps;
    for (std::size_t i = 0; i < n; ++i) {
      cam->timestamps_.push_back(std::llround(static_cast<double>(i) * period));
    }
  }
  const std::int64_t span = cam->timestamps_.back() - cam->timestamps_.front();
  cam->pass_ns_ = n > 1 ? span + span / static_cast<std::int64_t>(n - 1)
                        : std::llround(1e9 / cam->options_.fps);
  // The stream's format is that of the first frame that decodes; frames before it that do not
  // are reported (and skipped) by next(), like any other bad frame.
  Result<vision::RgbImage> decoded = codecs::read_image_file(cam->files_.front());
  for (std::size_t i = 1; !decoded.is_ok() && i < n; ++i) {
    Result<vision::RgbImage> other = codecs::read_image_file(cam->files_[i]);
    if (other.is_ok()) {
      decoded = std::move(other);
      cam->first_good_ = i;
    }
  }
  if (!decoded.is_ok()) {
    return Status(decoded.status().code(),
                  folder + ": none of its " + std::to_string(n) +
                      " frames can be read; the first: " + decoded.status().message());
  }
  const vision::RgbImage& first = *decoded;
  cam->format_.format = PixelFormat::kRgb24;
  cam->format_.width = first.width();
  cam->format_.height = first.height();
  cam->format_.row_stride = first.row_stride();
  cam->format_.max_frame_bytes = first.row_stride() * static_cast<std::size_t>(first.height());
  return cam;
}

Status ImageFolderCamera::start() {
  if (started_) return failed_precondition(options_.folder + ": start() while already started");
  started_ = true;
  held_ = false;
  index_ = 0;
  pass_ = 0;
  pacer_.restart();
  return Status::ok();
}

void ImageFolderCamera::stop() {
  started_ = false;
  held_ = false;
  image_ = vision::RgbImage();
}

Status ImageFolderCamera::next(Frame* frame, std::chrono::milliseconds timeout) {
  if (!started_) return failed_precondition(options_.folder + ": next() before start()");
  if (held_) {
    return failed_precondition(options_.folder + ": next() while holding a frame; release it");
  }
  if (index_ == files_.size()) {
    if (!options_.replay.loop) {
      return {kCameraEndOfStream, options_.folder + ": end of replay after " +
                                      std::to_string(files_.size()) + " frames"};
    }
    index_ = 0;
    ++pass_;
  }
  const std::int64_t t = timestamps_[index_] + static_cast<std::int64_t>(pass_) * pass_ns_;
  if (!pacer_.wait(t, timeout)) {
    ++stats_.timeouts;
    return {kCameraTimeout, options_.folder + ": frame " + std::to_string(index_) +
                                " is not due within " + std::to_string(timeout.count()) + " ms"};
  }
  const std::string& path = files_[index_];
  auto decoded = codecs::read_image_file(path);
  // A frame that cannot be used is skipped: the error names it once, and the next call goes on
  // with the frame after it, so one bad file never stalls the stream.
  if (!decoded) {
    ++stats_.errors;
    ++index_;
    return Status(decoded.status().code(), decoded.status().message() + " (frame skipped)");
  }
  if (decoded->width() != format_.width || decoded->height() != format_.height) {
    ++stats_.errors;
    ++index_;
    return data_loss(path + ": " + size_text(decoded->width(), decoded->height()) +
                     ", but the stream's frames (from " + files_[first_good_] + ") are " +
                     size_text(format_.width, format_.height) + " (frame skipped)");
  }
  image_ = std::move(decoded).value();
  held_ = true;
  ++stats_.frames;
  frame->data = image_.data();
  frame->bytes_used = format_.max_frame_bytes;
  frame->format = PixelFormat::kRgb24;
  frame->width = format_.width;
  frame->height = format_.height;
  frame->row_stride = format_.row_stride;
  frame->timestamp_ns = t;
  frame->sequence = pass_ * files_.size() + index_;
  frame->slot = 0;
  ++index_;
  return Status::ok();
}

Status ImageFolderCamera::release(Frame* frame) {
  if (!held_ || frame == nullptr || frame->slot != 0) {
    return failed_precondition(options_.folder + ": release() of a frame that is not held");
  }
  held_ = false;
  *frame = Frame{};
  return Status::ok();
}

}  // namespace panonav::replay
