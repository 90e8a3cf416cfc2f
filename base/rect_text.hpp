#pragma once
// How a rectangle and a size read in messages: "574x587 at 225,90" (size
// first, as a person checks it against an image's size), "1024x768".
#include <string>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

namespace fv {

inline std::string sizeText(long long width, long long height) {
  return std::to_string(width) + "x" + std::to_string(height);
}
inline std::string sizeText(const cv::Size& s) { return sizeText(s.width, s.height); }
inline std::string sizeText(const cv::Mat& m) { return sizeText(m.cols, m.rows); }

inline std::string toString(const cv::Rect& r) {
  return std::to_string(r.width) + "x" + std::to_string(r.height) + " at " + std::to_string(r.x) + "," +
         std::to_string(r.y);
}

}  // namespace fv
