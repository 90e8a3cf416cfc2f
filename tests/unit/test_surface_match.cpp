// The surface disparity of an object from its texture inside its mask
// (skills/stereo/surface_match.hpp), on pairs made here whose every
// pixel's disparity is known: a textured object in front of a textured
// background, a plain one, an object whose texture is unevenly spread, and
// measureBlob placing an object by its surface where its outline is behind.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "skills/stereo/stereo.hpp"
#include "skills/stereo/surface_match.hpp"

namespace fv {
namespace {

const cv::Size kSize(400, 200);

/// Random grey texture, blurred so that a 7 px block varies smoothly.
cv::Mat texture(int seed, double sigma = 40.0) {
  cv::Mat noise(kSize, CV_32F);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 128.0, sigma);
  cv::GaussianBlur(noise, noise, {0, 0}, 1.2);
  cv::Mat out;
  noise.convertTo(out, CV_8U);
  return out;
}

/// The right image of `left` when the pixels of `near` (a mask) are at
/// disparity `dNear` and all others at `dFar`: each left pixel moves left
/// by its own disparity, the nearer drawn last (it hides what is behind).
cv::Mat rightOf(const cv::Mat& left, const cv::Mat& near, int dNear, int dFar) {
  cv::Mat right(left.size(), CV_8U, cv::Scalar(128));
  for (bool drawNear : {false, true})
    for (int y = 0; y < left.rows; ++y)
      for (int x = 0; x < left.cols; ++x) {
        if ((near.at<std::uint8_t>(y, x) != 0) != drawNear) continue;
        const int to = x - (drawNear ? dNear : dFar);
        if (to >= 0) right.at<std::uint8_t>(y, to) = left.at<std::uint8_t>(y, x);
      }
  return right;
}

cv::Mat maskOf(const cv::Rect& box) {
  cv::Mat mask = cv::Mat::zeros(kSize, CV_8UC1);
  mask(box).setTo(255);
  return mask;
}

TEST(SurfaceMatch, ATexturedObjectInFrontOfATexturedWallIsAtItsOwnDisparity) {
  const cv::Rect box(150, 50, 120, 100);
  const cv::Mat mask = maskOf(box);
  cv::Mat left = texture(1);
  texture(2).copyTo(left, mask);
  const cv::Mat right = rightOf(left, mask, 31, 12);
  const auto s = matchSurface(left, right, mask, box, 5, 45);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->disparity, 31.0, 0.1);
  EXPECT_LT(s->spread, 0.2);
  // Every sampled interior pixel is textured and has its one true match.
  EXPECT_GT(s->points, 0.9 * s->interior);
  // Half the rows, the block's 3 px inside each side: (120-6) x (100-6) / 2.
  EXPECT_EQ(s->interior, 114 * 47);
}

TEST(SurfaceMatch, APlainObjectHasNoSurfaceToMatch) {
  const cv::Rect box(150, 50, 120, 100);
  const cv::Mat mask = maskOf(box);
  cv::Mat left = texture(1);
  left(box).setTo(90);
  const cv::Mat right = rightOf(left, mask, 31, 12);
  EXPECT_FALSE(matchSurface(left, right, mask, box, 5, 45).has_value());
}

TEST(SurfaceMatch, TheMedianWeighsEachMatchByTheMaskAreaItStandsFor) {
  // Three quarters of the object at 20 px, textured only in small patches;
  // its last quarter at 30 px, textured everywhere. Most kept matches are
  // at 30, but most of the object is at 20: the pot's front is more
  // textured than its sides, and the truth is a median over the mask.
  const cv::Rect box(50, 50, 300, 100), farPart(50, 50, 225, 100), nearPart(275, 50, 75, 100);
  const cv::Mat mask = maskOf(box);
  cv::Mat left(kSize, CV_8U, cv::Scalar(100));
  const cv::Mat rich = texture(3);
  rich(nearPart).copyTo(left(nearPart));
  for (int y = farPart.y + 10; y + 8 <= farPart.br().y; y += 40)
    for (int x = farPart.x + 10; x + 8 <= farPart.br().x - 10; x += 40) rich(cv::Rect(x, y, 8, 8)).copyTo(left(cv::Rect(x, y, 8, 8)));
  const cv::Mat right = rightOf(left, maskOf(nearPart), 30, 20);
  const auto s = matchSurface(left, right, mask, box, 10, 40);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->disparity, 20.0, 0.5);
  // The plain median of the matches would be 30: more of them are there.
  SurfaceMatchOptions anyShare;
  anyShare.minShare = 0.0;
  const auto nearOnly = matchSurface(left, right, mask, nearPart, 10, 40, anyShare);
  const auto farOnly = matchSurface(left, right, mask, farPart, 10, 40, anyShare);
  ASSERT_TRUE(nearOnly && farOnly);
  EXPECT_GT(nearOnly->points, farOnly->points);
}

TEST(SurfaceMatch, MeasureBlobPlacesTheSurfaceWhereTheOutlineIsBehindIt) {
  // The object's mask moves by 24 px (its silhouette), its texture by 30
  // (its front): a round object seen from the front.
  const RectifiedGeometry g{820.0, 199.5, 99.5, 0.12};
  const cv::Rect box(150, 50, 120, 100);
  const cv::Mat leftMask = maskOf(box), rightMask = maskOf(box - cv::Point(24, 0));
  cv::Mat left = texture(1);
  texture(2).copyTo(left, leftMask);
  const cv::Mat right = rightOf(left, leftMask, 30, 12);
  Blob blob;
  blob.bbox = box;
  blob.area = box.area();
  blob.centroid = {box.x + 59.5, box.y + 49.5};
  const auto outline = measureBlob(leftMask, blob, rightMask, g);
  const auto surface = measureBlob(leftMask, blob, rightMask, g, {}, GreyPair{left, right});
  ASSERT_TRUE(outline && surface);
  EXPECT_NEAR(outline->disparity, 24.0, 0.01);
  EXPECT_EQ(outline->surfacePoints, 0);
  EXPECT_NEAR(surface->outlineDisparity, 24.0, 0.01);
  EXPECT_NEAR(surface->disparity, 30.0, 0.1);
  EXPECT_GT(surface->surfacePoints, 1000);
  EXPECT_NEAR(surface->position.z(), 820.0 * 0.12 / surface->disparity, 1e-6);
  // The box's width is the silhouette's, at the outline's depth.
  EXPECT_DOUBLE_EQ(surface->width, outline->width);
}

TEST(SurfaceMatch, RefusesImagesThatDoNotFitTheMaskAndAnEvenBlock) {
  const cv::Rect box(150, 50, 120, 100);
  const cv::Mat mask = maskOf(box), grey = texture(1);
  try {
    matchSurface(grey, cv::Mat(100, 100, CV_8UC1, cv::Scalar(0)), mask, box, 5, 45);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "right grey image is 100x100 but the mask 400x200");
  }
  EXPECT_THROW(matchSurface(grey, cv::Mat(kSize, CV_8UC3), mask, box, 5, 45), InvalidInput);
  SurfaceMatchOptions even;
  even.block = 6;
  try {
    matchSurface(grey, grey, mask, box, 5, 45, even);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("an odd block of 3 px or more"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fv
