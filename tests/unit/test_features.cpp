// Blob features: exact area, box, centroid and moments on drawn shapes,
// the noise filter, the dominant flag, coordinates offset to the image.
#include <cstring>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "skills/features/features.hpp"

namespace fv {
namespace {

TEST(Features, RectangleHasExactAreaBoxAndCentroid) {
  cv::Mat mask = cv::Mat::zeros(50, 60, CV_8UC1);
  mask(cv::Rect(10, 5, 20, 30)).setTo(255);
  const std::vector<Blob> blobs = extractBlobs(mask, {1, 0.0});
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_EQ(blobs[0].area, 600);
  EXPECT_EQ(blobs[0].bbox, cv::Rect(10, 5, 20, 30));
  EXPECT_DOUBLE_EQ(blobs[0].centroid.x, 19.5);
  EXPECT_DOUBLE_EQ(blobs[0].centroid.y, 19.5);
  EXPECT_TRUE(blobs[0].dominant);
  // Central moments of a w x h block of unit pixels: mu20 = h w (w^2 - 1) / 12.
  EXPECT_NEAR(blobs[0].moments.mu20, 30.0 * 20 * (20 * 20 - 1) / 12.0, 1e-6);
  EXPECT_NEAR(blobs[0].moments.mu02, 20.0 * 30 * (30 * 30 - 1) / 12.0, 1e-6);
  EXPECT_NEAR(blobs[0].moments.mu11, 0.0, 1e-6);
}

TEST(Features, HuMomentsAreInvariantToShiftAndRotationByQuarterTurns) {
  cv::Mat a = cv::Mat::zeros(80, 80, CV_8UC1), b = a.clone();
  cv::ellipse(a, {30, 40}, {20, 8}, 0, 0, 360, 255, cv::FILLED);
  cv::ellipse(b, {50, 45}, {8, 20}, 0, 0, 360, 255, cv::FILLED);
  const Blob ba = extractBlobs(a, {1, 0.0}).at(0), bb = extractBlobs(b, {1, 0.0}).at(0);
  for (int k = 0; k < 7; ++k) EXPECT_NEAR(ba.hu[k], bb.hu[k], 1e-9 + 1e-6 * std::abs(ba.hu[k])) << k;
  double expected[7];
  cv::HuMoments(cv::moments(a, true), expected);
  for (int k = 0; k < 7; ++k) EXPECT_DOUBLE_EQ(ba.hu[k], expected[k]);
}

TEST(Features, NoiseBlobsAreFilteredAndTheLargestIsDominant) {
  cv::Mat mask = cv::Mat::zeros(100, 100, CV_8UC1);
  mask(cv::Rect(10, 10, 40, 40)).setTo(255);  // 1600
  mask(cv::Rect(60, 60, 15, 15)).setTo(255);  // 225
  mask(cv::Rect(90, 5, 3, 3)).setTo(255);     // 9: noise
  mask(cv::Rect(5, 90, 10, 10)).setTo(255);   // 100: below 10% of 1600
  cv::Mat kept;
  const std::vector<Blob> blobs = extractBlobs(mask, {30, 0.1}, {100, 200}, &kept);
  ASSERT_EQ(blobs.size(), 2u);
  EXPECT_EQ(blobs[0].area, 1600);
  EXPECT_TRUE(blobs[0].dominant);
  EXPECT_EQ(blobs[1].area, 225);
  EXPECT_FALSE(blobs[1].dominant);
  EXPECT_EQ(blobs[0].bbox, cv::Rect(110, 210, 40, 40));  // offset applied
  EXPECT_EQ(cv::countNonZero(kept), 1825);
  EXPECT_EQ(kept.at<uchar>(95, 10), 0);  // dropped blob cleared
}

TEST(Features, ReferenceAreaFromOtherObjectsFiltersSmallObjects) {
  cv::Mat mask = cv::Mat::zeros(40, 40, CV_8UC1);
  mask(cv::Rect(5, 5, 10, 10)).setTo(255);  // 100
  EXPECT_EQ(extractBlobs(mask, {30, 0.1, 2000}).size(), 0u);
  EXPECT_EQ(extractBlobs(mask, {30, 0.1, 900}).size(), 1u);
}

TEST(Features, DiagonalNeighboursAreOneRegion) {
  cv::Mat mask = cv::Mat::zeros(10, 10, CV_8UC1);
  for (int k = 0; k < 8; ++k) mask.at<uchar>(k + 1, k + 1) = 255;
  EXPECT_EQ(extractBlobs(mask, {1, 0.0}).size(), 1u);
}

TEST(Features, RefusesWrongMaskTypeAndFilter) {
  EXPECT_THROW(extractBlobs(cv::Mat(4, 4, CV_32F), {1, 0.0}), InvalidInput);
  EXPECT_THROW(extractBlobs(cv::Mat::zeros(4, 4, CV_8UC1), {0, 0.0}), InvalidInput);
  EXPECT_THROW(extractBlobs(cv::Mat::zeros(4, 4, CV_8UC1), {1, 1.5}), InvalidInput);
}

// labelRegions computes OpenCV's stats itself, from runs of labels, and
// labelRegionsInBox labels a box it is given: both must give exactly what
// cv::connectedComponentsWithStats gives on the mask's bounding box, down to
// the background's row of a mask with no background.
TEST(Features, LabelsAndStatsEqualOpenCvsOnRandomMasks) {
  cv::RNG rng(77);
  for (int trial = 0; trial < 30; ++trial) {
    cv::Mat small(1 + rng.uniform(0, 12), 1 + rng.uniform(0, 12), CV_8UC1), mask;
    rng.fill(small, cv::RNG::UNIFORM, 0, 2);
    cv::resize(small * 255, mask, {small.cols * (1 + trial % 4), small.rows * (1 + trial % 3)}, 0, 0, cv::INTER_NEAREST);
    if (trial == 0) mask.setTo(255);  // no background at all
    if (trial == 1) mask.setTo(0);    // nothing
    SCOPED_TRACE(testing::Message() << "trial " << trial << " " << mask.cols << "x" << mask.rows);
    const cv::Rect box = cv::boundingRect(mask);
    cv::Mat labels, stats, centroids;
    cv::connectedComponentsWithStats(box.empty() ? cv::Mat::zeros(1, 1, CV_8UC1) : mask(box), labels, stats, centroids, 8,
                                     CV_32S);
    for (const Regions& r : {labelRegions(mask), labelRegionsInBox(box.empty() ? cv::Mat() : mask(box), box, mask.size())}) {
      EXPECT_EQ(r.origin, box.tl());
      EXPECT_EQ(r.maskSize, mask.size());
      ASSERT_EQ(r.labels.size(), labels.size());
      EXPECT_EQ(cv::countNonZero(r.labels != labels), 0);
      ASSERT_EQ(r.stats.size(), stats.size());
      EXPECT_EQ(cv::countNonZero(r.stats != stats), 0) << r.stats << "\n" << stats;
    }
  }
}

TEST(Features, RunMomentsEqualOpenCvsOnRandomMasks) {
  // Every field to the bit: cv::moments' floating-point order is part of
  // the segmentation's results (test_segmentation_exact).
  cv::RNG rng(78);
  for (int trial = 0; trial < 40; ++trial) {
    cv::Mat small(1 + rng.uniform(0, 20), 1 + rng.uniform(0, 20), CV_8UC1), mask;
    rng.fill(small, cv::RNG::UNIFORM, 0, 2);
    const int scale = 1 + trial % 17;
    cv::resize(small * 255, mask, {small.cols * scale, small.rows * (1 + trial % 13)}, 0, 0, cv::INTER_NEAREST);
    if (trial == 0) mask.setTo(255);
    SCOPED_TRACE(testing::Message() << "trial " << trial << " " << mask.cols << "x" << mask.rows);
    cv::Mat labels, stats, centroids;
    const int count = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
    for (int k = 1; k < count; ++k) {
      const cv::Rect box(stats.at<int>(k, cv::CC_STAT_LEFT), stats.at<int>(k, cv::CC_STAT_TOP),
                         stats.at<int>(k, cv::CC_STAT_WIDTH), stats.at<int>(k, cv::CC_STAT_HEIGHT));
      const cv::Moments want = cv::moments(labels(box) == k, true);
      const cv::Moments got = momentsOfLabel(labels, k, box);
      EXPECT_EQ(std::memcmp(&want, &got, sizeof want), 0) << "label " << k << " box " << box;
    }
  }
}

}  // namespace
}  // namespace fv
