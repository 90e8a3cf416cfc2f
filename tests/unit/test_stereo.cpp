// Stereo triangulation and the metric features of a blob, against
// synthetic ground truth made with the same pinhole geometry.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "skills/stereo/stereo.hpp"

namespace fv {
namespace {

// Bumblebee2-like: 1024x768, f = 820 px, B = 0.12 m.
const RectifiedGeometry kBumblebee{820.0, 511.5, 383.5, 0.12};

cv::Point2d project(const RectifiedGeometry& g, const Eigen::Vector3d& p, double cameraX) {
  return {g.cx + g.focalPx * (p.x() - cameraX) / p.z(), g.cy + g.focalPx * p.y() / p.z()};
}

TEST(Stereo, TriangulationInvertsProjection) {
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.1, -0.2, 0.8), Eigen::Vector3d(-0.3, 0.05, 1.2),
                                  Eigen::Vector3d(0.0, 0.0, 0.6)}) {
    const Eigen::Vector3d back =
        triangulate(kBumblebee, project(kBumblebee, p, 0.0), project(kBumblebee, p, kBumblebee.baseline));
    EXPECT_NEAR((back - p).norm(), 0.0, 1e-9) << p.transpose();
  }
}

/// A box-shaped object of height h and width w metres, centred at `centre`,
/// drawn into both masks as its image would be.
void drawBox(cv::Mat& left, cv::Mat& right, const Eigen::Vector3d& centre, double w, double h) {
  for (auto [mask, cameraX] : {std::pair<cv::Mat*, double>{&left, 0.0}, {&right, kBumblebee.baseline}}) {
    const cv::Point2d a = project(kBumblebee, centre + Eigen::Vector3d(-w / 2, -h / 2, 0), cameraX);
    const cv::Point2d b = project(kBumblebee, centre + Eigen::Vector3d(w / 2, h / 2, 0), cameraX);
    cv::rectangle(*mask, cv::Point(std::lround(a.x), std::lround(a.y)),
                  cv::Point(std::lround(b.x) - 1, std::lround(b.y) - 1), 255, cv::FILLED);
  }
}

Blob dominantBlob(const cv::Mat& mask) { return extractBlobs(mask, {1, 0.0}).at(0); }

TEST(Stereo, BottleAtEachWorkingDistanceIsMeasuredWithinOnePercent) {
  for (double z : {0.6, 0.8, 1.0, 1.2}) {
    cv::Mat left = cv::Mat::zeros(768, 1024, CV_8UC1), right = left.clone();
    const Eigen::Vector3d centre(0.05, 0.02, z);
    drawBox(left, right, centre, 0.07, 0.28);  // the paper's green bottle: 28 cm
    const Blob blob = dominantBlob(left);
    const auto m = measureBlob(left, blob, right, kBumblebee);
    ASSERT_TRUE(m.has_value()) << z;
    EXPECT_NEAR(m->disparity, 820.0 * 0.12 / z, 0.6) << z;
    EXPECT_NEAR(m->position.z(), z, 0.01 * z) << z;
    EXPECT_NEAR(m->position.x(), centre.x(), 0.005) << z;
    EXPECT_NEAR(m->position.y(), centre.y(), 0.005) << z;
    EXPECT_NEAR(m->height, 0.28, 0.01 * 0.28) << z;
    EXPECT_NEAR(m->width, 0.07, 0.03 * 0.07) << z;
    EXPECT_GT(m->overlap, 0.9);
    // dZ = Z^2 dd / (f B) with dd = 0.5 px
    EXPECT_NEAR(m->depthUncertainty, z * z * 0.5 / (820.0 * 0.12), 1e-3 * z);
    EXPECT_EQ(m->rightBox.height, blob.bbox.height);
  }
}

TEST(Stereo, TheRightBlobIsFoundAmongOthersOnTheSameRows) {
  cv::Mat left = cv::Mat::zeros(768, 1024, CV_8UC1), right = left.clone();
  drawBox(left, right, {0.0, 0.0, 0.9}, 0.08, 0.126);  // the glass
  // Another object of the same colour on the same rows, at a disparity in
  // range (about 250 px), in the right image only: not the match.
  cv::rectangle(right, cv::Rect(230, 330, 40, 100), 255, cv::FILLED);
  const auto m = measureBlob(left, dominantBlob(left), right, kBumblebee);
  ASSERT_TRUE(m.has_value());
  EXPECT_NEAR(m->position.z(), 0.9, 0.01);
}

/// An upright cylinder (a glass: radius r, height h, axis through `centre`)
/// drawn into both masks: a convex solid, so its silhouette is the convex
/// hull of its two rims' images.
void drawCylinder(cv::Mat& left, cv::Mat& right, const Eigen::Vector3d& centre, double r, double h) {
  constexpr int kShift = 8;  // sub-pixel vertices, as a renderer's edges
  for (auto [mask, cameraX] : {std::pair<cv::Mat*, double>{&left, 0.0}, {&right, kBumblebee.baseline}}) {
    std::vector<cv::Point> rims;
    for (double y : {centre.y() - h / 2, centre.y() + h / 2})
      for (int k = 0; k < 720; ++k) {
        const double t = k * M_PI / 360;
        const cv::Point2d p =
            project(kBumblebee, {centre.x() + r * std::cos(t), y, centre.z() + r * std::sin(t)}, cameraX);
        rims.emplace_back(std::lround(p.x * (1 << kShift)), std::lround(p.y * (1 << kShift)));
      }
    std::vector<cv::Point> hull;
    cv::convexHull(rims, hull);
    cv::fillConvexPoly(*mask, hull, 255, cv::LINE_8, kShift);
  }
}

TEST(Stereo, AGlassSeenFromAboveKeepsItsHeight) {
  // Looking down on a glass, the top of its outline is the far half of its
  // top rim and the bottom the near half of its bottom rim: the box height
  // at one depth, or the box edges at their bands' depths, overestimate it
  // (the tray's glass: 15 % and 5 %). Each row of a rim's cap ends on the
  // rim, at a depth its disparity measures.
  for (double z : {0.6, 0.8, 1.0, 1.2})
    for (double below : {0.05, 0.12, 0.19}) {  // the glass's middle under the camera, m
      cv::Mat left = cv::Mat::zeros(768, 1024, CV_8UC1), right = left.clone();
      drawCylinder(left, right, {-0.1, below, z}, 0.036, 0.126);
      const Blob blob = dominantBlob(left);
      const auto m = measureBlob(left, blob, right, kBumblebee);
      ASSERT_TRUE(m.has_value()) << z << " " << below;
      EXPECT_NEAR(m->height, 0.126, 0.02 * 0.126) << z << " " << below;
      // The bottom is the near rim: nearer than the axis by most of r.
      EXPECT_LT(m->bottom.z(), z - 0.5 * 0.036) << z << " " << below;
      // Its top rim well below the camera: the top is the far rim, deeper
      // than the axis. (At 0.05 the rim is 1.3 cm above the camera, seen
      // edge on: its depth hardly matters, Y being near 0.)
      if (below > 0.1) {
        EXPECT_GT(m->top.z(), z) << z << " " << below;
      }
    }
}

TEST(Stereo, NoMatchIsNoMeasurement) {
  cv::Mat left = cv::Mat::zeros(200, 300, CV_8UC1), right = left.clone();
  cv::rectangle(left, cv::Rect(150, 50, 30, 60), 255, cv::FILLED);
  EXPECT_FALSE(measureBlob(left, dominantBlob(left), right, kBumblebee).has_value());
}

TEST(Stereo, RefusesMasksThatDisagreeAndBadGeometry) {
  cv::Mat left = cv::Mat::zeros(200, 300, CV_8UC1);
  cv::rectangle(left, cv::Rect(150, 50, 30, 60), 255, cv::FILLED);
  const Blob blob = dominantBlob(left);
  try {
    measureBlob(left, blob, cv::Mat::zeros(200, 301, CV_8UC1), kBumblebee);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "left and right masks differ in size: 300x200 and 301x200");
  }
  EXPECT_THROW(measureBlob(left, blob, cv::Mat::zeros(200, 300, CV_8UC3), kBumblebee), InvalidInput);
  EXPECT_THROW(measureBlob(left, blob, left, RectifiedGeometry{0, 0, 0, 0.12}), InvalidInput);
  Blob outside = blob;
  outside.bbox.x = 290;
  EXPECT_THROW(measureBlob(left, outside, left, kBumblebee), InvalidInput);
}

}  // namespace
}  // namespace fv
