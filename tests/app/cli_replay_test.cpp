// SPDX-License-Identifier: Apache-2.0
// `panonav replay`'s pictures and page as a user opens them: an overlay per frame at the
// promised size, the latency plot, and index.html listing every frame (a skipped one too) with
// a file name full of HTML's special characters escaped, nothing else left in the folder.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>

#include "app/cli_harness.hpp"
#include "codecs/image_file.hpp"

namespace panonav {
namespace {

using cli_test::kImage;
using cli_test::kModel;
using cli_test::run;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++n;
  }
  return n;
}

// Whether this program draws (PANONAV_WITH_CAIRO), as `--version` lists its features.
bool draws_pictures() {
  const std::string v = run("--version").out;
  const std::size_t at = v.find("\nfeatures ");
  const std::string features = v.substr(at, v.find('\n', at + 1) - at);
  const std::size_t cairo = features.find(" cairo"), without = features.find("without");
  return cairo != std::string::npos && (without == std::string::npos || cairo < without);
}

TEST(CliReplay, IndexListsEveryFrameWithItsOverlayAndEscapesNames) {
  const std::string dir = cli_test::temp_dir("panonav_cli_replay_test_", "index");
  const std::string frames = dir + "/frames", out = dir + "/out";
  std::filesystem::create_directories(frames);
  // File-name order: the odd name, a plain one, then a frame that cannot be decoded.
  const std::string odd = "a<&\"b'.png";
  std::filesystem::copy_file(kImage, frames + "/" + odd);
  std::filesystem::copy_file(kImage, frames + "/plain.png");
  std::ofstream(frames + "/zz_broken.png") << "\x89PNG\r\n\x1a\n truncated";

  const auto r = run("replay --model " + kModel + " --frames " + frames + " --out " + out);
  EXPECT_EQ(r.code, 1) << r.out;  // one frame skipped
  ASSERT_NE(r.out.find("1 of 3 frames could not be processed"), std::string::npos) << r.out;

  const std::string html = read_text(out + "/index.html");
  ASSERT_FALSE(html.empty()) << "no index.html, even though frames were skipped";
  EXPECT_EQ(html.find(odd), std::string::npos) << "the raw name is in the page";
  EXPECT_NE(html.find("<td>a&lt;&amp;&quot;b&#39;.png</td>"), std::string::npos) << html;
  EXPECT_NE(html.find("<td>plain.png</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>zz_broken.png</td><td colspan=\"5\" class=\"skip\">skipped: "),
            std::string::npos)
      << html;
  EXPECT_EQ(occurrences(html, "<tr id=\"frame-"), 3u);
  // The summary as it was printed.
  std::istringstream lines(r.out);
  std::string summary;
  for (std::string l; std::getline(lines, l);) {
    if (l.find(" frames: latency p50 ") != std::string::npos) summary = l;
  }
  ASSERT_FALSE(summary.empty()) << r.out;
  EXPECT_NE(html.find(summary), std::string::npos) << summary;

  std::set<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(out)) {
    names.insert(e.path().filename().string());
  }
  if (!draws_pictures()) {
    EXPECT_EQ(names, (std::set<std::string>{"can.log", "index.html"}));
    return;
  }
  // Written atomically: no temporary file is left beside them.
  EXPECT_EQ(names, (std::set<std::string>{"can.log", "index.html", "latency.png",
                                          "000000_overlay.png", "000001_overlay.png"}));
  for (const char* overlay : {"000000_overlay.png", "000001_overlay.png"}) {
    EXPECT_EQ(occurrences(html, std::string("src=\"") + overlay + "\""), 1u) << overlay;
    auto image = codecs::read_image_file(out + "/" + overlay);
    ASSERT_TRUE(image.is_ok()) << image.status().to_string();
    EXPECT_EQ(image->width(), 1280);
    EXPECT_EQ(image->height(), 720);
  }
  EXPECT_NE(html.find("src=\"latency.png\""), std::string::npos);
  auto plot = codecs::read_image_file(out + "/latency.png");
  ASSERT_TRUE(plot.is_ok()) << plot.status().to_string();
  EXPECT_EQ(plot->width(), 960);
  EXPECT_EQ(plot->height(), 360);
}

}  // namespace
}  // namespace panonav
