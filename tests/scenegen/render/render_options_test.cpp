// SPDX-License-Identifier: Apache-2.0
// What render_photoreal refuses, and that it says why.
#include <gtest/gtest.h>

#include "render/bench/bench_room.hpp"
#include "render/photoreal_renderer.hpp"

namespace panonav::scenegen {
namespace {

using bench::bench_room;

TEST(RenderOptionChecks, BadOptionsAreInvalidArguments) {
  const TriangleScene scene = bench_room(1);
  const auto refuses = [&](RenderOptions o, const char* word) {
    auto r = render_photoreal(scene, o);
    ASSERT_FALSE(r.is_ok());
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find(word), std::string::npos) << r.status().message();
  };
  RenderOptions o;
  o.width = 0;
  refuses(o, "size");
  o = {};
  o.samples_per_pixel = 0;
  refuses(o, "samples");
  o = {};
  o.threads = 0;
  refuses(o, "threads");
  o = {};
  o.bounces = -1;
  refuses(o, "bounces");
  o = {};
  o.indirect_filter_radius = -1;
  refuses(o, "filter");
  o = {};
  o.effects.jpeg_quality = 101;
  refuses(o, "JPEG");
}

TEST(RenderOptionChecks, OutputsHaveThePanoramaSizes) {
  RenderOptions o;
  o.width = 40;
  o.height = 20;
  auto r = render_photoreal(bench_room(2), o);
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  EXPECT_EQ(r->width, 40);
  EXPECT_EQ(r->height, 20);
  EXPECT_EQ(r->rgb.size(), 40u * 20u * 3u);
  EXPECT_EQ(r->hdr.size(), 40u * 20u * 3u);
  EXPECT_EQ(r->depth.size(), 40u * 20u);
  EXPECT_EQ(r->labels.size(), 40u * 20u);
  EXPECT_EQ(r->robot_mask.size(), 40u * 20u);
  EXPECT_GT(r->timings.render_s, 0.0);
}

}  // namespace
}  // namespace panonav::scenegen
