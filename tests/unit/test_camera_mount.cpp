// The camera mount: the rigid transform from the left camera to the robot
// base. A tilted rack's mount maps the camera's axes where they point, it
// survives a round trip through its file, and anything that is not a rigid
// transform is refused with the reason.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "base/errors.hpp"
#include "base/camera_mount.hpp"

namespace fv {
namespace {

namespace fs = std::filesystem;

/// A rack that looks down by `degrees` (about the camera's x axis) from a
/// camera 1.2 m above the base, 0.3 m behind it; the base's z is up, y
/// forward: a camera looking straight ahead has its z along the base's y.
CameraMount rackTilted(double degrees) {
  const double a = degrees * CV_PI / 180;
  // Straight: camera x -> base x, camera y (down) -> base -z, camera z -> base y.
  const cv::Matx33d straight(1, 0, 0, 0, 0, 1, 0, -1, 0);
  // The optical axis turned towards the camera's own down (+y) by `degrees`.
  const cv::Matx33d tilt(1, 0, 0, 0, std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a));
  return {straight * tilt, {0, -0.3, 1.2}};
}

std::string scratch(const std::string& name) {
  return (fs::temp_directory_path() / ("fv-mount-" + std::to_string(::getpid()) + "-" + name)).string();
}

std::string refusal(const CameraMount& mount) {
  try {
    requireRigid(mount, "mount");
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "accepted";
}

TEST(CameraMount, ATiltedRacksOpticalAxisPointsDownIntoTheBase) {
  const CameraMount mount = rackTilted(30);
  EXPECT_EQ(refusal(mount), "accepted");
  const cv::Vec3d axis = mount.directionToBase({0, 0, 1});
  EXPECT_NEAR(axis[2], -0.5, 1e-12);  // down by sin 30
  EXPECT_NEAR(axis[1], std::cos(CV_PI / 6), 1e-12);
  // A point 1 m along the optical axis: 0.5 m below the camera, 0.866 m ahead.
  const cv::Vec3d p = mount.toBase({0, 0, 1});
  EXPECT_NEAR(p[2], 0.7, 1e-12);
  EXPECT_NEAR(p[1], -0.3 + std::cos(CV_PI / 6), 1e-12);
}

TEST(CameraMount, ItsFileGivesBackTheSameTransform) {
  const std::string file = scratch("round.yml");
  saveCameraMount(rackTilted(25), file);
  const CameraMount back = loadCameraMount(file);
  fs::remove(file);
  EXPECT_LT(cv::norm(back.rotation - rackTilted(25).rotation, cv::NORM_INF), 1e-15);
  EXPECT_EQ(back.translation, rackTilted(25).translation);
}

TEST(CameraMount, WhatIsNotARigidTransformIsRefusedWithTheReason) {
  CameraMount scaled = rackTilted(30);
  scaled.rotation = scaled.rotation * 1.01;
  EXPECT_EQ(refusal(scaled).rfind("mount: the rotation is not orthonormal (R^T R differs from I by 0.0201", 0), 0u)
      << refusal(scaled);
  CameraMount mirrored;
  mirrored.rotation = cv::Matx33d(-1, 0, 0, 0, 1, 0, 0, 0, 1);
  EXPECT_EQ(refusal(mirrored), "mount: the rotation's determinant is -1.000000, not +1: a mirror is not a mount");
  CameraMount notANumber;
  notANumber.translation[1] = std::nan("");
  EXPECT_EQ(refusal(notANumber), "mount: a value is not finite");
  CameraMount far;
  far.translation = {0, 0, 11};
  EXPECT_EQ(refusal(far), "mount: the camera is 11.000000 m from the base, more than 10 m");
  EXPECT_THROW(saveCameraMount(mirrored, scratch("never.yml")), InvalidInput);
  EXPECT_FALSE(fs::exists(scratch("never.yml")));
}

TEST(CameraMount, AFileWithAShearedRotationOrAMissingKeyIsRefusedByName) {
  const std::string file = scratch("bad.yml");
  std::ofstream(file) << "%YAML:1.0\n---\nformat_version: 1\nrotation: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                         "   data: [ 1., 0.2, 0., 0., 1., 0., 0., 0., 1. ]\n"
                         "translation: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ 0., 0., 1. ]\n";
  try {
    loadCameraMount(file);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()).rfind("camera mount '" + file + "': the rotation is not orthonormal", 0), 0u) << e.what();
  }
  std::ofstream(file) << "%YAML:1.0\n---\nformat_version: 1\n";
  try {
    loadCameraMount(file);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), ("camera mount '" + file + "', key 'rotation': expected a 3x3 matrix of doubles").c_str());
  }
  fs::remove(file);
}

}  // namespace
}  // namespace fv
