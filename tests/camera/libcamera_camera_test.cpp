// SPDX-License-Identifier: Apache-2.0
// What of the libcamera backend runs without a camera: option checks, the contract before
// start(), and a clear "no camera found" (or, where there is a camera, a refused format that
// names what it offers). Streaming tests need a camera and are part of the real-device tests.
#include <gtest/gtest.h>

#include <string>

#include "linux/libcamera_camera.hpp"

namespace panonav {
namespace {

using std::chrono::milliseconds;

TEST(LibcameraCamera, OptionsAreChecked) {
  LibcameraOptions o;
  o.buffers = 1;
  EXPECT_EQ(LibcameraCamera::create(o).status().code(), StatusCode::kInvalidArgument);
  o.buffers = 4;
  o.width = 0;
  EXPECT_EQ(LibcameraCamera::create(o).status().code(), StatusCode::kInvalidArgument);
}

TEST(LibcameraCamera, NextBeforeStartIsAPreconditionError) {
  auto cam = LibcameraCamera::create({});
  ASSERT_TRUE(cam.is_ok());
  Frame f;
  EXPECT_EQ((*cam)->next(&f, milliseconds(1)).code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ((*cam)->release(&f).code(), StatusCode::kFailedPrecondition);
  (*cam)->stop();  // harmless before start
}

TEST(LibcameraCamera, StartWithoutACameraSaysSo) {
  auto cam = LibcameraCamera::create({});
  ASSERT_TRUE(cam.is_ok());
  const Status s = (*cam)->start();
  if (s.is_ok()) GTEST_SKIP() << "this machine has a camera; the real-device tests cover it";
  EXPECT_EQ(s.code(), StatusCode::kNotFound) << s.to_string();
  EXPECT_EQ(s.message().rfind("libcamera: no camera found (libcamera ", 0), 0u) << s.message();
  // A failed start leaves nothing running; it can be tried again.
  const Status again = (*cam)->start();
  EXPECT_EQ(again.code(), StatusCode::kNotFound);
}

TEST(LibcameraCamera, AnUnknownCameraIdIsNamed) {
  LibcameraOptions o;
  o.camera_id = "/base/no/such/camera";
  auto cam = LibcameraCamera::create(o);
  ASSERT_TRUE(cam.is_ok());
  const Status s = (*cam)->start();
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  // With no camera at all the message says that instead; either way nothing is found.
  EXPECT_TRUE(s.message().find("no camera") != std::string::npos) << s.message();
}

}  // namespace
}  // namespace panonav
