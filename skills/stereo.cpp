#include "skills/stereo.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/SVD>
#include <opencv2/imgproc.hpp>

#include "skills/errors.hpp"

namespace fv {
namespace {

void requireMasks(const cv::Mat& left, const cv::Mat& right) {
  if (left.type() != CV_8UC1 || right.type() != CV_8UC1)
    throw InvalidInput("stereo masks must be 8-bit single-channel, got " + cv::typeToString(left.type()) +
                       " and " + cv::typeToString(right.type()));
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
double overlapAt(const cv::Mat& leftMask, const cv::Rect& box, const cv::Mat& rightMask, int d) {
  int both = 0, either = 0;
  for (int y = box.y; y < box.br().y; ++y) {
    const std::uint8_t* l = leftMask.ptr<std::uint8_t>(y);
    const std::uint8_t* r = rightMask.ptr<std::uint8_t>(y);
    for (int x = box.x; x < box.br().x; ++x) {
      const bool a = l[x] != 0;
      const bool b = x - d >= 0 && r[x - d] != 0;
      both += a && b;
      either += a || b;
    }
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

/// Height from the top and bottom edges at their own depths. Uncertainty:
/// Y = (y - cy) B / d, so each edge moves by (y - cy) B dd / d^2 with the
/// disparity resolution dd, and by a pixel (Z / f) for the edge's place.
void measureHeight(const cv::Mat& leftMask, const cv::Rect& box, const cv::Mat& rightMask,
                   const RectifiedGeometry& g, const StereoMatchOptions& o, int shift, MetricFeatures& m) {
  m.topDisparity = bandDisparity(leftMask, bandOf(box, true, o), rightMask, shift, o);
  m.bottomDisparity = bandDisparity(leftMask, bandOf(box, false, o), rightMask, shift, o);
  const double x = box.x + 0.5 * (box.width - 1);
  const double yTop = box.y - 0.5, yBottom = box.br().y - 0.5;
  m.top = pointAt(g, x, yTop, m.topDisparity);
  m.bottom = pointAt(g, x, yBottom, m.bottomDisparity);
  m.height = m.bottom.y() - m.top.y();
  auto edgeError = [&](double y, double d, double z) {
    return std::hypot((y - g.cy) * g.baseline * o.disparityResolution / (d * d), z / g.focalPx);
  };
  m.heightUncertainty = std::hypot(edgeError(yTop, m.topDisparity, m.top.z()),
                                   edgeError(yBottom, m.bottomDisparity, m.bottom.z()));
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
                                          const RectifiedGeometry& g, const StereoMatchOptions& o) {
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
  if (overlap < o.minOverlap) return std::nullopt;

  MetricFeatures m;
  m.disparity = refine(leftMask, box, rightMask, shift);
  m.overlap = overlap;
  m.rightBox = rightBoxOf(rightMask, box, shift);
  m.position = triangulate(g, blob.centroid, blob.centroid - cv::Point2d(m.disparity, 0));
  const double depth = m.position.z();
  const double metresPerPixel = depth / g.focalPx;
  m.width = blob.bbox.width * metresPerPixel;
  m.depthUncertainty = depth * depth * o.disparityResolution / (g.focalPx * g.baseline);
  // Scale error from depth, plus one pixel of box.
  m.sizeUncertainty = std::hypot(m.width * m.depthUncertainty / depth, metresPerPixel);
  measureHeight(leftMask, box, rightMask, g, o, shift, m);
  return m;
}

}  // namespace fv
