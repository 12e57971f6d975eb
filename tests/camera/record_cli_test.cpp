// SPDX-License-Identifier: Apache-2.0
// `panonav record` as a user runs it, where no camera is needed: usage, and errors that name the
// device (missing, not a V4L2 device) or the option, with no file left behind. Recording from a
// real device is part of the real-device (vivid) tests.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "common/run_command.hpp"

namespace {

using panonav::testing::run_command;

const std::string kCli = PANONAV_CLI_PATH;

std::string out_path() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return (std::filesystem::temp_directory_path() /
          ("panonav_record_" + std::to_string(::getpid()) + "_" + info->name() + ".pnrec"))
      .string();
}

TEST(RecordCli, WithoutItsOptionsItPrintsUsage) {
  const auto r = run_command(kCli + " record --frames 3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("usage: panonav record --device /dev/videoN --frames K --out FILE"),
            std::string::npos)
      << r.out;
}

TEST(RecordCli, AMissingDeviceIsNamedAndNoFileIsWritten) {
  const std::string out = out_path();
  const auto r =
      run_command(kCli + " record --device /dev/panonav-no-such-video --frames 2 --out " + out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("NotFound: V4L2 '/dev/panonav-no-such-video': no such device"),
            std::string::npos)
      << r.out;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(RecordCli, ANodeThatIsNotAV4l2DeviceIsNamed) {
  const std::string out = out_path();
  const auto r = run_command(kCli + " record --device /dev/null --frames 2 --out " + out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("V4L2 '/dev/null': not a V4L2 device"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(RecordCli, BadOptionValuesAreNamed) {
  const std::string base = kCli + " record --device /dev/null --out " + out_path();
  auto r = run_command(base + " --frames 2 --format bgr24");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("--format 'bgr24': use yuyv, nv12, rgb24 or mjpeg"), std::string::npos)
      << r.out;
  r = run_command(base + " --frames 0");
  EXPECT_NE(r.out.find("--frames must be an integer in 1..1000000000, got '0'"), std::string::npos)
      << r.out;
  r = run_command(base + " --frames 1 --buffers 64");
  EXPECT_NE(r.out.find("--buffers must be an integer in 2..32"), std::string::npos) << r.out;
  r = run_command(base + " --frames 1 --fps 30");
  EXPECT_NE(r.out.find("fps"), std::string::npos) << r.out;
  EXPECT_NE(r.code, 0);
}

}  // namespace
