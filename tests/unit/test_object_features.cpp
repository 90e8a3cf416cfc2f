// Grouping an object's blobs into one physical object, the height from
// the top and bottom bands' own depths, on synthetic masks of known
// geometry; a split object's parts matched in a rendered stereo pair.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "skills/features/object_features.hpp"
#include "skills/segmentation/segmentation.hpp"

namespace fv {
namespace {

const RectifiedGeometry kBumblebee{820.0, 511.5, 383.5, 0.12};

Blob blobAt(const cv::Rect& box) {
  Blob b;
  b.bbox = box;
  b.area = box.area();
  b.centroid = {box.x + 0.5 * (box.width - 1), box.y + 0.5 * (box.height - 1)};
  return b;
}

TEST(Grouping, BottleCutByItsLabelIsOnePhysicalObject) {
  // Above the label, the label gap (56 px for a 59 px wide bottle), below
  // it; a speck of the same colour beside it and a far blob below it.
  const std::vector<Blob> blobs{blobAt({378, 286, 59, 127}), blobAt({378, 470, 42, 47}),
                                blobAt({600, 300, 20, 20}), blobAt({380, 530, 50, 40})};
  const auto members = groupParts(blobs, {96.0, 95.5, 96.0, 60.0});
  ASSERT_EQ(members, (std::vector<std::size_t>{0, 1}));
  const Blob extent = unionOf(blobs, members);
  EXPECT_EQ(extent.bbox, cv::Rect(378, 286, 59, 231));
  EXPECT_EQ(extent.area, blobs[0].area + blobs[1].area);
}

TEST(Grouping, FarGapsOtherColumnsAndUnmeasuredBlobsStayApart) {
  const std::vector<Blob> blobs{blobAt({100, 100, 40, 100}), blobAt({100, 300, 40, 40}),
                                blobAt({150, 210, 40, 40}), blobAt({100, 210, 40, 40})};
  // 100 px below a 40 px wide blob: too far; beside it: other columns;
  // right below it but not found in the right image: unknown depth.
  EXPECT_EQ(groupParts(blobs, {50.0, 50.0, 50.0, std::nullopt}), std::vector<std::size_t>{0});
  // Once the piece between them is known, the far one continues the group.
  EXPECT_EQ(groupParts(blobs, {50.0, 50.0, 50.0, 50.0}), (std::vector<std::size_t>{0, 3, 1}));
  EXPECT_THROW(groupParts(blobs, {50.0}), InvalidInput);
  EXPECT_TRUE(groupParts({}, {}).empty());
}

/// A rectangle whose rows are at depths z(row): each row is drawn in the
/// right mask shifted by its own disparity, as a slanted object's would be.
void drawSlanted(cv::Mat& left, cv::Mat& right, const cv::Rect& box, double zTop, double zBottom) {
  cv::rectangle(left, box, 255, cv::FILLED);
  for (int y = box.y; y < box.br().y; ++y) {
    const double t = (y - box.y) / double(box.height - 1);
    const double d = kBumblebee.focalPx * kBumblebee.baseline / (zTop + t * (zBottom - zTop));
    const int shift = static_cast<int>(std::lround(d));
    cv::line(right, {box.x - shift, y}, {box.br().x - 1 - shift, y}, 255);
  }
}

TEST(Bands, TopAndBottomAreTriangulatedWithTheirOwnDepths) {
  cv::Mat left = cv::Mat::zeros(768, 1024, CV_8UC1), right = left.clone();
  const cv::Rect box(500, 420, 70, 130);
  drawSlanted(left, right, box, 0.95, 0.80);  // top further away: seen from above
  const auto m = measureBlob(left, blobAt(box), right, kBumblebee);
  ASSERT_TRUE(m.has_value());
  EXPECT_NEAR(m->topDisparity, 820 * 0.12 / 0.95, 1.0);
  EXPECT_NEAR(m->bottomDisparity, 820 * 0.12 / 0.80, 1.0);
  EXPECT_GT(m->top.z(), m->bottom.z());
  // The truth: the edges' Y at their own depths.
  const double yTop = (box.y - 0.5 - 383.5) * 0.95 / 820, yBottom = (box.br().y - 0.5 - 383.5) * 0.80 / 820;
  EXPECT_NEAR(m->height, yBottom - yTop, 0.02 * (yBottom - yTop));
  // The box height at the centroid's depth is far off: what the bands fix.
  EXPECT_GT(std::abs(box.height * m->position.z() / 820 - (yBottom - yTop)), 0.05 * (yBottom - yTop));
  EXPECT_GT(m->heightUncertainty, 0.0);
  EXPECT_LT(m->heightUncertainty, 0.01);
}

TEST(Bands, UprightObjectKeepsItsHeight) {
  cv::Mat left = cv::Mat::zeros(768, 1024, CV_8UC1), right = left.clone();
  const cv::Rect box(400, 200, 60, 200);
  drawSlanted(left, right, box, 1.0, 1.0);
  const auto m = measureBlob(left, blobAt(box), right, kBumblebee);
  ASSERT_TRUE(m.has_value());
  EXPECT_NEAR(m->topDisparity, m->bottomDisparity, 0.5);
  EXPECT_NEAR(m->height, 200 * 1.0 / 820, 0.01 * 200 / 820);
}

/// A red box and a brown one (the same hue, 0: G = B) at their own
/// disparities, each with a grey texture of its own surface, which the right
/// image sees shifted by its disparity. The brown's brightness straddles the
/// achromatic intensity limit (HSI intensity 30 +- the texture), as the
/// brown candies of smarties.png do: the red object holds half of its
/// pixels, and rule 7 splits it off.
struct SplitPair {
  cv::Mat left, right;
  cv::Rect red{100, 120, 120, 160}, brown{300, 120, 120, 160};
  int redDisparity = 40, brownDisparity = 24;
};

SplitPair splitPair() {
  SplitPair p;
  p.left = cv::Mat(400, 640, CV_8UC3, cv::Scalar(200, 200, 200));
  p.right = p.left.clone();
  cv::RNG rng(17);
  const auto paint = [&](const cv::Rect& box, int d, int red, int other) {
    for (int y = box.y; y < box.br().y; ++y)
      for (int x = box.x; x < box.br().x; ++x) {
        const int grain = rng.uniform(-8, 9);
        const cv::Vec3b c(cv::saturate_cast<uchar>(other + grain), cv::saturate_cast<uchar>(other + grain),
                          cv::saturate_cast<uchar>(red + grain));
        p.left.at<cv::Vec3b>(y, x) = c;
        p.right.at<cv::Vec3b>(y, x - d) = c;
      }
  };
  paint(p.red, p.redDisparity, 220, 30);
  paint(p.brown, p.brownDisparity, 70, 10);
  return p;
}

TEST(SplitObjects, EachPartIsMatchedInTheRightImageWithItsOwnPixels) {
  // By hue alone the brown's right mask is the red's too: the red box's
  // outline would match the brown's 240 px off (left 300, right 60).
  const SplitPair p = splitPair();
  const RectifiedGeometry geometry{820.0, 319.5, 199.5, 0.12};
  const cv::Rect roi({0, 0}, p.left.size());
  const Segmentation seg = segment(p.left, roi);
  ASSERT_EQ(seg.objects.size(), 2u);
  EXPECT_EQ(seg.objects[0].colour, "red");
  EXPECT_EQ(seg.objects[1].colour, "brown");
  EXPECT_EQ(seg.objects[0].interval, seg.objects[1].interval);
  const cv::Rect band = rightBandFor(roi);
  const std::vector<ObjectFeatures> features = stereoFeatures(seg, p.left, p.right(band), band, geometry);
  ASSERT_EQ(features.size(), 2u);
  const int truth[] = {p.redDisparity, p.brownDisparity};
  const cv::Rect boxes[] = {p.red, p.brown};
  for (std::size_t k = 0; k < 2; ++k) {
    SCOPED_TRACE(features[k].colour);
    ASSERT_TRUE(features[k].metric.has_value());
    EXPECT_NEAR(features[k].metric->disparity, truth[k], 1.0);
    EXPECT_NEAR(features[k].metric->outlineDisparity, truth[k], 1.0);
    EXPECT_NEAR(features[k].metric->position.z(), 820.0 * 0.12 / truth[k], 0.03 * 820.0 * 0.12 / truth[k]);
    EXPECT_EQ((features[k].metric->rightBox & (boxes[k] - cv::Point(truth[k], 0))).area(),
              features[k].metric->rightBox.area());  // inside its own box in the right image
  }
}

TEST(SplitObjects, TheCutBetweenTwoPartsRefusesMasksOfAnotherSize) {
  const cv::Mat levels(10, 10, CV_8UC1, cv::Scalar(50));
  EXPECT_THROW(brightnessCut(levels, cv::Mat::zeros(10, 9, CV_8UC1), cv::Mat::zeros(10, 10, CV_8UC1)), InvalidInput);
  cv::Mat dark = cv::Mat::zeros(10, 10, CV_8UC1), light = dark.clone();
  dark(cv::Rect(0, 0, 5, 10)).setTo(255);
  light(cv::Rect(5, 0, 5, 10)).setTo(255);
  cv::Mat two = levels.clone();
  two(cv::Rect(5, 0, 5, 10)).setTo(150);
  EXPECT_EQ(brightnessCut(two, dark, light), 100);  // the middle of 51..150, where both are told apart
}

}  // namespace
}  // namespace fv
