// SPDX-License-Identifier: Apache-2.0
// The mount self-check: the floor plane fitted to scaled depth gives the camera's actual roll and
// pitch (the scale fit cannot hide a tilt), and a misconfigured mount raises mount_suspect after
// mount_check_frames frames and not before. The height is checked only where asked, since the
// scale fit absorbs it.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "nav/floor_plane.hpp"
#include "nav/mount_geometry.hpp"
#include "nav/scene_checks.hpp"

namespace panonav {
namespace {

using testing::deg;
using testing::kH;
using testing::kW;
using testing::make_free_space;
using testing::Maps;
using testing::Pose;
using testing::render;
using testing::run_frame;

TEST(FloorPlane, ExactPlaneAndOutliersDownWeighted) {
  // Points on a plane tipped 4 degrees about y, 1 m below the camera, plus 20 % of them 0.4 m
  // above it (a mislabelled box).
  const Eigen::Vector3f n(std::sin(0.07f), 0.0f, std::cos(0.07f));
  std::vector<float> pts, tol;
  for (int i = 0; i < 50; ++i) {
    for (int j = 0; j < 50; ++j) {
      Eigen::Vector3f p(-2.0f + 0.08f * i, -2.0f + 0.08f * j, 0.0f);
      p.z() = -(n.x() * p.x()) / n.z();
      if ((i * 50 + j) % 5 == 0) p.z() += 0.4f;
      pts.insert(pts.end(), {p.x(), p.y(), p.z()});
      tol.push_back(0.05f);
    }
  }
  const Eigen::Vector3f camera(0.0f, 0.0f, 1.0f);
  const nav::PlaneFit f = nav::fit_floor_plane(pts.data(), tol.data(), 2500, camera);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.normal.dot(n), 1.0f, 1e-4f);
  EXPECT_NEAR(f.camera_height_m, std::cos(0.07f), 0.01f);
  // Collinear points make no plane.
  std::vector<float> line = {0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0};
  EXPECT_FALSE(nav::fit_floor_plane(line.data(), tol.data(), 4, camera).ok);
}

TEST(FloorPlane, ImpliedTiltInvertsTheMountRotation) {
  nav::FreeSpaceOptions o;
  o.roll_rad = 0.04f;
  o.pitch_rad = -0.06f;
  o.yaw_rad = 1.2f;
  const Eigen::Matrix3f truth = nav::camera_to_robot(o).cast<float>();
  // Configured level: the floor normal in that frame is R_cfg R_true^T z.
  const Eigen::Vector3f n = truth.transpose() * Eigen::Vector3f::UnitZ();
  const nav::ImpliedTilt t = nav::implied_tilt(Eigen::Matrix3f::Identity(), n);
  EXPECT_NEAR(t.roll_rad, 0.04f, 1e-5f);
  EXPECT_NEAR(t.pitch_rad, -0.06f, 1e-5f);
  // Configured correctly, the normal is up and the implied tilt is the configured one.
  const nav::ImpliedTilt same = nav::implied_tilt(truth, Eigen::Vector3f::UnitZ());
  EXPECT_NEAR(same.roll_rad, 0.04f, 1e-5f);
  EXPECT_NEAR(same.pitch_rad, -0.06f, 1e-5f);
}

TEST(MountCheck, CorrectMountNeverSuspectEvenWithScaledDepth) {
  Pose pose;
  pose.roll = deg(-6);
  pose.pitch = deg(4);
  const Maps m = render(testing::uneven_room(), pose, kW, kH).scaled(0.7f);
  nav::FreeSpaceOptions o;
  o.roll_rad = static_cast<float>(pose.roll);
  o.pitch_rad = static_cast<float>(pose.pitch);
  o.mount_check_frames = 3;
  nav::FreeSpace fs = make_free_space(o);
  for (int i = 0; i < 6; ++i) run_frame(fs, m);
  const nav::MountHealth& h = fs.diagnostics().mount;
  EXPECT_TRUE(h.fitted);
  EXPECT_NEAR(h.roll_rad, pose.roll, 1e-3);
  EXPECT_NEAR(h.pitch_rad, pose.pitch, 1e-3);
  // Unscaled, the depth says the camera is 0.7 x 0.5 m up: reported, but not checked.
  EXPECT_NEAR(h.height_m, 0.35f, 1e-3f);
  EXPECT_LT(h.plane_rms_m, 1e-3f);
  EXPECT_FALSE(h.disagrees);
  EXPECT_FALSE(h.mount_suspect);
}

TEST(MountCheck, MisconfiguredPitchIsSuspectAfterKFramesNotBefore) {
  Pose pose;
  pose.pitch = deg(6);  // the camera was knocked forward; the configuration says level
  const Maps knocked = render(testing::uneven_room(), pose, kW, kH);
  const Maps level = render(testing::uneven_room(), Pose{}, kW, kH);
  nav::FreeSpaceOptions o;
  o.mount_check_frames = 4;
  nav::FreeSpace fs = make_free_space(o);
  for (int i = 1; i <= 6; ++i) {
    run_frame(fs, knocked);
    const nav::MountHealth& h = fs.diagnostics().mount;
    EXPECT_TRUE(h.disagrees) << "frame " << i;
    EXPECT_NEAR(h.pitch_rad, deg(6), deg(0.5)) << "frame " << i;
    EXPECT_EQ(h.suspect_frames, i);
    EXPECT_EQ(h.mount_suspect, i >= 4) << "frame " << i;
  }
  // One good frame clears it; reset_history() too.
  run_frame(fs, level);
  EXPECT_FALSE(fs.diagnostics().mount.mount_suspect);
  EXPECT_EQ(fs.diagnostics().mount.suspect_frames, 0);
  for (int i = 0; i < 3; ++i) run_frame(fs, knocked);
  fs.reset_history();
  run_frame(fs, knocked);
  EXPECT_EQ(fs.diagnostics().mount.suspect_frames, 1);
}

TEST(MountCheck, MisconfiguredHeightIsSuspectOnlyWhenTheHeightIsChecked) {
  const Maps m = render(testing::uneven_room(), Pose{}, kW, kH);  // camera 0.5 m up
  nav::FreeSpaceOptions o;
  o.mount_height_m = 0.7f;
  o.mount_check_frames = 3;
  nav::FreeSpace unchecked = make_free_space(o);
  for (int i = 0; i < 5; ++i) run_frame(unchecked, m);
  EXPECT_NEAR(unchecked.diagnostics().mount.height_m, 0.5f, 1e-3f);
  EXPECT_FALSE(unchecked.diagnostics().mount.mount_suspect);  // scale 1.4 absorbs it
  EXPECT_NEAR(unchecked.diagnostics().depth_scale, 1.4f, 1e-3f);

  o.mount_check_height_m = 0.1f;  // a model whose depth is metric
  nav::FreeSpace checked = make_free_space(o);
  for (int i = 1; i <= 4; ++i) {
    run_frame(checked, m);
    EXPECT_EQ(checked.diagnostics().mount.mount_suspect, i >= 3) << "frame " << i;
  }
  o.mount_height_m = 0.55f;  // within the tolerance
  nav::FreeSpace close = make_free_space(o);
  for (int i = 0; i < 5; ++i) run_frame(close, m);
  EXPECT_FALSE(close.diagnostics().mount.mount_suspect);
}

}  // namespace
}  // namespace panonav
