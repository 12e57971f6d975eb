// SPDX-License-Identifier: Apache-2.0
// ResizePlan against PyTorch: the golden outputs of tests/fixtures/vision/make_golden.py
// (torch.nn.functional.interpolate / adaptive_avg_pool2d, and an exact box filter in numpy for
// fractional area weights), listed in resize/cases.txt.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "codecs/npy_file.hpp"
#include "fixture_path.hpp"
#include "vision/resize.hpp"

namespace panonav::vision {
namespace {

using panonav::testing::vision_fixture;

struct GoldenCase {
  std::string filter, source, golden;
  int dst_width = 0, dst_height = 0;
};

std::vector<GoldenCase> load_cases() {
  std::vector<GoldenCase> cases;
  std::ifstream in(vision_fixture("resize/cases.txt"));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    GoldenCase c;
    fields >> c.filter >> c.source >> c.dst_width >> c.dst_height >> c.golden;
    if (fields) cases.push_back(c);
  }
  return cases;
}

ResizeFilter filter_named(const std::string& name) {
  if (name == "bilinear") return ResizeFilter::kBilinear;
  if (name == "bicubic") return ResizeFilter::kBicubic;
  return ResizeFilter::kArea;
}

TEST(ResizeGolden, MatchesTorchWithin1e5) {
  const std::vector<GoldenCase> cases = load_cases();
  ASSERT_GE(cases.size(), 30u) << "resize/cases.txt is missing or short";
  int overshooting = 0;
  for (const GoldenCase& c : cases) {
    SCOPED_TRACE(c.golden);
    Result<codecs::NpyArray> src = codecs::read_npy(vision_fixture("resize/" + c.source));
    Result<codecs::NpyArray> want = codecs::read_npy(vision_fixture("resize/" + c.golden));
    ASSERT_TRUE(src.is_ok()) << src.status().to_string();
    ASSERT_TRUE(want.is_ok()) << want.status().to_string();
    ASSERT_EQ(src->dtype, codecs::NpyDtype::kUint8);
    ASSERT_EQ(src->shape.size(), 3u);
    ASSERT_EQ(want->dtype, codecs::NpyDtype::kFloat32);
    ASSERT_EQ(want->shape, (std::vector<std::size_t>{static_cast<std::size_t>(c.dst_height),
                                                     static_cast<std::size_t>(c.dst_width), 3}));
    const int sh = static_cast<int>(src->shape[0]);
    const int sw = static_cast<int>(src->shape[1]);
    Result<ResizePlan> plan =
        ResizePlan::create({sw, sh, c.dst_width, c.dst_height, filter_named(c.filter)});
    ASSERT_TRUE(plan.is_ok()) << plan.status().to_string();
    std::vector<float> got(want->f32.size(), std::nanf(""));
    const std::size_t dst_stride = static_cast<std::size_t>(c.dst_width) * 3;
    ASSERT_TRUE(plan->run({src->u8.data(), sw, sh, static_cast<std::size_t>(sw) * 3},
                          {got.data(), c.dst_width, c.dst_height, dst_stride})
                    .is_ok());
    float worst = 0.0f;
    for (std::size_t i = 0; i < got.size(); ++i) {
      worst = std::max(worst, std::abs(got[i] - want->f32[i]));
      if (want->f32[i] < 0.0f || want->f32[i] > 1.0f) ++overshooting;
    }
    EXPECT_LE(worst, 1e-5f);
  }
  // The bicubic goldens do overshoot [0, 1], so the comparison above covers that unclamped.
  EXPECT_GT(overshooting, 0);
}

}  // namespace
}  // namespace panonav::vision
