// SPDX-License-Identifier: Apache-2.0
// The replay's index page: every frame listed with its numbers and its overlay, names escaped
// wherever they land (text, attributes, links), skipped frames said to be skipped.
#include <gtest/gtest.h>

#include <string>

#include "app/replay_report.hpp"

namespace panonav::app {
namespace {

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++n;
  }
  return n;
}

TEST(ReplayReport, HtmlEscapeCoversTextAndQuotedAttributes) {
  EXPECT_EQ(html_escape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
  EXPECT_EQ(html_escape("plain 000001_rgb.png"), "plain 000001_rgb.png");
  EXPECT_EQ(html_escape(""), "");
  // Bytes of UTF-8 pass unchanged.
  EXPECT_EQ(html_escape("k\xc3\xbc"
                        "che.png"),
            "k\xc3\xbc"
            "che.png");
}

TEST(ReplayReport, UrlPathEscapeKeepsOnlyUnreservedBytes) {
  EXPECT_EQ(url_path_escape("000001_overlay.png"), "000001_overlay.png");
  EXPECT_EQ(url_path_escape("a b#?%&.png"), "a%20b%23%3F%25%26.png");
  EXPECT_EQ(url_path_escape("d/\xc3\xbc.png"), "d/%C3%BC.png");
}

TEST(ReplayReport, EveryFrameIsListedAndEveryNameEscaped) {
  ReplayPage page;
  page.heading = "replay: 3 frames from <dir>, model m.safetensors";
  page.summary = "2 frames: latency p50 12.0 ms, p99 13.0 ms, max 13.0 ms";
  page.latency_plot = "latency.png";
  ReplayRow a;
  a.index = 0;
  a.name = "a<&\"b'.png";
  a.overlay = "000000_overlay.png";
  a.latency_ms = 12.04;
  a.sectors = 72;
  a.counts = {10, 60, 2};
  a.nearest = NearestObstacle{24, 0.79f, 120.0};
  a.error_median_m = 0.123;
  a.error_mean_m = 0.456;
  ReplayRow b;
  b.index = 1;
  b.name = "broken.png";
  b.skipped = "broken.png: truncated <PNG>";
  ReplayRow c;
  c.index = 2;
  c.name = "plain.png";
  c.overlay = "000002_overlay.png";
  c.latency_ms = 13.0;
  c.sectors = 72;
  c.counts = {72, 0, 0};
  page.rows = {a, b, c};
  const std::string html = replay_index_html(page);

  // The name never raw, and escaped in the cell and in the image's alt text.
  EXPECT_EQ(html.find("a<&\"b'"), std::string::npos);
  EXPECT_EQ(occurrences(html, "a&lt;&amp;&quot;b&#39;.png"), 2u) << html;
  EXPECT_NE(html.find("from &lt;dir&gt;"), std::string::npos);
  EXPECT_NE(html.find("skipped: broken.png: truncated &lt;PNG&gt;"), std::string::npos);
  // One row per frame, one image per overlay written, linked relatively.
  EXPECT_EQ(occurrences(html, "<tr id=\"frame-"), 3u);
  EXPECT_EQ(occurrences(html, "src=\"000000_overlay.png\""), 1u);
  EXPECT_EQ(occurrences(html, "src=\"000002_overlay.png\""), 1u);
  EXPECT_EQ(occurrences(html, "_overlay.png\"><img"), 2u);
  EXPECT_NE(html.find("src=\"latency.png\""), std::string::npos);
  // Its numbers as the replay prints them.
  EXPECT_NE(html.find("12.0 ms"), std::string::npos);
  EXPECT_NE(html.find("0.79 m at 120.0&deg;"), std::string::npos);
  EXPECT_NE(html.find("0.123 m / 0.456 m"), std::string::npos);
  EXPECT_NE(html.find("no truth"), std::string::npos);  // frame 2 has no ground truth
  EXPECT_NE(html.find(page.summary), std::string::npos);
  EXPECT_NE(html.find("<meta charset=\"utf-8\">"), std::string::npos);
}

TEST(ReplayReport, OverlayNamesAreUrlEncodedInLinks) {
  ReplayPage page;
  ReplayRow r;
  r.name = "x";
  r.overlay = "my \"frame\"#1.png";
  r.sectors = 1;
  page.rows = {r};
  const std::string html = replay_index_html(page);
  EXPECT_NE(html.find("src=\"my%20%22frame%22%231.png\""), std::string::npos) << html;
  EXPECT_NE(html.find("href=\"my%20%22frame%22%231.png\""), std::string::npos) << html;
}

}  // namespace
}  // namespace panonav::app
