// SPDX-License-Identifier: Apache-2.0
// `panonav mask` as a user runs it, against masks known by construction: frames whose world is
// fresh noise every frame and whose body (a fixed region at the bottom) keeps its texture up to
// sensor noise, from a folder and from a raw recording, at the mask's size and resized; and
// images with a polygon painted on them. Every expectation is the region the test drew, never
// the command's own output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "codecs/image_file.hpp"
#include "common/run_command.hpp"
#include "panonav/camera.hpp"
#include "replay/recording_writer.hpp"
#include "vision/image.hpp"

namespace panonav {
namespace {

const std::string kBin = PANONAV_CLI_PATH;
using Outcome = testing::CommandOutcome;
using Region = std::function<bool(int u, int v)>;

Outcome run(const std::string& args) {
  return testing::run_command(kBin + " mask " + args);
}

std::string temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("panonav_cli_mask_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// xorshift64*: the same bytes on every machine.
class Noise {
 public:
  explicit Noise(std::uint64_t seed) : s_(seed * 2654435761u + 0x9E3779B97F4A7C15ull) {}
  std::uint8_t byte(int lo = 0, int hi = 255) {
    s_ ^= s_ >> 12;
    s_ ^= s_ << 25;
    s_ ^= s_ >> 27;
    const std::uint64_t r = (s_ * 2685821657736338717ull) >> 32;
    return static_cast<std::uint8_t>(lo +
                                     static_cast<int>(r % static_cast<std::uint64_t>(hi - lo + 1)));
  }

 private:
  std::uint64_t s_;
};

// Frame `k` of a robot driving about: the world is fresh noise; the body keeps one texture
// (the same in every frame) plus up to +-3 of sensor noise. A featureless ceiling (rows
// 0..5, one grey) is static too, but does not touch the bottom row. `odd_body` frames show a
// different body, which spoils the mask if they are used.
vision::RgbImage frame(int w, int h, const Region& body, int k, bool odd_body = false) {
  vision::RgbImage img = vision::RgbImage::create(w, h).value();
  Noise world(1000 + static_cast<std::uint64_t>(k)), texture(7), jitter(50 + k);
  for (int v = 0; v < h; ++v) {
    std::uint8_t* row = img.mutable_view().row(v);
    for (int u = 0; u < w; ++u) {
      for (int c = 0; c < 3; ++c) {
        const int t = texture.byte(20, 235);  // drawn for every pixel: the same in each frame
        const int j = jitter.byte(0, 6) - 3;
        const int n = world.byte();
        int value = n;
        if (body(u, v))
          value = odd_body ? (t + 100) % 256 : t + j;
        else if (v < h / 10)
          value = 128;
        row[3 * u + c] = static_cast<std::uint8_t>(value);
      }
    }
  }
  return img;
}

// The body of a 128 x 64 mask: the bottom 12 rows, and a 30-pixel-wide part rising to row 40.
bool body128(int u, int v) {
  return v >= 52 || (u >= 40 && u < 70 && v >= 40);
}

std::vector<std::uint8_t> region(int w, int h, const Region& body) {
  std::vector<std::uint8_t> m(static_cast<std::size_t>(w) * h);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) m[static_cast<std::size_t>(v) * w + u] = body(u, v) ? 255 : 0;
  }
  return m;
}

// The PNG's own header: 8-bit (byte 24) grey (colour type 0, byte 25) at w x h.
void expect_grey_png(const std::string& path, int w, int h) {
  std::ifstream in(path, std::ios::binary);
  const std::string head((std::istreambuf_iterator<char>(in)), {});
  ASSERT_GE(head.size(), 26u) << path;
  const auto be32 = [&](std::size_t at) {
    return (static_cast<std::uint32_t>(static_cast<std::uint8_t>(head[at])) << 24) |
           (static_cast<std::uint32_t>(static_cast<std::uint8_t>(head[at + 1])) << 16) |
           (static_cast<std::uint32_t>(static_cast<std::uint8_t>(head[at + 2])) << 8) |
           static_cast<std::uint32_t>(static_cast<std::uint8_t>(head[at + 3]));
  };
  EXPECT_EQ(head.substr(12, 4), "IHDR");
  EXPECT_EQ(be32(16), static_cast<std::uint32_t>(w));
  EXPECT_EQ(be32(20), static_cast<std::uint32_t>(h));
  EXPECT_EQ(head[24], 8);
  EXPECT_EQ(head[25], 0);
}

// The mask as 0/255 bytes, checked to be a w x h grey PNG of only those two values.
std::vector<std::uint8_t> read_mask(const std::string& path, int w, int h) {
  expect_grey_png(path, w, h);
  Result<vision::RgbImage> img = codecs::read_image_file(path);
  EXPECT_TRUE(img.is_ok()) << img.status().to_string();
  if (!img.is_ok() || img->width() != w || img->height() != h) return {};
  std::vector<std::uint8_t> m(static_cast<std::size_t>(w) * h);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::uint8_t g = img->view().row(v)[3 * u];
      EXPECT_TRUE(g == 0 || g == 255) << u << "," << v << ": " << int{g};
      m[static_cast<std::size_t>(v) * w + u] = g;
    }
  }
  return m;
}

std::size_t mismatches(const std::vector<std::uint8_t>& got,
                       const std::vector<std::uint8_t>& want) {
  if (got.size() != want.size()) return want.size() + 1;
  std::size_t n = 0;
  for (std::size_t i = 0; i < got.size(); ++i) n += got[i] != want[i];
  return n;
}

void write_folder(const std::string& dir, int w, int h, const Region& body, int frames) {
  for (int k = 0; k < frames; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "/%03d.png", k);
    ASSERT_TRUE(codecs::write_png_rgb(dir + name, frame(w, h, body, k).view()).is_ok());
  }
}

std::string percent(std::size_t part, std::size_t whole) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "body %.2f%% of pixels",
                100.0 * static_cast<double>(part) / static_cast<double>(whole));
  return buf;
}

TEST(CliMask, FramesAtTheMaskSizeGiveExactlyTheBody) {
  const std::string dir = temp_dir("exact"), frames = dir + "/frames", out = dir + "/mask.png";
  std::filesystem::create_directories(frames);
  write_folder(frames, 128, 64, body128, 8);
  const Outcome r = run("--frames " + frames + " --out " + out + " --size 128x64");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::vector<std::uint8_t> want = region(128, 64, body128);
  EXPECT_EQ(mismatches(read_mask(out, 128, 64), want), 0u);
  // 12 full rows and 30 x 12 above them; rows 40 and 63 are at -23.9 and -88.6 degrees.
  EXPECT_NE(r.out.find("128x64, " + percent(12 * 128 + 30 * 12, 128 * 64)), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("elevation -88.6 to -23.9 deg"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("8 frames"), std::string::npos) << r.out;
}

// The source pixels an output pixel of a resize can depend on, first and last: those its area
// covers, [u sw / dw, (u + 1) sw / dw) (the area filter, shrinking), and the two around its
// centre (bilinear, growing).
std::pair<int, int> support(int u, int src, int dst) {
  const double centre = (u + 0.5) * src / dst - 0.5;
  const int lo = std::min(u * src / dst, static_cast<int>(std::floor(centre)));
  const int hi =
      std::max(((u + 1) * src + dst - 1) / dst - 1, static_cast<int>(std::floor(centre)) + 1);
  return {std::max(lo, 0), std::min(hi, src - 1)};
}

// Wholly body there, a resized mask pixel must be body; wholly world, world; straddling the
// edge, either.
void expect_resized(const std::vector<std::uint8_t>& got, int sw, int sh, int dw, int dh,
                    const Region& body) {
  ASSERT_EQ(got.size(), static_cast<std::size_t>(dw) * dh);
  std::size_t inter = 0, uni = 0, wrong = 0;
  for (int v = 0; v < dh; ++v) {
    for (int u = 0; u < dw; ++u) {
      int in = 0, all = 0;
      const auto [y0, y1] = support(v, sh, dh);
      const auto [x0, x1] = support(u, sw, dw);
      for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
          in += body(x, y);
          ++all;
        }
      }
      const bool is = got[static_cast<std::size_t>(v) * dw + u] != 0;
      if ((in == all && !is) || (in == 0 && is)) ++wrong;
      inter += is && in == all;
      uni += is || in == all;
    }
  }
  EXPECT_EQ(wrong, 0u);
  EXPECT_GE(static_cast<double>(inter) / static_cast<double>(uni), 0.95);
}

TEST(CliMask, FramesOfAnotherSizeAreResizedToTheMask) {
  const std::string dir = temp_dir("resize"), frames = dir + "/frames";
  std::filesystem::create_directories(frames);
  // 200 x 100 frames (a ratio of 1.5625 to 128 x 64), the body's edges between source pixels
  // that fall inside mask pixels.
  const Region body = [](int u, int v) { return v >= 81 || (u >= 63 && u < 109 && v >= 63); };
  write_folder(frames, 200, 100, body, 8);
  const Outcome r = run("--frames " + frames + " --out " + dir + "/mask.png --size 128x64");
  ASSERT_EQ(r.code, 0) << r.out;
  expect_resized(read_mask(dir + "/mask.png", 128, 64), 200, 100, 128, 64, body);
  // The default size is the published model's input.
  const Outcome d = run("--frames " + frames + " --out " + dir + "/default.png");
  ASSERT_EQ(d.code, 0) << d.out;
  expect_resized(read_mask(dir + "/default.png", 512, 256), 200, 100, 512, 256, body);
  EXPECT_NE(d.out.find("512x256"), std::string::npos) << d.out;
}

// A raw recording as `panonav record` writes it; frames at odd positions and from index 8 on
// show another body, so the mask is right only if --every and --limit pick frames 0, 2, 4, 6.
TEST(CliMask, RecordingsHonourEveryAndLimit) {
  const std::string dir = temp_dir("recording"), rec = dir + "/run.pnrec";
  CameraFormat f;
  f.format = PixelFormat::kRgb24;
  f.width = 128;
  f.height = 64;
  f.row_stride = 128 * 3;
  f.max_frame_bytes = f.row_stride * 64;
  {
    auto writer = replay::RecordingWriter::create(rec, f);
    ASSERT_TRUE(writer.is_ok()) << writer.status().to_string();
    for (int k = 0; k < 10; ++k) {
      const vision::RgbImage img = frame(128, 64, body128, k, k % 2 == 1 || k >= 8);
      Frame fr;
      fr.data = img.data();
      fr.bytes_used = f.max_frame_bytes;
      fr.format = f.format;
      fr.width = f.width;
      fr.height = f.height;
      fr.row_stride = f.row_stride;
      fr.timestamp_ns = 1000000000 + k * 33333333LL;
      fr.sequence = static_cast<std::uint64_t>(k);
      ASSERT_TRUE((*writer)->write(fr).is_ok());
    }
    ASSERT_TRUE((*writer)->close().is_ok());
  }
  const std::string sized = " --size 128x64 --every 2";
  Outcome r = run("--frames " + rec + " --out " + dir + "/mask.png" + sized + " --limit 4");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(mismatches(read_mask(dir + "/mask.png", 128, 64), region(128, 64, body128)), 0u);
  EXPECT_NE(r.out.find("4 frames of " + rec), std::string::npos) << r.out;
  // Without --limit frame 8 joins, and no body stays the same.
  r = run("--frames " + rec + " --out " + dir + "/all.png" + sized);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("no body pixels, 5 frames"), std::string::npos) << r.out;
  EXPECT_EQ(mismatches(read_mask(dir + "/all.png", 128, 64),
                       region(128, 64, [](int, int) { return false; })),
            0u);
  // Fewer than two frames is an error that counts them.
  r = run("--frames " + rec + " --out " + dir + "/few.png --every 10");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("needs at least 2 frames, got 1 (10 recorded, --every 10)"),
            std::string::npos)
      << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/few.png"));
}

// A convex pentagon, inside where the pixel centre is on the inner side of every edge (the
// test's own rasterisation of the shape the user painted).
bool in_pentagon(double x, double y, double scale) {
  const double px[5] = {20, 150, 185, 120, 30}, py[5] = {95, 99, 60, 40, 55};
  int left = 0, right = 0;
  for (int i = 0; i < 5; ++i) {
    const int j = (i + 1) % 5;
    const double ex = (px[j] - px[i]) * scale, ey = (py[j] - py[i]) * scale;
    const double cross = ex * (y - py[i] * scale) - ey * (x - px[i] * scale);
    left += cross <= 0;
    right += cross >= 0;
  }
  return left == 5 || right == 5;
}

// A background no pixel of which is near the paint (green and red never below 60), with the
// paint, jittered by up to +-`jitter` per channel as a brush and compression leave it.
std::string write_painted(const std::string& path, int w, int h, const Region& painted,
                          const int paint[3], int jitter) {
  vision::RgbImage img = vision::RgbImage::create(w, h).value();
  Noise n(3);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      std::uint8_t* p = img.mutable_view().row(v) + 3 * u;
      for (int c = 0; c < 3; ++c) {
        const int value = painted(u, v) ? paint[c] + n.byte(0, 2 * jitter) - jitter
                                        : n.byte(c == 2 ? 0 : 60, 200);
        p[c] = static_cast<std::uint8_t>(std::clamp(value, 0, 255));
      }
    }
  }
  EXPECT_TRUE(codecs::write_png_rgb(path, img.view()).is_ok());
  return path;
}

TEST(CliMask, PaintedBodyIsRecoveredExactly) {
  const std::string dir = temp_dir("painted");
  const Region shape = [](int u, int v) { return in_pentagon(u + 0.5, v + 0.5, 1.0); };
  const int magenta[3] = {255, 0, 255};
  const std::string img = write_painted(dir + "/painted.png", 200, 100, shape, magenta, 30);
  Outcome r = run("--painted " + img + " --out " + dir + "/mask.png --size 200x100");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::vector<std::uint8_t> want = region(200, 100, shape);
  EXPECT_EQ(mismatches(read_mask(dir + "/mask.png", 200, 100), want), 0u);
  EXPECT_NE(r.out.find("painted " + img), std::string::npos) << r.out;
  // Another colour, as upper-case hex with a '#', and a tolerance the jitter stays inside.
  const int green[3] = {0, 255, 0};
  const std::string g = write_painted(dir + "/green.png", 200, 100, shape, green, 8);
  r = run("--painted " + g + " --out " + dir +
          "/green_mask.png --size 200x100 --color '#00FF00'"
          " --tolerance 10");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(mismatches(read_mask(dir + "/green_mask.png", 200, 100), want), 0u);
  // A tolerance below the jitter loses paint pixels.
  r = run("--painted " + g + " --out " + dir +
          "/tight.png --size 200x100 --color 00ff00"
          " --tolerance 2");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_GT(mismatches(read_mask(dir + "/tight.png", 200, 100), want), 100u);
}

TEST(CliMask, PaintedMasksAreResizedByMajorityNotBlended) {
  const std::string dir = temp_dir("painted_resize");
  const int magenta[3] = {255, 0, 255};
  // Painted at twice the mask's size: a mask pixel is body where 3 or 4 of its 4 image pixels
  // are (more than half; 2 of 4 is world).
  const Region big = [](int u, int v) { return in_pentagon(u + 0.5, v + 0.5, 2.0); };
  const std::string img = write_painted(dir + "/big.png", 400, 200, big, magenta, 30);
  Outcome r = run("--painted " + img + " --out " + dir + "/down.png --size 200x100");
  ASSERT_EQ(r.code, 0) << r.out;
  const Region majority = [&](int u, int v) {
    return big(2 * u, 2 * v) + big(2 * u + 1, 2 * v) + big(2 * u, 2 * v + 1) +
               big(2 * u + 1, 2 * v + 1) >=
           3;
  };
  EXPECT_EQ(mismatches(read_mask(dir + "/down.png", 200, 100), region(200, 100, majority)), 0u);
  // Painted at half the size: each image pixel becomes 2 x 2 mask pixels.
  const Region small = [](int u, int v) { return in_pentagon(u + 0.5, v + 0.5, 0.5); };
  const std::string s = write_painted(dir + "/small.png", 100, 50, small, magenta, 30);
  r = run("--painted " + s + " --out " + dir + "/up.png --size 200x100");
  ASSERT_EQ(r.code, 0) << r.out;
  const Region nearest = [&](int u, int v) { return small(u / 2, v / 2); };
  EXPECT_EQ(mismatches(read_mask(dir + "/up.png", 200, 100), region(200, 100, nearest)), 0u);
}

TEST(CliMask, BadInputsAreNamed) {
  const std::string dir = temp_dir("errors"), frames = dir + "/frames";
  std::filesystem::create_directories(frames);
  write_folder(
      frames, 64, 32, [](int, int v) { return v >= 28; }, 1);
  const int magenta[3] = {255, 0, 255};
  const std::string painted = write_painted(
      dir + "/painted.png", 64, 32, [](int, int v) { return v >= 28; }, magenta, 0);
  const std::string out = " --out " + dir + "/mask.png";
  struct Case {
    std::string args;
    int code;
    std::string words;
  };
  const Case cases[] = {
      {out, 2, "give --frames DIR|RECORDING or --painted IMAGE"},
      {"--frames " + frames + " --painted " + painted + out, 2, "not both"},
      {"--painted " + painted + " --threshold 3" + out, 2, "--threshold applies to --frames only"},
      {"--frames " + frames + " --color 00ff00" + out, 2, "--color applies to --painted only"},
      {"--frames " + frames, 2, "missing option --out"},
      {"--frames " + dir + "/nothing" + out, 1, dir + "/nothing: no such folder"},
      {"--frames " + frames + out, 1, "needs at least 2 frames, got 1 (1 in the folder)"},
      {"--frames " + painted + out, 1, painted},  // an image is not a recording
      {"--painted " + dir + "/none.png" + out, 1, dir + "/none.png"},
      {"--painted " + painted + out + " --size 512", 1, "--size must be WxH"},
      {"--painted " + painted + out + " --size 4x4", 1, "got '4x4'"},
      {"--painted " + painted + out + " --size 16x-8", 1, "got '16x-8'"},
      {"--painted " + painted + out + " --color ff00f", 1, "--color must be 6 hex digits"},
      {"--painted " + painted + out + " --color gg00ff", 1, "got 'gg00ff'"},
      {"--painted " + painted + out + " --tolerance 256", 1, "--tolerance must be an integer"},
      {"--painted " + painted + out + " --color 00ff00", 1, "no pixel is within 40 of 00ff00"},
      {"--painted " + painted + " --out " + painted, 1, "is the input"},
      {"--painted " + painted + " --out " + dir + "/no/such/folder/m.png", 1, dir + "/no/such"},
      {"--frames " + frames + " --out " + frames + "/000.png", 1, "is the input"},
      {"--frames " + frames + " --out " + frames + "/mask.png", 1, "in the --frames folder"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const Outcome r = run(c.args);
    EXPECT_EQ(r.code, c.code) << r.out;
    EXPECT_NE(r.out.find(c.words), std::string::npos) << r.out;
    EXPECT_FALSE(std::filesystem::exists(dir + "/mask.png"));
  }
  // An unreadable frame stops the command and is named, as in `calibrate`.
  write_folder(
      frames, 64, 32, [](int, int v) { return v >= 28; }, 3);
  { std::ofstream(frames + "/001.png") << "not a png"; }
  const Outcome r = run("--frames " + frames + out);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find(frames + "/001.png"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/mask.png"));
}

TEST(CliMask, HelpListsEveryOption) {
  const Outcome r = testing::run_command(kBin + " help mask");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* o : {"out", "frames", "painted", "size", "threshold", "open", "close", "every",
                        "limit", "color", "tolerance"}) {
    EXPECT_NE(r.out.find(std::string("\n  --") + o + " "), std::string::npos) << o << r.out;
  }
  EXPECT_NE(r.out.find("default: 512x256"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("default: ff00ff"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace panonav
