#pragma once
// DefineROI from one pixel of the object (the paper's section 2.2.1: the
// user clicks the object on the HMI). The paper stops at a window around
// the pixel; roiFromPixel goes on and adapts the window in closed loop to
// the object segmented around the pixel, which the paper leaves open.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "skills/segmentation/segmentation.hpp"

namespace fv {

/// A side x side window centred on `pixel`, clipped to the image.
/// InvalidInput when the pixel is outside the image or side < 3.
cv::Rect pixelWindow(const cv::Point& pixel, const cv::Size& imageSize, int side);

struct PixelRoiOptions {
  int initialSide = 48;   ///< px; the first window, about a small object's size
  int margin = 8;         ///< px of background the ROI keeps around the object
  int maxIterations = 8;  ///< segmentations at most
  /// A click this close to an object (px) still picks it: a click on its
  /// rim, just off the segmented pixels.
  int clickTolerance = 3;
  /// px: regions of one colour joined by a neck narrower than this are
  /// separate objects (candies side by side); 0 or 1 keeps them joined.
  int neck = 7;
  SegmentationOptions segmentation;  ///< robust mode by default
};

/// Why the closed loop stopped.
enum class PixelRoiStop {
  Enclosed,    ///< the object lies inside the window with the margin, and the window is tight
  ImageLimit,  ///< the object reaches the image's border: the window cannot grow there
  Iterations,  ///< maxIterations segmentations done
};
const char* toString(PixelRoiStop stop);

struct PixelRoi {
  cv::Rect roi;        ///< the object plus the margin, clipped (after Iterations: the last proposed window)
  cv::Rect objectBox;  ///< the clicked object's region (holes filled) in the last window
  std::string colour;  ///< its colour name
  HueInterval interval;
  int iterations = 0;  ///< segmentations run
  PixelRoiStop stop = PixelRoiStop::Enclosed;
  std::vector<cv::Rect> windows;  ///< every window segmented, first to last
};

/// The ROI of the object under `pixel` of an 8-bit BGR image:
///  1. segment the window (fv::segment) and take the region holding the
///     pixel (holes filled: a highlight inside a candy is still the candy;
///     necks cut: touching objects of one colour are two), or the nearest
///     within clickTolerance;
///  2. the next window is that region plus the margin, and on every side
///     the region touches (the object goes on there) half the region more;
///     with no region at the pixel the window doubles (an object filling
///     the whole window is rejected as background by robust mode);
///  3. stop when the region does not touch the window and the window is
///     its region plus at most the margin (Enclosed), when a touched side
///     is the image's border (ImageLimit), or after maxIterations.
/// InvalidInput: not 8-bit BGR, empty, pixel outside, bad options.
/// NotFound: no object at the pixel even in the largest window (a click on
/// background), with the distance to the nearest object when there is one.
PixelRoi roiFromPixel(const cv::Mat& bgr, const cv::Point& pixel,
                      const PixelRoiOptions& options = {});

}  // namespace fv
