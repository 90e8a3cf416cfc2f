// SyntheticStereoSource: a StereoSource over a rendered scene.
#include <gtest/gtest.h>

#include "base/errors.hpp"
#include "camera/calibration.hpp"
#include "camera/simulator/synthetic_source.hpp"

namespace fv {
namespace {

TEST(SyntheticSource, GrabsTheRenderedPairRectifiedWithItsCalibration) {
  SyntheticStereoSource source("library", "dim");
  EXPECT_FALSE(source.isOpen());
  EXPECT_THROW(source.grab(), InvalidInput);
  source.open();
  ASSERT_TRUE(source.isOpen());
  const StereoFrame a = source.grab();
  const StereoFrame b = source.grab();
  EXPECT_EQ(a.sequence, 0u);
  EXPECT_EQ(b.sequence, 1u);
  EXPECT_EQ(a.left.size(), cv::Size(1024, 768));
  EXPECT_TRUE(a.rectified);
  ASSERT_TRUE(a.calibration);
  EXPECT_EQ(a.calibrationId, "synthetic-bumblebee2-1024x768");
  EXPECT_EQ(a.calibration->id, a.calibrationId);
  EXPECT_EQ(cv::norm(a.left, source.rendered().left, cv::NORM_L1), 0);
  EXPECT_NE(a.left.data, b.left.data) << "each frame owns its pixels";
  EXPECT_LE(a.stamp, b.stamp);
  EXPECT_EQ(source.description(), "synthetic scene 'library', lighting 'dim'");
  EXPECT_EQ(source.rendered().truth.lighting, "dim");
  source.close();
  source.close();
  EXPECT_FALSE(source.isOpen());
}

TEST(SyntheticSource, UnknownNamesFailAtConstruction) {
  EXPECT_THROW(SyntheticStereoSource("garage"), InvalidInput);
  EXPECT_THROW(SyntheticStereoSource("fridge", "disco"), InvalidInput);
}

TEST(SyntheticSource, CalibrationSurvivesTheYamlRoundTrip) {
  const StereoCalibration c = syntheticCalibration();
  const std::string path = ::testing::TempDir() + "/fv-synthetic-calibration.yml";
  saveCalibration(c, path);
  const StereoCalibration back = loadCalibration(path);
  EXPECT_EQ(back.id, c.id);
  EXPECT_EQ(cv::norm(back.Q, c.Q), 0);
  EXPECT_EQ(cv::norm(back.P2, c.P2), 0);
}

}  // namespace
}  // namespace fv
