#pragma once
// The disparity of an object's surface: its texture matched inside its own
// mask along the epipolar rows. The mask's outline is the
// object's silhouette, which on a round object is behind its front by its
// radius (the aloe pot: 101 px at the outline, 111 px over the mask); the
// texture inside the mask is the surface the camera sees. Sparse: only
// pixels whose block is textured and lies wholly inside the mask (so no
// block straddles an occluded edge) are matched, each keeps its match only
// when it is a clear best, and the median over them is robust to the rest.
#include <optional>

#include <opencv2/core.hpp>

namespace fv {

struct SurfaceMatchOptions {
  int block = 7;                ///< px, odd: the square compared (zero-mean NCC)
  double minContrast = 4.0;     ///< grey levels: a flatter block (std. dev.) is not texture
  double minCorrelation = 0.8;  ///< NCC of a kept match
  /// A kept match's NCC exceeds every other shift's more than 1 px away by
  /// this: a repeated pattern or a flat stripe has no clear best.
  double minMargin = 0.05;
  int rowStep = 2;              ///< every n-th row of the mask is sampled
  int minPoints = 50;           ///< fewer kept matches: the surface is not measured
  /// Kept matches as a share of the sampled interior: below it the texture
  /// is noise (a plain painted object), not the surface. The aloe plant's
  /// slanted leaves keep 6 %, the pot 21 %.
  double minShare = 0.05;
};

struct SurfaceDisparity {
  double disparity = 0.0;  ///< px: the median of the kept matches, sub-pixel
  int points = 0;          ///< kept matches
  int interior = 0;        ///< sampled pixels whose block lies inside the mask
  double spread = 0.0;     ///< px: median absolute deviation of the kept matches
};

/// Matches the textured pixels of `leftMask` (CV_8UC1) within `box` from
/// `leftGrey` into `rightGrey` (both CV_8UC1, the masks' size) at the
/// disparities [minD, maxD]; a pixel whose best lies at either end of the
/// range is not kept (its match may lie beyond). Empty when fewer than
/// minPoints, or than minShare of the interior, are kept. Throws
/// InvalidInput when the images' sizes or types disagree.
std::optional<SurfaceDisparity> matchSurface(const cv::Mat& leftGrey, const cv::Mat& rightGrey,
                                             const cv::Mat& leftMask, const cv::Rect& box, int minD, int maxD,
                                             const SurfaceMatchOptions& options = {});

}  // namespace fv
