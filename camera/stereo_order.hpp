#pragma once
// Is the "left" image really the left camera's? Bumblebee documentation and
// drivers disagree on which deinterlaced half is which, so friend-vision
// checks from the images: for points in front of a horizontal rig,
// x_left - x_right > 0.
#include <opencv2/core.hpp>

namespace fv {

struct StereoOrderCheck {
  double medianDisparity = 0.0;  ///< median x_left - x_right of the matches, px
  int matches = 0;               ///< feature matches on (nearly) one row
  bool decided = false;          ///< enough matches to say anything
  bool leftIsLeft = false;       ///< decided and medianDisparity > 0
};

/// Matches ORB features between the two images (ratio test, rows within
/// 2 % of the height, as in a raw or rectified horizontal pair) and looks at
/// the sign of their median disparity. Needs textured scenes; decided is
/// false with fewer than 20 matches. InvalidInput unless both are non-empty
/// 8-bit images of one size.
StereoOrderCheck checkStereoOrder(const cv::Mat& left, const cv::Mat& right);

}  // namespace fv
