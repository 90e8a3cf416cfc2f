#pragma once
// How a rectangle reads in messages: "574x587 at 225,90" (size first, as
// a person checks it against an image's size).
#include <string>

#include <opencv2/core/types.hpp>

namespace fv {

inline std::string toString(const cv::Rect& r) {
  return std::to_string(r.width) + "x" + std::to_string(r.height) + " at " + std::to_string(r.x) + "," +
         std::to_string(r.y);
}

}  // namespace fv
