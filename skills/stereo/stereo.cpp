#include "skills/stereo/stereo.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/SVD>
#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "base/image_checks.hpp"

namespace fv {
namespace {

void requireMasks(const cv::Mat& left, const cv::Mat& right) {
  requireImage(left, "left stereo mask", {CV_8UC1}, EmptyImage::allowed);
  requireImage(right, "right stereo mask", {CV_8UC1}, EmptyImage::allowed);
  if (left.size() != right.size())
    throw InvalidInput("left and right masks differ in size: " + std::to_string(left.cols) + "x" +
                       std::to_string(left.rows) + " and " + std::to_string(right.cols) + "x" +
                       std::to_string(right.rows));
}

/// Columns counts of `mask` over `rows`, for x in [0, cols).
std::vector<int> columnProfile(const cv::Mat& mask, const cv::Range& rows) {
  std::vector<int> profile(mask.cols, 0);
  for (int y = rows.start; y < rows.end; ++y) {
    const std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < mask.cols; ++x) profile[x] += m[x] != 0;
  }
  return profile;
}

/// IoU of the left blob's box content and the right mask shifted by d.
/// Both masks are 0/255 (the segmentation's and thresholdHueCodes'), so
/// the bitwise and / or of a row are its intersection and union.
double overlapAt(const cv::Mat& leftMask, const cv::Rect& box, const cv::Mat& rightMask, int d) {
  // Columns whose partner x - d lies left of the right image meet nothing.
  const int firstMet = std::clamp(d, box.x, box.br().x);
  int either = firstMet > box.x ? cv::countNonZero(leftMask(cv::Rect(box.x, box.y, firstMet - box.x, box.height))) : 0;
  int both = 0;
  if (firstMet < box.br().x) {
    const cv::Rect met(firstMet, box.y, box.br().x - firstMet, box.height);
    const cv::Mat left = leftMask(met), right = rightMask(met - cv::Point(d, 0));
    cv::Mat scratch;
    cv::bitwise_and(left, right, scratch);
    both = cv::countNonZero(scratch);
    cv::bitwise_or(left, right, scratch);
    either += cv::countNonZero(scratch);
  }
  return either == 0 ? 0.0 : static_cast<double>(both) / either;
}

/// The disparity whose column profile of the right mask best matches the
/// left blob's (a cheap 1-D search over the whole range), then the best
/// IoU around it.
std::pair<int, double> bestShift(const cv::Mat& leftMask, const cv::Rect& box, const cv::Mat& rightMask,
                                 int minD, int maxD) {
  const cv::Range rows(box.y, box.br().y);
  const std::vector<int> left = columnProfile(leftMask, rows);
  const std::vector<int> right = columnProfile(rightMask, rows);
  long best = -1;
  int coarse = minD;
  for (int d = minD; d <= maxD; ++d) {
    long score = 0;
    for (int x = box.x; x < box.br().x; ++x)
      if (x - d >= 0) score += std::min(left[x], right[x - d]);
    if (score > best) { best = score; coarse = d; }
  }
  double bestOverlap = -1;
  int shift = coarse;
  for (int d = std::max(minD, coarse - 3); d <= std::min(maxD, coarse + 3); ++d) {
    const double o = overlapAt(leftMask, box, rightMask, d);
    if (o > bestOverlap) { bestOverlap = o; shift = d; }
  }
  return {shift, bestOverlap};
}

/// Sub-pixel peak of the overlap by a parabola through d-1, d, d+1.
double refine(const cv::Mat& leftMask, const cv::Rect& box, const cv::Mat& rightMask, int d) {
  const double a = overlapAt(leftMask, box, rightMask, d - 1);
  const double b = overlapAt(leftMask, box, rightMask, d);
  const double c = overlapAt(leftMask, box, rightMask, d + 1);
  const double curvature = a - 2 * b + c;
  if (curvature >= 0) return d;
  return d + std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5);
}

cv::Rect rightBoxOf(const cv::Mat& rightMask, const cv::Rect& leftBox, int d) {
  const cv::Rect window = (leftBox - cv::Point(d, 0)) & cv::Rect({0, 0}, rightMask.size());
  std::vector<cv::Point> points;
  if (!window.empty()) cv::findNonZero(rightMask(window), points);
  return points.empty() ? cv::Rect() : cv::boundingRect(points) + window.tl();
}

/// The rows of `box` that place its top (top = true) or bottom edge.
cv::Rect bandOf(const cv::Rect& box, bool top, const StereoMatchOptions& o) {
  const int rows = std::min(box.height, std::max(o.minBandRows, static_cast<int>(std::lround(o.bandShare * box.height))));
  return {box.x, top ? box.y : box.br().y - rows, box.width, rows};
}

/// Sub-pixel disparity of one band, searched around the whole blob's.
double bandDisparity(const cv::Mat& leftMask, const cv::Rect& band, const cv::Mat& rightMask, int around,
                     const StereoMatchOptions& o) {
  const int lo = std::max(1, around - o.bandSearch), hi = std::min(band.br().x - 1, around + o.bandSearch);
  return refine(leftMask, band, rightMask, bestShift(leftMask, band, rightMask, lo, hi).first);
}

/// A point on the image row `y` (an edge: pixel centre -/+ 0.5) at the
/// column `x`, at disparity d, in the left camera frame.
Eigen::Vector3d pointAt(const RectifiedGeometry& g, double x, double y, double d) {
  const double z = g.focalPx * g.baseline / d;
  return {(x - g.cx) * z / g.focalPx, (y - g.cy) * z / g.focalPx, z};
}

// ---- Curved ends ----------------------------------------------------------
// A camera looking down on a glass sees the far half of its top rim as the
// top of its outline, and the near half of its bottom rim as the bottom:
// the box's top row is the rim's far apex, whose tangent is horizontal, so
// its depth cannot be matched locally, and a band of rows at the box edge
// mixes the apex with the nearer sides (the glass comes out 3-5 % too tall).
// But every row of such a cap ends on the rim itself: its two endpoints are
// the rim's points at the depth z(y) that puts the rim's plane on row y, the
// same two 3D points in both rectified images. Each endpoint where the
// outline is sloped (it moves outward by more than a pixel to the next row
// in) is matched along its row, and places the rim's plane on its own:
// Y = (y - cy) B / d. The median over the cap is the end's height. A
// straight end (a book's top edge, a box) has no cap, and its band of rows
// at the box edge is what places it.

/// First and last mask column of one row within `columns`; first < 0: empty.
struct RowSpan {
  int first = -1, last = -1;
};

RowSpan spanOf(const cv::Mat& mask, int y, const cv::Range& columns) {
  RowSpan s;
  const std::uint8_t* m = mask.ptr<std::uint8_t>(y);
  for (int x = columns.start; x < columns.end; ++x)
    if (m[x] != 0) {
      if (s.first < 0) s.first = x;
      s.last = x;
    }
  return s;
}

/// The right mask's edge of the same kind (rising = its first pixel, else
/// its last) nearest to `x` on row `y`, within `reach`; -1 when none.
int nearestEdge(const cv::Mat& mask, int y, int x, int reach, bool rising) {
  const std::uint8_t* m = mask.ptr<std::uint8_t>(y);
  auto isEdge = [&](int c) {
    if (c < 0 || c >= mask.cols || m[c] == 0) return false;
    const int outside = rising ? c - 1 : c + 1;
    return outside < 0 || outside >= mask.cols || m[outside] == 0;
  };
  for (int step = 0; step <= reach; ++step) {
    if (isEdge(x - step)) return x - step;
    if (isEdge(x + step)) return x + step;
  }
  return -1;
}

/// An endpoint of a cap row matched in the right mask: its row, its
/// disparity and the height it places the end's plane at.
struct CapPoint {
  double y, disparity, height;
};

/// The cap of the top (top = true) or bottom end of `box`: its sloped
/// endpoints, matched around the whole blob's shift. An endpoint whose
/// disparity leaves the object's depth range (it is no deeper than it is
/// wide: `depthReach` px around the shift) is an occluder's edge: the
/// fridge's bottle ends, at its bottom, on the glass standing in front.
std::vector<CapPoint> capPoints(const cv::Mat& leftMask, const cv::Rect& box, const cv::Mat& rightMask,
                                const RectifiedGeometry& g, const StereoMatchOptions& o, int shift,
                                double depthReach, bool top) {
  const cv::Range columns(box.x, box.br().x);
  const int inward = top ? 1 : -1, maxRows = box.height / 2;
  std::vector<CapPoint> points;
  int y = top ? box.y : box.br().y - 1;
  RowSpan here = spanOf(leftMask, y, columns);
  for (int k = 0; k < maxRows && here.first >= 0; ++k, y += inward) {
    const RowSpan next = spanOf(leftMask, y + inward, columns);
    if (next.first < 0) break;
    const bool leftSloped = here.first - next.first > o.capSlope;
    const bool rightSloped = next.last - here.last > o.capSlope;
    if (!leftSloped && !rightSloped) break;  // the outline turned down the sides
    for (const auto& [sloped, x, rising] : {std::tuple{leftSloped, here.first, true}, {rightSloped, here.last, false}}) {
      if (!sloped) continue;
      const int match = nearestEdge(rightMask, y, x - shift, o.bandSearch, rising);
      if (match < 0 || std::abs(x - match - shift) > depthReach) continue;
      const double d = x - match;
      if (d < 1) continue;
      points.push_back({double(y), d, (y - g.cy) * g.baseline / d});
    }
    here = next;
  }
  return points;
}

/// One end of the object: a point of it (left camera frame), its disparity.
struct End {
  Eigen::Vector3d point;
  double disparity;
};

/// The end from its cap: the median height of its points, at the median
/// depth; empty when fewer than `minCapPoints` were matched (a straight end).
std::optional<End> capEnd(const std::vector<CapPoint>& points, const RectifiedGeometry& g, double x,
                          const StereoMatchOptions& o) {
  if (static_cast<int>(points.size()) < o.minCapPoints) return std::nullopt;
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  };
  std::vector<double> heights, disparities;
  for (const CapPoint& p : points) {
    heights.push_back(p.height);
    disparities.push_back(p.disparity);
  }
  const double d = median(disparities), z = g.focalPx * g.baseline / d;
  return End{{(x - g.cx) * z / g.focalPx, median(heights), z}, d};
}

/// One end of the object: its cap where it has one, else the band of rows
/// at the box edge triangulated with the band's own disparity.
End endOf(const cv::Mat& leftMask, const cv::Rect& box, const cv::Mat& rightMask, const RectifiedGeometry& g,
          const StereoMatchOptions& o, int shift, double depthReach, bool top) {
  const double x = box.x + 0.5 * (box.width - 1);
  if (const auto cap = capEnd(capPoints(leftMask, box, rightMask, g, o, shift, depthReach, top), g, x, o))
    return *cap;
  const double d = bandDisparity(leftMask, bandOf(box, top, o), rightMask, shift, o);
  return {pointAt(g, x, top ? box.y - 0.5 : box.br().y - 0.5, d), d};
}

/// Height from the top and bottom ends at their own depths. Uncertainty:
/// Y = (y - cy) B / d, so each end moves by (y - cy) B dd / d^2 with the
/// disparity resolution dd, and by a pixel (Z / f) for the edge's place.
void measureHeight(const cv::Mat& leftMask, const cv::Rect& box, const cv::Mat& rightMask,
                   const RectifiedGeometry& g, const StereoMatchOptions& o, int shift, MetricFeatures& m) {
  // The object is no deeper than it is wide: its width in metres as
  // disparity around the whole blob's.
  const double d = m.outlineDisparity;
  const double depthReach = std::max(1.0, d * d * m.width / (g.focalPx * g.baseline));
  const End top = endOf(leftMask, box, rightMask, g, o, shift, depthReach, true);
  const End bottom = endOf(leftMask, box, rightMask, g, o, shift, depthReach, false);
  m.top = top.point;
  m.bottom = bottom.point;
  m.topDisparity = top.disparity;
  m.bottomDisparity = bottom.disparity;
  m.height = m.bottom.y() - m.top.y();
  auto endError = [&](const End& e) {
    const double y = g.cy + g.focalPx * e.point.y() / e.point.z();
    return std::hypot((y - g.cy) * g.baseline * o.disparityResolution / (e.disparity * e.disparity),
                      e.point.z() / g.focalPx);
  };
  m.heightUncertainty = std::hypot(endError(top), endError(bottom));
}

}  // namespace

void RectifiedGeometry::validate() const {
  if (!(focalPx > 0.0) || !(baseline > 0.0))
    throw InvalidInput("stereo geometry needs a focal length and a baseline above 0, got f=" +
                       std::to_string(focalPx) + " px, B=" + std::to_string(baseline) + " m");
}

Eigen::Matrix<double, 3, 4> RectifiedGeometry::leftProjection() const {
  Eigen::Matrix<double, 3, 4> p;
  p << focalPx, 0, cx, 0, 0, focalPx, cy, 0, 0, 0, 1, 0;
  return p;
}

Eigen::Matrix<double, 3, 4> RectifiedGeometry::rightProjection() const {
  Eigen::Matrix<double, 3, 4> p = leftProjection();
  p(0, 3) = -focalPx * baseline;
  return p;
}

Eigen::Vector3d triangulate(const RectifiedGeometry& g, const cv::Point2d& left, const cv::Point2d& right) {
  g.validate();
  const Eigen::Matrix<double, 3, 4> pl = g.leftProjection(), pr = g.rightProjection();
  Eigen::Matrix4d a;
  a.row(0) = left.x * pl.row(2) - pl.row(0);
  a.row(1) = left.y * pl.row(2) - pl.row(1);
  a.row(2) = right.x * pr.row(2) - pr.row(0);
  a.row(3) = right.y * pr.row(2) - pr.row(1);
  const Eigen::Vector4d h = Eigen::JacobiSVD<Eigen::Matrix4d>(a, Eigen::ComputeFullV).matrixV().col(3);
  return h.head<3>() / h(3);
}

std::optional<MetricFeatures> measureBlob(const cv::Mat& leftMask, const Blob& blob, const cv::Mat& rightMask,
                                          const RectifiedGeometry& g, const StereoMatchOptions& o,
                                          const GreyPair& grey) {
  requireMasks(leftMask, rightMask);
  g.validate();
  const cv::Rect box = blob.bbox & cv::Rect({0, 0}, leftMask.size());
  if (box.empty() || box != blob.bbox)
    throw InvalidInput("blob box is not inside the " + std::to_string(leftMask.cols) + "x" +
                       std::to_string(leftMask.rows) + " mask");
  const int minD = std::max(1, static_cast<int>(std::ceil(o.minDisparity)));
  const int maxD = std::min(box.br().x - 1, static_cast<int>(std::floor(o.maxDisparity)));
  if (maxD < minD) return std::nullopt;
  const auto [shift, overlap] = bestShift(leftMask, box, rightMask, minD, maxD);
  std::optional<SurfaceDisparity> surface;
  if (!grey.left.empty() && overlap >= o.minPriorOverlap)
    surface = matchSurface(grey.left, grey.right, leftMask, box, std::max(minD, shift - o.surfaceBehind),
                           std::min(maxD, shift + o.surfaceSearch), o.surface);
  if (overlap < o.minOverlap && !surface) return std::nullopt;

  MetricFeatures m;
  m.outlineDisparity = refine(leftMask, box, rightMask, shift);
  m.disparity = surface ? surface->disparity : m.outlineDisparity;
  if (surface) {
    m.surfacePoints = surface->points;
    m.surfaceSpread = surface->spread;
  }
  m.overlap = overlap;
  m.rightBox = rightBoxOf(rightMask, box, shift);
  m.position = triangulate(g, blob.centroid, blob.centroid - cv::Point2d(m.disparity, 0));
  m.depthUncertainty = m.position.z() * m.position.z() * o.disparityResolution / (g.focalPx * g.baseline);
  // The box's width is the silhouette's, at the outline's depth.
  const double depth = g.focalPx * g.baseline / m.outlineDisparity;
  const double metresPerPixel = depth / g.focalPx;
  m.width = blob.bbox.width * metresPerPixel;
  // Scale error from depth, plus one pixel of box.
  const double outlineDepthError = depth * depth * o.disparityResolution / (g.focalPx * g.baseline);
  m.sizeUncertainty = std::hypot(m.width * outlineDepthError / depth, metresPerPixel);
  measureHeight(leftMask, box, rightMask, g, o, shift, m);
  return m;
}

}  // namespace fv
