#pragma once
// Metric features from a rectified stereo pair (the Machine Vision
// Framework's goal: where the object is and how big, in metres, for the
// arm). The object segmented in the left image is looked for along the
// epipolar line (the same rows) in the right image's segmentation with the
// same interval, which places its outline; its texture inside the mask,
// matched around that shift (surface_match.hpp), places its surface.
#include <optional>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "skills/features/features.hpp"
#include "skills/stereo/surface_match.hpp"

namespace fv {

/// A rectified pair: both cameras have focal length `focalPx` and principal
/// point (cx, cy); the right camera sits `baseline` metres along +X of the
/// left one, so a point at depth Z has disparity f * B / Z > 0.
struct RectifiedGeometry {
  double focalPx = 0.0;
  double cx = 0.0, cy = 0.0;
  double baseline = 0.0;

  /// Throws InvalidInput unless focal length and baseline are positive.
  void validate() const;
  /// False for the all-zero geometry of a pair that carries no calibration.
  bool known() const { return focalPx != 0.0 || baseline != 0.0; }
  Eigen::Matrix<double, 3, 4> leftProjection() const;
  Eigen::Matrix<double, 3, 4> rightProjection() const;
};

/// Linear (DLT) triangulation of one correspondence, in the left camera's
/// frame, metres.
Eigen::Vector3d triangulate(const RectifiedGeometry& geometry, const cv::Point2d& left,
                            const cv::Point2d& right);

struct StereoMatchOptions {
  double minDisparity = 1.0;    ///< px: beyond this the object is "at infinity"
  double maxDisparity = 400.0;  ///< px: about 0.25 m for f = 820, B = 0.12
  double minOverlap = 0.5;      ///< IoU of the left blob and its match
  double disparityResolution = 0.5;  ///< px, for the uncertainties
  /// The top and bottom bands whose own disparities place the top and the
  /// bottom of the object: this share of the box's rows, at least
  /// `minBandRows`.
  double bandShare = 0.03;
  int minBandRows = 3;
  /// px: a band's disparity is searched this far around the whole blob's
  /// (an object is not deeper than it is wide or tall).
  int bandSearch = 12;
  /// A curved end (the rim of a glass seen from above or below): the rows
  /// at the end whose outline still moves outward by more than this many
  /// px to the next row in are its cap; each such endpoint lies on the
  /// rim's plane and places it with its own disparity.
  double capSlope = 1.0;
  /// Fewer matched cap endpoints than this: a straight end, placed by its
  /// band at the box edge.
  int minCapPoints = 2;
  /// The surface is searched from `surfaceBehind` px behind the outline's
  /// disparity to `surfaceSearch` px in front of it: a round object's front
  /// is nearer than its silhouette by its radius (the aloe pot: 9 px at
  /// d = 102), and what is seen inside a convex object's outline is not
  /// behind it. Where it would be (the edge between a box's front and its
  /// side, which each camera sees foreshortened differently: a book of the
  /// library matched 6 px behind its front), no shift of the range is a
  /// clear best at the range's end.
  int surfaceSearch = 16;
  int surfaceBehind = 3;
  /// The outline's best shift is a good enough start for the surface
  /// search from this overlap on, even below minOverlap: thin leaves that
  /// cross differently in each view overlap their match by less than half
  /// (the aloe plant: 0.45) though the shift is right.
  double minPriorOverlap = 0.3;
  SurfaceMatchOptions surface;
};

/// Both images of the pair in grey (CV_8UC1, the masks' size), for the
/// texture inside an object's mask; empty: the outline alone places it.
struct GreyPair {
  cv::Mat left, right;
};

struct MetricFeatures {
  /// The centroid's ray at the object's disparity, left camera frame, m:
  /// on its visible surface when that was matched, else at its outline.
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  /// px, sub-pixel: the surface's (the median over the mask of its matched
  /// texture) when matched, else the outline's.
  double disparity = 0.0;
  double outlineDisparity = 0.0;  ///< px: the mask's shape matched along the rows
  /// Texture matches inside the mask that placed the surface; 0: none, the
  /// outline placed the object (a plain painted object has no texture).
  int surfacePoints = 0;
  double surfaceSpread = 0.0;     ///< px: their median absolute deviation
  double depthUncertainty = 0.0;  ///< m: Z^2 * dd / (f * B)
  /// A point of the top and of the bottom end of the object, each at its
  /// own depth (left camera frame, m; y down). A curved end (a rim seen
  /// from above or below, whose rows narrow toward the box edge): the
  /// median over its cap's endpoints, each on the rim's plane. A straight
  /// end: the box edge, triangulated with the disparity of its band of rows.
  Eigen::Vector3d top = Eigen::Vector3d::Zero(), bottom = Eigen::Vector3d::Zero();
  double topDisparity = 0.0, bottomDisparity = 0.0;  ///< px
  /// m: bottom.y - top.y. A camera looking down on a cylinder sees the far
  /// rim of its top as the top of the box: that point is deeper than the
  /// centroid, and the box height at the centroid's depth overestimates
  /// (6 % for the fridge's glass, 15 % on the tray); a band of rows at the
  /// box edge still mixes the rim's apex with its nearer sides (3-5 %).
  double height = 0.0;
  double heightUncertainty = 0.0;  ///< m: both bands' disparity resolution and a pixel at each edge
  double width = 0.0;             ///< m: box width at the outline's depth (the silhouette's)
  double sizeUncertainty = 0.0;   ///< m, on the width
  cv::Rect rightBox;              ///< the match in the right image
  double overlap = 0.0;           ///< IoU of the left blob and its match
};

/// Finds the left blob (its pixels in `leftMask`, full image, CV_8UC1) in
/// `rightMask` along the same rows and measures it: the whole blob's
/// disparity places its outline and its width, its ends' caps or bands the
/// top and the bottom (MetricFeatures::top), and, with `grey`, its texture
/// inside the mask its surface, which then places its centroid. Empty when
/// no shift within the disparity range overlaps it by `minOverlap` and its
/// surface was not matched either. Throws InvalidInput when the masks' or
/// the grey images' sizes or types disagree.
std::optional<MetricFeatures> measureBlob(const cv::Mat& leftMask, const Blob& leftBlob,
                                          const cv::Mat& rightMask,
                                          const RectifiedGeometry& geometry,
                                          const StereoMatchOptions& options = {},
                                          const GreyPair& grey = {});

}  // namespace fv
