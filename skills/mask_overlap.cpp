#include "skills/mask_overlap.hpp"

#include <string>

#include <opencv2/core.hpp>

#include "skills/errors.hpp"

namespace fv {
namespace {

std::string describe(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows) + " " + cv::typeToString(m.type());
}

}  // namespace

double intersectionOverUnion(const cv::Mat& a, const cv::Mat& b) {
  if (a.type() != CV_8UC1 || b.type() != CV_8UC1 || a.size() != b.size())
    throw InvalidInput("intersectionOverUnion: expected two CV_8UC1 masks of the same size, got " + describe(a) +
                       " and " + describe(b));
  cv::Mat scratch;
  cv::max(a, b, scratch);  // non-zero where either is: the union, whatever the non-zero values
  const int either = cv::countNonZero(scratch);
  if (either == 0) return 0.0;
  cv::min(a, b, scratch);  // non-zero where both are
  return static_cast<double>(cv::countNonZero(scratch)) / either;
}

}  // namespace fv
