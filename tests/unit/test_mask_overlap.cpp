// The one IoU of two masks (skills/segmentation/mask_overlap.hpp).
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "skills/segmentation/mask_overlap.hpp"

namespace fv {
namespace {

cv::Mat maskWith(const cv::Rect& r, int value = 255, cv::Size size = {100, 80}) {
  cv::Mat m = cv::Mat::zeros(size, CV_8UC1);
  cv::rectangle(m, r, cv::Scalar(value), cv::FILLED);
  return m;
}

TEST(MaskOverlap, IsTheSharedAreaOverTheCombinedArea) {
  // 20x10 and 20x10 sharing a 10x10 square: 100 / (200 + 200 - 100).
  EXPECT_DOUBLE_EQ(intersectionOverUnion(maskWith({10, 10, 20, 10}), maskWith({20, 10, 20, 10})), 100.0 / 300.0);
  EXPECT_DOUBLE_EQ(intersectionOverUnion(maskWith({10, 10, 20, 10}), maskWith({10, 10, 20, 10})), 1.0);
  EXPECT_DOUBLE_EQ(intersectionOverUnion(maskWith({0, 0, 10, 10}), maskWith({50, 50, 10, 10})), 0.0);
}

TEST(MaskOverlap, AnyNonZeroValueIsInside) {
  // 1 and 2 share no bit; they are still the same pixels.
  EXPECT_DOUBLE_EQ(intersectionOverUnion(maskWith({10, 10, 20, 10}, 1), maskWith({10, 10, 20, 10}, 2)), 1.0);
}

TEST(MaskOverlap, EmptyMasksMatchNothing) {
  const cv::Mat empty = cv::Mat::zeros(80, 100, CV_8UC1);
  EXPECT_EQ(intersectionOverUnion(empty, empty), 0.0);
  EXPECT_EQ(intersectionOverUnion(empty, maskWith({10, 10, 20, 10})), 0.0);
  EXPECT_EQ(intersectionOverUnion(maskWith({10, 10, 20, 10}), empty), 0.0);
  EXPECT_EQ(intersectionOverUnion(cv::Mat(0, 0, CV_8UC1), cv::Mat(0, 0, CV_8UC1)), 0.0);
}

std::string messageOf(const cv::Mat& a, const cv::Mat& b) {
  try {
    intersectionOverUnion(a, b);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InvalidInput";
  return {};
}

TEST(MaskOverlap, MasksOfDifferentSizesAreRefusedSayingBoth) {
  const std::string message = messageOf(maskWith({0, 0, 5, 5}), maskWith({0, 0, 5, 5}, 255, {64, 48}));
  EXPECT_NE(message.find("same size"), std::string::npos) << message;
  EXPECT_NE(message.find("100x80 CV_8UC1"), std::string::npos) << message;
  EXPECT_NE(message.find("64x48 CV_8UC1"), std::string::npos) << message;
}

TEST(MaskOverlap, ANonMaskIsRefusedSayingItsType) {
  const cv::Mat colour(80, 100, CV_8UC3, cv::Scalar::all(255));
  const std::string message = messageOf(maskWith({0, 0, 5, 5}), colour);
  EXPECT_NE(message.find("CV_8UC1"), std::string::npos) << message;
  EXPECT_NE(message.find("100x80 CV_8UC3"), std::string::npos) << message;
  EXPECT_THROW(intersectionOverUnion(cv::Mat(80, 100, CV_32FC1, cv::Scalar(1)), maskWith({0, 0, 5, 5})),
               InvalidInput);
}

}  // namespace
}  // namespace fv
