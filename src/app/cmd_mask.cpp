// SPDX-License-Identifier: Apache-2.0
// `panonav mask --out MASK.png (--frames DIR|RECORDING | --painted IMAGE) [--size WxH] ...`: the
// self mask of docs/SECTORS.md ("The robot's own body"), an 8-bit grey PNG with 255 where a
// pixel sees the robot. From frames taken while the robot moves (nav::self_mask_from_frames on
// the frames as the daemon's preprocessor sizes them), or from an image in which the user
// painted the body in one flat colour. Load-time tool: it allocates freely.
#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <new>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "app/cli_args.hpp"
#include "app/commands.hpp"
#include "app/replay_frames.hpp"
#include "base/file_io.hpp"
#include "codecs/image_file.hpp"
#include "nav/self_mask.hpp"
#include "panonav/camera.hpp"
#include "replay/recording_camera.hpp"
#include "vision/image.hpp"
#include "vision/preprocessor.hpp"

namespace panonav::app {
namespace {

struct MaskSize {
  int width = 0;
  int height = 0;
  std::size_t pixels() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
};

constexpr int kMinSide = 8;
constexpr int kMaxSide = 16384;

bool parse_decimal(std::string_view text, int* out) {
  const char* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, *out);
  return !text.empty() && ec == std::errc() && p == end;
}

Result<MaskSize> parse_size(const std::string& text) {
  MaskSize s;
  const std::size_t x = text.find('x');
  const std::string_view all = text;
  if (x == std::string::npos || !parse_decimal(all.substr(0, x), &s.width) ||
      !parse_decimal(all.substr(x + 1), &s.height) || s.width < kMinSide || s.width > kMaxSide ||
      s.height < kMinSide || s.height > kMaxSide) {
    return invalid_argument("--size must be WxH with W and H in " + std::to_string(kMinSide) +
                            ".." + std::to_string(kMaxSide) + " (512x256, say), got '" + text +
                            "'");
  }
  if (s.pixels() > vision::RgbImage::kMaxPixels) {
    return invalid_argument("--size " + text + " has more than " +
                            std::to_string(vision::RgbImage::kMaxPixels) + " pixels");
  }
  return s;
}

using Rgb = std::array<std::uint8_t, 3>;

Result<Rgb> parse_color(const std::string& text) {
  std::string_view hex = text;
  if (!hex.empty() && hex.front() == '#') hex.remove_prefix(1);
  Rgb c{};
  bool ok = hex.size() == 6;
  for (std::size_t k = 0; ok && k < 3; ++k) {
    unsigned v = 0;
    const char* first = hex.data() + 2 * k;
    const auto [p, ec] = std::from_chars(first, first + 2, v, 16);
    ok = ec == std::errc() && p == first + 2;
    c[k] = static_cast<std::uint8_t>(v);
  }
  if (!ok)
    return invalid_argument("--color must be 6 hex digits RRGGBB (ff00ff), got '" + text + "'");
  return c;
}

// The per-channel lowest and highest value of every pixel over the frames so far. The mask
// depends on the frames only through that range (docs/SECTORS.md: every channel within
// `threshold` across all frames), so these two images stand for any number of frames: a long
// recording needs no more memory than two frames.
class Envelope {
 public:
  static Result<Envelope> create(MaskSize size) {
    Envelope e;
    try {
      e.lo_.assign(size.pixels() * 3, 255);
      e.hi_.assign(size.pixels() * 3, 0);
      e.scratch_.assign(size.pixels() * 3, 0.0f);
    } catch (const std::bad_alloc&) {
      return resource_exhausted("no memory for " + std::to_string(size.width) + "x" +
                                std::to_string(size.height) + " frames");
    }
    e.size_ = size;
    return e;
  }

  // One frame through `pre` (whose target is this envelope's size); `name` starts errors.
  Status add(vision::Preprocessor& pre, const std::uint8_t* data, std::size_t bytes,
             const std::string& name) {
    const vision::MutableFloatImageView view{scratch_.data(), size_.width, size_.height,
                                             static_cast<std::size_t>(size_.width) * 3};
    if (Status s = pre.process(data, bytes, view); !s) {
      return Status(s.code(), name + ": " + s.message());
    }
    for (std::size_t i = 0; i < scratch_.size(); ++i) {
      // Back to the 8-bit scale the threshold is in; exact for frames already at the size.
      const auto v =
          static_cast<std::uint8_t>(std::lround(std::clamp(scratch_[i], 0.0f, 1.0f) * 255.0f));
      lo_[i] = std::min(lo_[i], v);
      hi_[i] = std::max(hi_[i], v);
    }
    ++frames_;
    return Status::ok();
  }

  std::size_t frames() const { return frames_; }

  Result<std::vector<std::uint8_t>> mask(const nav::SelfMaskOptions& options) const {
    const std::size_t stride = static_cast<std::size_t>(size_.width) * 3;
    const vision::ImageView both[2] = {{lo_.data(), size_.width, size_.height, stride},
                                       {hi_.data(), size_.width, size_.height, stride}};
    return nav::self_mask_from_frames(std::span<const vision::ImageView>(both), options);
  }

 private:
  MaskSize size_;
  std::vector<std::uint8_t> lo_, hi_;
  std::vector<float> scratch_;
  std::size_t frames_ = 0;
};

struct Selection {
  std::size_t every = 1;
  std::size_t limit = std::numeric_limits<std::size_t>::max();
};

// The daemon's own path from a frame to the network's input (pipeline.cpp, cmd_replay.cpp), so
// that the mask lines up with the maps it is applied to, whatever the frame's size.
Result<vision::Preprocessor> preprocessor(PixelFormat format, int width, int height,
                                          std::size_t row_stride, MaskSize size) {
  vision::PreprocessOptions po;
  po.format = format;
  po.width = width;
  po.height = height;
  po.row_stride = row_stride;
  po.target_width = size.width;
  po.target_height = size.height;
  return vision::Preprocessor::create(po);
}

Status add_folder(const std::vector<ReplayFrame>& frames, const Selection& sel, MaskSize size,
                  Envelope& env) {
  std::optional<vision::Preprocessor> pre;
  for (std::size_t i = 0; i < frames.size() && env.frames() < sel.limit; i += sel.every) {
    // An unreadable frame is an error, as in `calibrate`: a mask silently made from fewer
    // frames than the user chose could keep world pixels that happened not to change.
    PANONAV_ASSIGN_OR_RETURN(vision::RgbImage image, codecs::read_image_file(frames[i].image));
    if (!pre || pre->options().width != image.width() || pre->options().height != image.height()) {
      PANONAV_ASSIGN_OR_RETURN(vision::Preprocessor p,
                               preprocessor(PixelFormat::kRgb24, image.width(), image.height(),
                                            image.row_stride(), size));
      pre.emplace(std::move(p));
    }
    PANONAV_RETURN_IF_ERROR(env.add(*pre, image.data(),
                                    image.row_stride() * static_cast<std::size_t>(image.height()),
                                    frames[i].image));
  }
  return Status::ok();
}

Status add_recording(const std::string& path, const Selection& sel, MaskSize size, Envelope& env,
                     std::uint64_t* recorded) {
  // RecordingCamera opens with a blocking open(); this refuses a FIFO or a device first.
  PANONAV_RETURN_IF_ERROR(open_input(path, std::numeric_limits<std::uint64_t>::max()).status());
  replay::ReplayOptions ro;
  ro.pacing = replay::ReplayPacing::kFastest;
  auto opened = replay::RecordingCamera::open(path, ro);
  if (!opened) {
    // A single image given for a folder is the likely mistake; say what --frames takes.
    return Status(opened.status().code(),
                  opened.status().message() +
                      " (--frames takes a folder of PNG/JPEG frames or a `panonav record` "
                      "recording)");
  }
  std::unique_ptr<replay::RecordingCamera> camera = std::move(*opened);
  *recorded = camera->header().frame_count;
  const CameraFormat f = camera->format();
  PANONAV_ASSIGN_OR_RETURN(vision::Preprocessor pre,
                           preprocessor(f.format, f.width, f.height, f.row_stride, size));
  PANONAV_RETURN_IF_ERROR(camera->start());
  Status result;
  for (std::uint64_t index = 0; env.frames() < sel.limit; ++index) {
    Frame frame;
    const Status s = camera->next(&frame, std::chrono::milliseconds(1000));
    if (is_camera_end_of_stream(s)) break;
    // A damaged record is an error, as an unreadable image is for a folder.
    if (!s) {
      result = s;
      break;
    }
    if (index % sel.every == 0) {
      result =
          env.add(pre, frame.data, frame.bytes_used, path + ": frame " + std::to_string(index));
    }
    const Status released = camera->release(&frame);
    if (result.is_ok()) result = released;
    if (!result) break;
  }
  camera->stop();
  return result;
}

// Which source pixels an output pixel covers, and how much of each. Output column u covers
// source columns [u sw / dw, (u + 1) sw / dw); in units of 1/dw of a source pixel that is
// [u sw, (u + 1) sw), and source column x is [x dw, (x + 1) dw): integer overlaps, so whether
// more than half of an output pixel is paint is decided exactly, with no rounding at its edge.
struct Tap {
  int source;
  std::int64_t weight;
};

std::vector<std::vector<Tap>> coverage(int src, int dst) {
  std::vector<std::vector<Tap>> taps(static_cast<std::size_t>(dst));
  for (int u = 0; u < dst; ++u) {
    const std::int64_t lo = std::int64_t{u} * src, hi = lo + src;
    for (std::int64_t x = lo / dst; x * dst < hi; ++x) {
      const std::int64_t w = std::min(hi, (x + 1) * dst) - std::max(lo, x * dst);
      if (w > 0) taps[static_cast<std::size_t>(u)].push_back({static_cast<int>(x), w});
    }
  }
  return taps;
}

// Body where the colour is within `tolerance` in every channel, at the image's resolution;
// then each mask pixel is body where more than half of the image area it covers is (at half,
// world: a body pixel taken for world shows the robot to itself as an obstacle, which stops it,
// while world taken for body could hide one).
Result<std::vector<std::uint8_t>> painted_mask(const vision::RgbImage& image, Rgb color,
                                               int tolerance, MaskSize size,
                                               const std::string& name) {
  const int sw = image.width(), sh = image.height();
  std::vector<std::uint8_t> paint(static_cast<std::size_t>(sw) * static_cast<std::size_t>(sh));
  std::size_t painted = 0;
  for (int y = 0; y < sh; ++y) {
    const std::uint8_t* row = image.view().row(y);
    for (int x = 0; x < sw; ++x) {
      bool near = true;
      for (int c = 0; c < 3; ++c) near = near && std::abs(row[3 * x + c] - color[c]) <= tolerance;
      paint[static_cast<std::size_t>(y) * sw + x] = near ? 1 : 0;
      painted += near ? 1 : 0;
    }
  }
  if (painted == 0) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "%02x%02x%02x", color[0], color[1], color[2]);
    return invalid_argument(name + ": no pixel is within " + std::to_string(tolerance) + " of " +
                            hex + " (see --color and --tolerance)");
  }
  const auto cols = coverage(sw, size.width), rows = coverage(sh, size.height);
  // Painted area per source row and mask column, then per mask row.
  std::vector<std::int64_t> across(static_cast<std::size_t>(sh) * size.width, 0);
  for (int y = 0; y < sh; ++y) {
    for (int u = 0; u < size.width; ++u) {
      std::int64_t a = 0;
      for (const Tap& t : cols[static_cast<std::size_t>(u)]) {
        a += t.weight * paint[static_cast<std::size_t>(y) * sw + t.source];
      }
      across[static_cast<std::size_t>(y) * size.width + u] = a;
    }
  }
  const std::int64_t whole = std::int64_t{sw} * sh;  // one mask pixel's area in these units
  std::vector<std::uint8_t> mask(size.pixels(), 0);
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      std::int64_t a = 0;
      for (const Tap& t : rows[static_cast<std::size_t>(v)]) {
        a += t.weight * across[static_cast<std::size_t>(t.source) * size.width + u];
      }
      mask[static_cast<std::size_t>(v) * size.width + u] = 2 * a > whole ? 255 : 0;
    }
  }
  return mask;
}

// "MASK: WxH, body P% of pixels, elevation LO to HI deg, SOURCE", the elevations those of the
// lowest and highest body row's centres (docs/SECTORS.md, "Frames and angles").
void print_summary(const std::string& out, MaskSize size, const std::vector<std::uint8_t>& mask,
                   const std::string& source) {
  std::size_t body = 0;
  int top = size.height, bottom = -1;
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      if (mask[static_cast<std::size_t>(v) * size.width + u] == 0) continue;
      ++body;
      top = std::min(top, v);
      bottom = std::max(bottom, v);
    }
  }
  const auto elevation = [&](int v) { return 90.0 - 180.0 * (v + 0.5) / size.height; };
  if (body == 0) {
    std::printf("%s: %dx%d, no body pixels, %s\n", out.c_str(), size.width, size.height,
                source.c_str());
    return;
  }
  std::printf("%s: %dx%d, body %.2f%% of pixels, elevation %.1f to %.1f deg, %s\n", out.c_str(),
              size.width, size.height,
              100.0 * static_cast<double>(body) / static_cast<double>(size.pixels()),
              elevation(bottom), elevation(top), source.c_str());
}

constexpr std::string_view kFramesOnly[] = {"threshold", "open", "close", "every", "limit"};
constexpr std::string_view kPaintedOnly[] = {"color", "tolerance"};

// The options of the other mode are refused rather than ignored: a --tolerance that did
// nothing would look like a mask that does not depend on it.
Status check_mode(const Args& args) {
  const bool frames = args.has("frames"), painted = args.has("painted");
  if (frames == painted) {
    return invalid_argument(frames ? "give --frames or --painted, not both"
                                   : "give --frames DIR|RECORDING or --painted IMAGE");
  }
  const std::span<const std::string_view> other =
      frames ? std::span<const std::string_view>(kPaintedOnly) : kFramesOnly;
  for (std::string_view o : other) {
    if (args.has(o)) {
      return invalid_argument("--" + std::string(o) + " applies to " +
                              (frames ? "--painted" : "--frames") + " only");
    }
  }
  return Status::ok();
}

// A mask written among the frames would be read as a frame by the next run, where it changes
// every body pixel and so empties the mask.
Status check_not_among_frames(const std::string& out, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path parent = fs::path(out).parent_path();
  if (parent.empty()) parent = ".";
  if (fs::equivalent(parent, dir, ec)) {
    return invalid_argument(out + ": is in the --frames folder " + dir +
                            ", where a later run would read it as a frame");
  }
  return Status::ok();
}

// A mask, what the command read to make it (which the output must not be) and, for the
// summary, from what.
struct Made {
  std::vector<std::uint8_t> mask;
  std::vector<std::string> inputs;
  std::string source;
};

Result<Made> mask_from_frames(const Args& args, MaskSize size, const std::string& out) {
  nav::SelfMaskOptions options;
  PANONAV_ASSIGN_OR_RETURN(options.threshold, args.get_int("threshold"));
  PANONAV_ASSIGN_OR_RETURN(options.open_radius, args.get_int("open"));
  PANONAV_ASSIGN_OR_RETURN(options.close_radius, args.get_int("close"));
  Selection sel;
  PANONAV_ASSIGN_OR_RETURN(const int every, args.get_int("every"));
  PANONAV_ASSIGN_OR_RETURN(const int limit, args.get_int_or("limit", 0));
  sel.every = static_cast<std::size_t>(every);
  if (limit > 0) sel.limit = static_cast<std::size_t>(limit);

  const std::string path = args.get("frames");
  std::error_code ec;
  const bool folder = std::filesystem::is_directory(path, ec);
  if (!folder && !std::filesystem::exists(path, ec)) {
    return not_found(path + ": no such folder of frames or recording");
  }
  PANONAV_ASSIGN_OR_RETURN(Envelope env, Envelope::create(size));
  Made made;
  std::string available;
  if (folder) {
    PANONAV_ASSIGN_OR_RETURN(std::vector<ReplayFrame> frames, list_replay_frames(path));
    for (const ReplayFrame& f : frames) made.inputs.push_back(f.image);
    PANONAV_RETURN_IF_ERROR(check_output_path(out, made.inputs));
    PANONAV_RETURN_IF_ERROR(check_not_among_frames(out, path));
    PANONAV_RETURN_IF_ERROR(add_folder(frames, sel, size, env));
    available = std::to_string(frames.size()) + " in the folder";
  } else {
    made.inputs = {path};
    PANONAV_RETURN_IF_ERROR(check_output_path(out, made.inputs));
    std::uint64_t recorded = 0;
    PANONAV_RETURN_IF_ERROR(add_recording(path, sel, size, env, &recorded));
    available = std::to_string(recorded) + " recorded";
  }
  if (env.frames() < 2) {
    return invalid_argument(path + ": a mask needs at least 2 frames, got " +
                            std::to_string(env.frames()) + " (" + available +
                            (sel.every > 1 ? ", --every " + std::to_string(sel.every) : "") + ")");
  }
  made.source = std::to_string(env.frames()) + " frames of " + path;
  PANONAV_ASSIGN_OR_RETURN(made.mask, env.mask(options));
  return made;
}

Result<Made> mask_from_painting(const Args& args, MaskSize size, const std::string& out) {
  PANONAV_ASSIGN_OR_RETURN(const Rgb color, parse_color(args.get("color")));
  PANONAV_ASSIGN_OR_RETURN(const int tolerance, args.get_int("tolerance"));
  const std::string path = args.get("painted");
  Made made;
  made.inputs = {path};
  PANONAV_RETURN_IF_ERROR(check_output_path(out, made.inputs));
  PANONAV_ASSIGN_OR_RETURN(vision::RgbImage image, codecs::read_image_file(path));
  made.source = "painted " + path;
  PANONAV_ASSIGN_OR_RETURN(made.mask, painted_mask(image, color, tolerance, size, path));
  return made;
}

}  // namespace

int cmd_mask(const Args& args) {
  if (Status s = check_mode(args); !s) return usage_error(s, args.spec());
  auto size = parse_size(args.get("size"));
  if (!size) return fail(size.status());
  const std::string out = args.get("out");
  auto made = args.has("frames") ? mask_from_frames(args, *size, out)
                                 : mask_from_painting(args, *size, out);
  if (!made) return fail(made.status());
  const vision::GrayView view{made->mask.data(), size->width, size->height,
                              static_cast<std::size_t>(size->width)};
  if (Status s = codecs::write_png_gray(out, view, made->inputs); !s) return fail(s);
  print_summary(out, *size, made->mask, made->source);
  return 0;
}

}  // namespace panonav::app
