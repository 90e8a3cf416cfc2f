#pragma once
// Shared by the tests: where the real sample images are, and small scene
// builders. Real data: Debian's opencv-doc photos, fetched by scripts/setup.
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "base/data_paths.hpp"

namespace fv::test {

using fv::sampleDir;  // $FRIEND_VISION_DATA, else where scripts/setup put them

/// A real opencv-doc image; fails the test (never skips) when it is missing,
/// since scripts/setup must have fetched it.
inline cv::Mat sampleImage(const std::string& name) {
  const std::string path = sampleDir() + "/" + name;
  cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  if (image.empty()) ADD_FAILURE() << "missing sample " << path << ": run scripts/setup";
  return image;
}

inline std::string fixture(const std::string& name) { return std::string(FV_FIXTURE_DIR) + "/" + name; }

/// A BGR colour of the given HSV hue (OpenCV's 0..179), saturation and value.
inline cv::Scalar hsvColour(int hue, int saturation = 220, int value = 200) {
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, saturation, value)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return {double(c[0]), double(c[1]), double(c[2])};
}

/// Share of the non-zero pixels of `a` that are non-zero in `b` too.
inline double coverage(const cv::Mat& a, const cv::Mat& b) {
  const int total = cv::countNonZero(a);
  return total == 0 ? 0.0 : double(cv::countNonZero(a & b)) / total;
}

}  // namespace fv::test
