#include "skills/segmentation/mask_overlap.hpp"

#include <opencv2/core.hpp>

#include "base/errors.hpp"
#include "base/image_checks.hpp"

namespace fv {
double intersectionOverUnion(const cv::Mat& a, const cv::Mat& b) {
  requireImage(a, "intersectionOverUnion, first mask", {CV_8UC1}, EmptyImage::allowed);
  requireImage(b, "intersectionOverUnion, second mask", {CV_8UC1}, EmptyImage::allowed);
  if (a.size() != b.size())
    throw InvalidInput("intersectionOverUnion: expected two masks of the same size, got " + describeImage(a) +
                       " and " + describeImage(b));
  cv::Mat scratch;
  cv::max(a, b, scratch);  // non-zero where either is: the union, whatever the non-zero values
  const int either = cv::countNonZero(scratch);
  if (either == 0) return 0.0;
  cv::min(a, b, scratch);  // non-zero where both are
  return static_cast<double>(cv::countNonZero(scratch)) / either;
}

}  // namespace fv
