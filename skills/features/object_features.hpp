#pragma once
// The features of each segmented object that the arm and the World Model
// use (the paper's section 4 and Table 1): its colour feature u_opt, its
// dominant blob's 2D features, and, from the right image of a rectified
// pair, where it is and how big in metres.
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "skills/segmentation/segmentation.hpp"
#include "skills/stereo/stereo.hpp"

namespace fv {

struct ObjectFeatures {
  std::string colour;
  HueInterval interval;      ///< u_opt: uniquely defines the object's colour
  double uncertainty = 0.0;  ///< I at u_opt
  int area = 0;              ///< all blobs of the object
  int blobCount = 0;
  Blob dominant;             ///< full-image coordinates
  /// The region of the physical object: the dominant blob and the blobs
  /// grouped with it (groupParts), as one blob (area, union box,
  /// area-weighted centroid; moments are the dominant's). The paper's
  /// height is this box's. Planar features: the dominant blob alone.
  Blob extent;
  int groupedBlobs = 1;      ///< blobs in `extent`
  std::optional<MetricFeatures> metric;  ///< of `extent`; empty: not found in the right image
};

/// When two blobs of one object are parts of one physical object: a label
/// band, an occluder in front or a highlight cuts a bottle's colour region
/// into pieces above each other, and the dominant piece alone is too short
/// (the fridge's bottle: 15.7 cm of 28).
struct GroupingOptions {
  double minColumnOverlap = 0.5;  ///< of the narrower blob's columns
  double maxGapPerWidth = 1.5;    ///< vertical gap over the group's width
  double maxDisparityShare = 0.05;  ///< |d - d_dominant| / d_dominant
};

/// Indices of `blobs` (dominant first) that form one physical object with
/// blobs[0]: grown from it by blobs whose columns overlap the group's, that
/// are at most maxGapPerWidth x the group's width above or below it, and
/// whose disparity (empty: not measured, never grouped) is close to the
/// dominant's. Always holds 0 when `blobs` is not empty. Throws
/// InvalidInput when the two lists differ in length.
std::vector<std::size_t> groupParts(const std::vector<Blob>& blobs,
                                    const std::vector<std::optional<double>>& disparities,
                                    const GroupingOptions& options = {});

/// The blobs `members` of `blobs` as one region (see ObjectFeatures::extent).
Blob unionOf(const std::vector<Blob>& blobs, const std::vector<std::size_t>& members);

/// The 2D features of every object of `segmentation` (no stereo).
std::vector<ObjectFeatures> planarFeatures(const Segmentation& segmentation);

/// The 2D features plus the metric ones. `leftCrop` is the ROI of the left
/// image, whose texture inside each mask is matched (measureBlob's GreyPair);
/// `rightBand` is the part `band` of
/// the right image (full-image coordinates); it must hold the ROI's rows
/// and every column left of the ROI's right edge, where the object can be
/// seen (disparity > 0). The right image is thresholded as the segmentation
/// thresholded the left one: its achromatic limits scaled by its white
/// level, and its colour gains, since both images see one light. Throws
/// InvalidInput when the band does not hold them, the crop is not the ROI's
/// size, or either is not a colour image.
std::vector<ObjectFeatures> stereoFeatures(const Segmentation& segmentation, const cv::Mat& leftCrop,
                                           const cv::Mat& rightBand,
                                           const cv::Rect& band, const RectifiedGeometry& geometry,
                                           const StereoMatchOptions& match = {},
                                           const GroupingOptions& grouping = {});

/// What stereoFeatures matches, in the band's coordinates (the part `band`
/// of the right image, rightBandFor): each object's mask in the left image
/// and, thresholded as the segmentation thresholded the left one, in the
/// right; both images in grey (the left one black outside the ROI); the
/// geometry with its principal point moved with the band. Reconstruction
/// fits its shapes to the same.
struct StereoMasks {
  cv::Rect band;
  RectifiedGeometry geometry;
  std::vector<cv::Mat> left, right;  ///< one per segmented object, CV_8UC1
  GreyPair grey;
};

/// The stereo masks of `segmentation`; the same checks as stereoFeatures.
StereoMasks stereoMasksOf(const Segmentation& segmentation, const cv::Mat& leftCrop, const cv::Mat& rightBand,
                          const cv::Rect& band, const RectifiedGeometry& geometry);

/// The part of a right image that stereoFeatures needs for `roi`.
cv::Rect rightBandFor(const cv::Rect& roi);

}  // namespace fv
