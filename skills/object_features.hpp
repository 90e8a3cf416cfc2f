#pragma once
// The features of each segmented object that the arm and the World Model
// use (the paper's section 4 and Table 1): its colour feature u_opt, its
// dominant blob's 2D features, and, from the right image of a rectified
// pair, where it is and how big in metres.
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "skills/segmentation.hpp"
#include "skills/stereo.hpp"

namespace fv {

struct ObjectFeatures {
  std::string colour;
  HueInterval interval;      ///< u_opt: uniquely defines the object's colour
  double uncertainty = 0.0;  ///< I at u_opt
  int area = 0;              ///< all blobs of the object
  int blobCount = 0;
  Blob dominant;             ///< full-image coordinates
  std::optional<MetricFeatures> metric;  ///< empty: not found in the right image
};

/// The 2D features of every object of `segmentation` (no stereo).
std::vector<ObjectFeatures> planarFeatures(const Segmentation& segmentation);

/// The 2D features plus the metric ones. `rightBand` is the part `band` of
/// the right image (full-image coordinates); it must hold the ROI's rows
/// and every column left of the ROI's right edge, where the object can be
/// seen (disparity > 0). `limits` are the achromatic limits the
/// segmentation used. Throws InvalidInput when the band does not hold them
/// or is not a colour image.
std::vector<ObjectFeatures> stereoFeatures(const Segmentation& segmentation, const cv::Mat& rightBand,
                                           const cv::Rect& band, const RectifiedGeometry& geometry,
                                           const AchromaticLimits& limits = {},
                                           const StereoMatchOptions& match = {});

/// The part of a right image that stereoFeatures needs for `roi`.
cv::Rect rightBandFor(const cv::Rect& roi);

}  // namespace fv
