// SPDX-License-Identifier: Apache-2.0
// Properties of ResizePlan that need no reference tool; resize_golden_test.cpp compares against
// PyTorch.
#include "vision/resize.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "common/alloc_counter.hpp"
#include "vision/resize_taps.hpp"

namespace panonav::vision {
namespace {

constexpr ResizeFilter kFilters[] = {ResizeFilter::kBilinear, ResizeFilter::kBicubic,
                                     ResizeFilter::kArea};

std::vector<std::uint8_t> pattern(int w, int h, std::size_t stride, unsigned seed) {
  std::vector<std::uint8_t> px(stride * static_cast<std::size_t>(h), 0xAB);
  for (int y = 0; y < h; ++y) {
    for (int i = 0; i < w * 3; ++i) {
      seed = seed * 1103515245u + 12345u;
      px[static_cast<std::size_t>(y) * stride + static_cast<std::size_t>(i)] =
          static_cast<std::uint8_t>(seed >> 23);
    }
  }
  return px;
}

ResizePlan make_plan(int sw, int sh, int dw, int dh, ResizeFilter f) {
  Result<ResizePlan> plan = ResizePlan::create({sw, sh, dw, dh, f});
  EXPECT_TRUE(plan.is_ok()) << plan.status().to_string();
  return std::move(plan).value();
}

TEST(ResizeTaps, WeightsSumToOneAndIndicesStayInside) {
  const int sizes[] = {1, 2, 3, 5, 7, 8, 13, 16, 64, 100, 512, 1036};
  for (ResizeFilter f : kFilters) {
    for (int in : sizes) {
      for (int out : sizes) {
        const int taps = detail::resize_tap_count(f, in, out);
        ASSERT_GT(taps, 0);
        std::vector<std::int32_t> index(static_cast<std::size_t>(out * taps));
        std::vector<float> weight(index.size());
        detail::fill_resize_taps(f, in, out, taps, index.data(), weight.data());
        for (int o = 0; o < out; ++o) {
          double sum = 0.0;
          for (int k = 0; k < taps; ++k) {
            const std::size_t i = static_cast<std::size_t>(o * taps + k);
            ASSERT_GE(index[i], 0);
            ASSERT_LT(index[i], in);
            sum += weight[i];
          }
          EXPECT_NEAR(sum, 1.0, 1e-6) << resize_filter_name(f) << " " << in << "->" << out;
        }
      }
    }
  }
}

TEST(ResizeTaps, AreaShrinkOfFiveToThreeHasExactFractionalWeights) {
  // Output 0 covers source [0, 5/3): all of 0 and two thirds of 1.
  const int taps = detail::resize_tap_count(ResizeFilter::kArea, 5, 3);
  ASSERT_EQ(taps, 3);
  std::vector<std::int32_t> index(9);
  std::vector<float> weight(9);
  detail::fill_resize_taps(ResizeFilter::kArea, 5, 3, taps, index.data(), weight.data());
  EXPECT_EQ(index[0], 0);
  EXPECT_FLOAT_EQ(weight[0], 3.0f / 5.0f);
  EXPECT_EQ(index[1], 1);
  EXPECT_FLOAT_EQ(weight[1], 2.0f / 5.0f);
  EXPECT_FLOAT_EQ(weight[2], 0.0f);
  // Output 1 covers [5/3, 10/3): a third of 1, all of 2, a third of 3.
  EXPECT_EQ(index[3], 1);
  EXPECT_FLOAT_EQ(weight[3], 1.0f / 5.0f);
  EXPECT_FLOAT_EQ(weight[4], 3.0f / 5.0f);
  EXPECT_FLOAT_EQ(weight[5], 1.0f / 5.0f);
}

TEST(Resize, ConstantImageStaysConstant) {
  for (ResizeFilter f : kFilters) {
    const int sw = 37, sh = 19, dw = 16, dh = 11;
    std::vector<std::uint8_t> src(static_cast<std::size_t>(sw * sh * 3));
    for (std::size_t i = 0; i < src.size(); ++i) src[i] = static_cast<std::uint8_t>(40 + i % 3);
    std::vector<float> dst(static_cast<std::size_t>(dw * dh * 3));
    ResizePlan plan = make_plan(sw, sh, dw, dh, f);
    ASSERT_TRUE(plan.run({src.data(), sw, sh, static_cast<std::size_t>(sw * 3)},
                         {dst.data(), dw, dh, static_cast<std::size_t>(dw * 3)})
                    .is_ok());
    for (std::size_t i = 0; i < dst.size(); ++i) {
      ASSERT_NEAR(dst[i], static_cast<float>(40 + i % 3) / 255.0f, 1e-6f) << resize_filter_name(f);
    }
  }
}

TEST(Resize, SameSizeIsAnExactCopy) {
  const int w = 9, h = 4;
  const std::vector<std::uint8_t> src = pattern(w, h, w * 3, 1);
  for (ResizeFilter f : kFilters) {
    std::vector<float> dst(src.size());
    ResizePlan plan = make_plan(w, h, w, h, f);
    ASSERT_TRUE(plan.run({src.data(), w, h, w * 3u}, {dst.data(), w, h, w * 3u}).is_ok());
    for (std::size_t i = 0; i < src.size(); ++i) {
      ASSERT_NEAR(dst[i], src[i] / 255.0f, 1e-7f) << resize_filter_name(f);
    }
  }
}

TEST(Resize, AreaHalvingIsTheMeanOfEachTwoByTwoBlock) {
  const int w = 6, h = 4;
  const std::vector<std::uint8_t> src = pattern(w, h, w * 3, 2);
  std::vector<float> dst(3 * 2 * 3);
  ResizePlan plan = make_plan(w, h, 3, 2, ResizeFilter::kArea);
  ASSERT_TRUE(plan.run({src.data(), w, h, w * 3u}, {dst.data(), 3, 2, 9}).is_ok());
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 3; ++x) {
      for (int c = 0; c < 3; ++c) {
        auto at = [&](int yy, int xx) {
          return src[static_cast<std::size_t>((yy * w + xx) * 3 + c)];
        };
        const float mean = (at(2 * y, 2 * x) + at(2 * y, 2 * x + 1) + at(2 * y + 1, 2 * x) +
                            at(2 * y + 1, 2 * x + 1)) /
                           (4.0f * 255.0f);
        EXPECT_NEAR(dst[static_cast<std::size_t>((y * 3 + x) * 3 + c)], mean, 1e-6f);
      }
    }
  }
}

TEST(Resize, StridedViewsGiveTheSameResultAndPaddingIsUntouched) {
  const int sw = 23, sh = 13, dw = 10, dh = 7;
  const std::size_t src_stride = sw * 3 + 5, dst_stride = dw * 3 + 4;
  const std::vector<std::uint8_t> padded = pattern(sw, sh, src_stride, 3);
  std::vector<std::uint8_t> packed(static_cast<std::size_t>(sw * sh * 3));
  for (int y = 0; y < sh; ++y) {
    for (int i = 0; i < sw * 3; ++i) {
      packed[static_cast<std::size_t>(y * sw * 3 + i)] = padded[y * src_stride + i];
    }
  }
  for (ResizeFilter f : kFilters) {
    ResizePlan plan = make_plan(sw, sh, dw, dh, f);
    std::vector<float> a(static_cast<std::size_t>(dw * dh * 3));
    std::vector<float> b(dst_stride * dh, -42.0f);
    ASSERT_TRUE(plan.run({packed.data(), sw, sh, sw * 3u}, {a.data(), dw, dh, dw * 3u}).is_ok());
    ASSERT_TRUE(
        plan.run({padded.data(), sw, sh, src_stride}, {b.data(), dw, dh, dst_stride}).is_ok());
    for (int y = 0; y < dh; ++y) {
      for (std::size_t i = 0; i < dst_stride; ++i) {
        const float got = b[y * dst_stride + i];
        if (i < static_cast<std::size_t>(dw * 3)) {
          ASSERT_EQ(got, a[y * dw * 3 + i]);
        } else {
          ASSERT_EQ(got, -42.0f);
        }
      }
    }
  }
}

TEST(Resize, CallerMemoryPlanMatchesOwnedPlan) {
  const ResizeSpec spec{41, 17, 12, 9, ResizeFilter::kBicubic};
  const Result<std::size_t> bytes = ResizePlan::needed_bytes(spec);
  ASSERT_TRUE(bytes.is_ok());
  std::vector<float> memory((*bytes + 3) / 4);
  Result<ResizePlan> borrowed =
      ResizePlan::create(spec, std::as_writable_bytes(std::span<float>(memory)));
  ASSERT_TRUE(borrowed.is_ok()) << borrowed.status().to_string();
  ResizePlan owned = make_plan(41, 17, 12, 9, ResizeFilter::kBicubic);
  const std::vector<std::uint8_t> src = pattern(41, 17, 41 * 3, 4);
  std::vector<float> a(12 * 9 * 3), b(12 * 9 * 3);
  ASSERT_TRUE(borrowed->run({src.data(), 41, 17, 123}, {a.data(), 12, 9, 36}).is_ok());
  ASSERT_TRUE(owned.run({src.data(), 41, 17, 123}, {b.data(), 12, 9, 36}).is_ok());
  EXPECT_EQ(a, b);
}

TEST(Resize, RunAllocatesNothing) {
  for (ResizeFilter f : kFilters) {
    ResizePlan plan = make_plan(1024, 512, 512, 256, f);
    const std::vector<std::uint8_t> src = pattern(1024, 512, 1024 * 3, 5);
    std::vector<float> dst(512 * 256 * 3);
    const auto before = panonav::testing::allocation_count();
    const Status s = plan.run({src.data(), 1024, 512, 3072}, {dst.data(), 512, 256, 1536});
    const auto after = panonav::testing::allocation_count();
    ASSERT_TRUE(s.is_ok());
    EXPECT_EQ(after, before) << resize_filter_name(f);
  }
}

TEST(Resize, RejectsBadSpecsAndMemory) {
  EXPECT_EQ(ResizePlan::create({0, 4, 2, 2, ResizeFilter::kArea}).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(ResizePlan::create({4, 4, 2, -2, ResizeFilter::kArea}).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(ResizePlan::create({4, 4, 2, 2, static_cast<ResizeFilter>(9)}).status().code(),
            StatusCode::kInvalidArgument);
  const ResizeSpec spec{8, 8, 4, 4, ResizeFilter::kBilinear};
  std::vector<float> memory(1024);
  auto bytes = std::as_writable_bytes(std::span<float>(memory));
  const Result<std::size_t> need = ResizePlan::needed_bytes(spec);
  ASSERT_TRUE(need.is_ok());
  const Result<ResizePlan> small = ResizePlan::create(spec, bytes.first(*need - 1));
  EXPECT_EQ(small.status().code(), StatusCode::kResourceExhausted);
  EXPECT_NE(small.status().message().find("bilinear resize 8x8 -> 4x4"), std::string::npos);
  EXPECT_EQ(ResizePlan::create(spec, bytes.subspan(1, *need)).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_TRUE(ResizePlan::create(spec, bytes.first(*need)).is_ok());
}

TEST(Resize, RejectsMismatchedViews) {
  ResizePlan plan = make_plan(8, 6, 4, 3, ResizeFilter::kBicubic);
  std::vector<std::uint8_t> src(8 * 6 * 3);
  std::vector<float> dst(4 * 3 * 3);
  const ImageView good_src{src.data(), 8, 6, 24};
  const MutableFloatImageView good_dst{dst.data(), 4, 3, 12};
  EXPECT_TRUE(plan.run(good_src, good_dst).is_ok());
  const Status wrong_size = plan.run({src.data(), 6, 8, 24}, good_dst);
  EXPECT_EQ(wrong_size.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(wrong_size.message().find("source is 6x8"), std::string::npos);
  EXPECT_FALSE(plan.run({nullptr, 8, 6, 24}, good_dst).is_ok());
  EXPECT_FALSE(plan.run({src.data(), 8, 6, 23}, good_dst).is_ok());
  EXPECT_FALSE(plan.run(good_src, {dst.data(), 4, 3, 11}).is_ok());
  EXPECT_FALSE(plan.run(good_src, {dst.data(), 3, 4, 12}).is_ok());
  EXPECT_FALSE(plan.run(good_src, {nullptr, 4, 3, 12}).is_ok());
}

}  // namespace
}  // namespace panonav::vision
