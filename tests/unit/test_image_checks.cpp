// The one image-type check (base/image_checks.hpp) and its message.
#include <string>

#include <gtest/gtest.h>

#include "base/errors.hpp"
#include "base/image_checks.hpp"

namespace fv {
namespace {

std::string refusal(const cv::Mat& image, std::initializer_list<int> types, EmptyImage empty = EmptyImage::refused) {
  try {
    requireImage(image, "left frame", types, empty);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "accepted";
}

TEST(ImageChecks, TheMessageSaysWhatWasExpectedAndWhatCame) {
  EXPECT_EQ(refusal(cv::Mat(480, 640, CV_32FC1), {CV_8UC3}),
            "left frame: expected an 8-bit BGR image (CV_8UC3), got 640x480 CV_32FC1");
  EXPECT_EQ(refusal(cv::Mat(4, 6, CV_16UC3), {CV_8UC1, CV_8UC3}),
            "left frame: expected an 8-bit grey or BGR image (CV_8UC1 or CV_8UC3), got 6x4 CV_16UC3");
  EXPECT_EQ(refusal(cv::Mat(4, 6, CV_8UC2), {CV_8UC1, CV_8UC3, CV_8UC4}),
            "left frame: expected an 8-bit grey, BGR or BGRA image (CV_8UC1, CV_8UC3 or CV_8UC4), got 6x4 CV_8UC2");
  EXPECT_EQ(refusal(cv::Mat(4, 6, CV_8UC3), {CV_8UC2, CV_16UC1}),
            "left frame: expected a CV_8UC2 or CV_16UC1 image, got 6x4 CV_8UC3");
}

TEST(ImageChecks, AnAcceptedTypePasses) {
  EXPECT_EQ(refusal(cv::Mat(4, 6, CV_8UC3), {CV_8UC3}), "accepted");
  EXPECT_EQ(refusal(cv::Mat(4, 6, CV_8UC1), {CV_8UC3, CV_8UC1}), "accepted");
}

TEST(ImageChecks, AnEmptyImageIsRefusedUnlessAllowed) {
  EXPECT_EQ(refusal(cv::Mat(), {CV_8UC3}), "left frame: expected an 8-bit BGR image (CV_8UC3), got an empty image");
  EXPECT_EQ(refusal(cv::Mat(), {CV_8UC1}, EmptyImage::allowed), "accepted");
  EXPECT_EQ(describeImage(cv::Mat()), "an empty image");
}

}  // namespace
}  // namespace fv
