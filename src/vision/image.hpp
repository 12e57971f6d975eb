// SPDX-License-Identifier: Apache-2.0
// The pixel views and the owned RGB image of the public API (panonav/image.hpp), under the names
// the vision code has always used.
#pragma once

#include "panonav/image.hpp"

namespace panonav::vision {

using panonav::DepthView;
using panonav::FloatImageView;
using panonav::GrayView;
using panonav::ImageView;
using panonav::kRgbChannels;
using panonav::LabelView;
using panonav::MutableFloatImageView;
using panonav::MutableImageView;
using panonav::MutablePlaneView;
using panonav::PlaneView;
using panonav::RgbImage;

}  // namespace panonav::vision
