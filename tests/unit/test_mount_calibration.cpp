// calibrate-mount against a known mount: chessboard views drawn exactly
// (the board's plane through its homography into a rectified camera, with
// sensor noise) at gripper poses that a known mount and a known grip
// explain. The mount comes back within 1 mm and 0.1 degree with a small
// residual; a set of poses that cannot tell it is refused with the reason.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "camera/mount_calibration.hpp"
#include "mount_views.hpp"

namespace fv {
namespace {

using namespace test::mount_views;

double angleBetween(const cv::Matx33d& a, const cv::Matx33d& b) {
  cv::Vec3d v;
  cv::Rodrigues(a.t() * b, v);
  return cv::norm(v) * 180 / CV_PI;
}

TEST(MountCalibration, RenderedViewsOfAKnownMountGiveItWithinAMillimetreAndATenthOfADegree) {
  const MountCalibration c = calibrateMount(goodViews(), kBoard, kF, kCx, kCy);
  EXPECT_EQ(c.viewsUsed, 8);
  EXPECT_TRUE(c.skipped.empty());
  EXPECT_LT(cv::norm(c.mount.translation - trueMount().translation), 0.001);
  EXPECT_LT(angleBetween(c.mount.rotation, trueMount().rotation), 0.1);
  EXPECT_LT(c.reprojectionRms, 0.5);
  EXPECT_LT(c.boardSpreadMetres, 0.003);  // one view's own pose (solvePnP) against the fitted grip
  EXPECT_LT(c.boardSpreadDegrees, 0.5);
  RecordProperty("translation_error_mm", std::to_string(1000 * cv::norm(c.mount.translation - trueMount().translation)));
  RecordProperty("rotation_error_deg", std::to_string(angleBetween(c.mount.rotation, trueMount().rotation)));
  RecordProperty("rms_px", std::to_string(c.reprojectionRms));
  EXPECT_NO_THROW(requireRigid(c.mount, "the calibrated mount"));
}

TEST(MountCalibration, TurnsAboutOneAxisOnlyAreRefusedWithTheReason) {
  cv::RNG rng(3);
  std::vector<MountView> views;
  for (int i = 0; i < 5; ++i) views.push_back(viewAt({turn({0, 1, 0}, -20 + 10 * i), {-0.05, 0, 0.75}}, i, rng));
  try {
    calibrateMount(views, kBoard, kF, kCx, kCy);
    FAIL() << "a set turning about one axis was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("about one axis"), std::string::npos) << e.what();
  }
}

TEST(MountCalibration, ABoardThatOnlyMovesAndViewsWithoutTheBoardAreRefused) {
  cv::RNG rng(5);
  std::vector<MountView> moving;
  for (int i = 0; i < 4; ++i) moving.push_back(viewAt({turn({1, 0, 0}, 10), {-0.1 + 0.05 * i, 0, 0.75}}, i, rng));
  try {
    calibrateMount(moving, kBoard, kF, kCx, kCy);
    FAIL() << "a set that does not turn was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("hardly turns"), std::string::npos) << e.what();
  }
  std::vector<MountView> blank = goodViews();
  for (std::size_t i = 2; i < blank.size(); ++i) blank[i].image = cv::Mat(768, 1024, CV_8UC1, cv::Scalar(128));
  try {
    calibrateMount(blank, kBoard, kF, kCx, kCy);
    FAIL() << "two views were enough";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "calibrate-mount: the board was found in 2 of 8 views, fewer than 3");
  }
}

TEST(MountCalibration, AGripperPoseThatIsNotARotationIsRefusedByName) {
  std::vector<MountView> views = goodViews();
  views[3].gripperRotation = views[3].gripperRotation * 2.0;
  try {
    calibrateMount(views, kBoard, kF, kCx, kCy);
    FAIL() << "a scaled rotation was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("the gripper pose of view 3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fv
