// A box (a book, a tray) from its front face: each vertical silhouette edge
// is the line where the planes through it from the two cameras meet; the
// front face's top and bottom cut those lines (reconstruction.hpp).
#include <algorithm>
#include <array>
#include <cmath>

#include "base/errors.hpp"
#include "skills/reconstruction/shape_fits.hpp"
#include "skills/reconstruction/silhouette.hpp"

namespace fv::detail {
namespace {

enum Edge { kLeftStart, kLeftEnd, kRightStart, kRightEnd };

struct Line {
  double mid = 0, slope = 0, yMid = 0, sigmaMid = 0, sigmaSlope = 0;
  double at(double y) const { return mid + slope * (y - yMid); }
};

struct BoxMeasurements {
  RectifiedGeometry geometry;
  CameraMount mount;
  std::array<Line, 4> lines;
  std::array<double, 2> topRow{}, bottomRow{};  // per side (start, end): its edge's first and last row, pixel edges
  double frontTopRow = 0;                       // > 0: the front face's top edge seen inside the mask (top face visible)
  std::vector<cv::Point2d> silhouetteTop;       // the mask's top boundary, central columns: the top face's far edge
  double depthPrior = 0, depthPriorSigma = 0;   // the class's range, for a depth the view does not show
  double depthShift = 0;                        // the perturbation of the prior
};

Line lineOf(const EdgeLine& e, double floor) {
  Line l;
  l.yMid = 0.5 * (e.yMin + e.yMax);
  l.mid = e.at(l.yMid), l.slope = e.slope;
  const double n = e.points, span = std::max(1.0, e.yMax - e.yMin);
  l.sigmaMid = std::sqrt(e.residual * e.residual / n + floor * floor);
  l.sigmaSlope = std::sqrt(12 * e.residual * e.residual / (n * span * span) + std::pow(2 * floor / span, 2));
  return l;
}

cv::Vec3d planeNormal(const RectifiedGeometry& g, const Line& line) {
  return cv::normalize(rayOf(g, line.at(line.yMid - 50), line.yMid - 50).cross(rayOf(g, line.at(line.yMid + 50), line.yMid + 50)));
}

struct Line3 {
  cv::Vec3d point, direction;
};

// Where the plane through the left camera and one image line meets the
// plane through the right camera and the other.
Line3 edgeInSpace(const BoxMeasurements& m, const Line& left, const Line& right, const cv::Vec3d& up) {
  const cv::Vec3d n1 = planeNormal(m.geometry, left), n2 = planeNormal(m.geometry, right);
  cv::Vec3d d = n1.cross(n2);
  if (cv::norm(d) < 1e-9) throw RuntimeFailure("box: an edge's two planes are parallel (it lies along the baseline)");
  d = cv::normalize(d);
  if (d.dot(up) < 0) d = -d;
  const cv::Matx33d a(n1[0], n1[1], n1[2], n2[0], n2[1], n2[2], d[0], d[1], d[2]);
  const cv::Vec3d b(0, n2.dot(cv::Vec3d(m.geometry.baseline, 0, 0)), 0);
  return {a.solve(b, cv::DECOMP_LU), d};
}

// The point of `edge` that the left image shows on row `y`.
cv::Vec3d atRow(const RectifiedGeometry& g, const Line3& edge, double y) {
  const double k = (y - g.cy) / g.focalPx;
  const double t = (k * edge.point[2] - edge.point[1]) / (edge.direction[1] - k * edge.direction[2]);
  return edge.point + t * edge.direction;
}

cv::Vec3d atHeight(const Line3& edge, const cv::Vec3d& up, double h) {
  return edge.point + (h - up.dot(edge.point)) / up.dot(edge.direction) * edge.direction;
}

ShapeParameters fitBox(const BoxMeasurements& m) {
  const cv::Vec3d upCamera = m.mount.rotation.t() * cv::Vec3d(0, 0, 1);
  const Line3 start = edgeInSpace(m, m.lines[kLeftStart], m.lines[kRightStart], upCamera);
  const Line3 end = edgeInSpace(m, m.lines[kLeftEnd], m.lines[kRightEnd], upCamera);
  const cv::Vec3d up = cv::normalize(start.direction + end.direction);
  // An occluder only shortens a side: the face reaches the higher top and
  // the lower bottom of its two sides.
  const auto height = [&](const Line3& e, double row) { return up.dot(atRow(m.geometry, e, row)); };
  double top = std::max(height(start, m.topRow[0]), height(end, m.topRow[1]));
  if (m.frontTopRow > 0) top = 0.5 * (height(start, m.frontTopRow) + height(end, m.frontTopRow));
  const double bottom = std::min(height(start, m.bottomRow[0]), height(end, m.bottomRow[1]));
  const std::array<cv::Vec3d, 4> corners = {atHeight(start, up, top), atHeight(end, up, top),
                                            atHeight(start, up, bottom), atHeight(end, up, bottom)};
  cv::Vec3d x = (corners[1] - corners[0]) + (corners[3] - corners[2]);
  x = cv::normalize(x - x.dot(up) * up);
  cv::Vec3d y = up.cross(x);
  const cv::Vec3d front = 0.25 * (corners[0] + corners[1] + corners[2] + corners[3]);
  if (y.dot(front) < 0) x = -x, y = -y;  // depth away from the camera
  double depth = m.depthPrior + m.depthShift;
  if (m.frontTopRow > 0 && !m.silhouetteTop.empty()) {
    // The top face's far edge: the mask's top rows on the top face's plane.
    std::vector<double> depths;
    for (const cv::Point2d& p : m.silhouetteTop) {
      const cv::Vec3d w = rayOf(m.geometry, p.x, p.y);
      if (std::abs(w.dot(up)) < 1e-9) continue;
      depths.push_back((top / w.dot(up) * w - corners[0]).dot(y));
    }
    if (!depths.empty()) {
      std::nth_element(depths.begin(), depths.begin() + std::ptrdiff_t(depths.size() / 2), depths.end());
      depth = depths[depths.size() / 2];
    }
  }
  ShapeParameters p;
  p.position = m.mount.toBase(front + 0.5 * depth * y);
  p.rotation = m.mount.rotation * cv::Matx33d(x[0], y[0], up[0], x[1], y[1], up[1], x[2], y[2], up[2]);
  p.dimensions = {0.5 * (cv::norm(corners[1] - corners[0]) + cv::norm(corners[3] - corners[2])), depth, top - bottom};
  return p;
}

// The longest run of rows whose edge lies within 1 px of the side's line:
// above a box's front face its silhouette turns along the top face.
std::pair<EdgeLine, EdgeLine> sideRun(const Silhouette& s, bool start, const ReconstructionOptions& o) {
  std::vector<const SilhouetteRow*> rows;
  std::vector<cv::Point2d> points;
  for (const SilhouetteRow& r : s.rows) {
    if (!(start ? r.trustedStart : r.trustedEnd)) continue;
    rows.push_back(&r);
    points.emplace_back(start ? r.left0 : r.left1, r.y);
  }
  const std::optional<EdgeLine> first = fitEdgeLine(points);
  if (!first || first->points < o.minRows)
    throw RuntimeFailure("box: its own " + std::string(start ? "left" : "right") + " edge shows in " +
                         std::to_string(points.size()) + " rows, fewer than " + std::to_string(o.minRows));
  std::size_t best = 0, bestLength = 0;
  for (std::size_t i = 0; i < rows.size();) {
    std::size_t j = i;
    while (j < rows.size() && std::abs(points[j].x - first->at(points[j].y)) <= 1.0 &&
           (j == i || rows[j]->y - rows[j - 1]->y <= 3))
      ++j;
    if (j - i > bestLength) best = i, bestLength = j - i;
    i = std::max(j, i + 1);
  }
  std::vector<cv::Point2d> inLeft, inRight;
  for (std::size_t k = best; k < best + bestLength; ++k) {
    inLeft.emplace_back(start ? rows[k]->left0 : rows[k]->left1, rows[k]->y);
    inRight.emplace_back(start ? rows[k]->right0 : rows[k]->right1, rows[k]->y);
  }
  const std::optional<EdgeLine> l = fitEdgeLine(inLeft, 1.0), r = fitEdgeLine(inRight, 1.0);
  if (!l || !r || int(bestLength) < o.minRows)
    throw RuntimeFailure("box: its " + std::string(start ? "left" : "right") + " edge is straight over " +
                         std::to_string(bestLength) + " rows, fewer than " + std::to_string(o.minRows));
  return {*l, *r};
}

// The row inside the mask where the grey level steps most, in its upper
// part: the edge between a box's top face and its front, which light from
// above shades differently. 0 when no step of `minStep` levels is there.
double frontTopEdge(const ObjectView& view, const BoxMeasurements& m, double firstRow, double lastRow) {
  if (view.leftGrey.empty()) return 0;
  std::vector<double> means;
  std::vector<int> ys;
  for (int y = int(std::ceil(firstRow)); y <= int(lastRow); ++y) {
    const double a = m.lines[kLeftStart].at(y), b = m.lines[kLeftEnd].at(y);
    const double mid = 0.5 * (a + b), half = 0.3 * (b - a);
    double sum = 0;
    int n = 0;
    for (int x = int(std::ceil(mid - half)); x <= int(mid + half); ++x)
      if (x >= 0 && x < view.leftMask.cols && view.leftMask.at<std::uint8_t>(y, x)) sum += view.leftGrey.at<std::uint8_t>(y, x), ++n;
    if (n == 0) continue;
    means.push_back(sum / n);
    ys.push_back(y);
  }
  constexpr int kWindow = 3;
  constexpr double kMinStep = 6.0;
  double bestStep = kMinStep, row = 0;
  for (std::size_t i = kWindow; i + kWindow <= means.size(); ++i) {
    double above = 0, below = 0;
    for (int k = 1; k <= kWindow; ++k) above += means[i - std::size_t(k)], below += means[i + std::size_t(k) - 1];
    const double step = std::abs(above - below) / kWindow;
    if (step > bestStep) bestStep = step, row = ys[i] - 0.5;
  }
  return row;
}

BoxMeasurements measureBox(const ClassModel& model, const ObjectView& view, const RectifiedGeometry& g,
                           const CameraMount& mount, const ReconstructionOptions& o) {
  const Silhouette s = silhouetteOf(view.leftMask, view.rightMask, view.box, view.disparity, o.search, o.edgeTolerance,
                                     view.leftGrey, view.rightGrey);
  if (!(s.disparity > 0)) throw RuntimeFailure("box: its masks do not match along the rows, so it has no disparity");
  BoxMeasurements m;
  m.geometry = g, m.mount = mount;
  const auto [leftStart, rightStart] = sideRun(s, true, o);
  const auto [leftEnd, rightEnd] = sideRun(s, false, o);
  m.lines = {lineOf(leftStart, o.edgeFloor), lineOf(leftEnd, o.edgeFloor), lineOf(rightStart, o.edgeFloor),
             lineOf(rightEnd, o.edgeFloor)};
  m.topRow = {leftStart.yMin - 0.5, leftEnd.yMin - 0.5};
  m.bottomRow = {leftStart.yMax + 0.5, leftEnd.yMax + 0.5};
  const SizeRange depth = model.sizes.at("depth");
  m.depthPrior = 0.5 * (depth.min + depth.max);
  m.depthPriorSigma = (depth.max - depth.min) / std::sqrt(12.0);
  // Seen from above its top (the rack looks down), the mask holds the top
  // face too: its front edge is a step of the grey level, its far edge the
  // mask's top.
  const double firstRow = s.rows.front().y, lastRow = s.rows.back().y;
  const ShapeParameters rough = fitBox(m);
  const cv::Vec3d cameraInBase = mount.translation;
  const double topOfBox = (rough.position + rough.rotation * cv::Vec3d(0, 0, rough.dimensions[2] / 2))[2];
  if (cameraInBase[2] > topOfBox + 0.02) {
    m.frontTopRow = frontTopEdge(view, m, firstRow, firstRow + 0.45 * (lastRow - firstRow));
    if (m.frontTopRow > 0) {
      const double a = m.lines[kLeftStart].at(firstRow), b = m.lines[kLeftEnd].at(firstRow);
      for (int x = int(a + 0.3 * (b - a)); x <= int(b - 0.3 * (b - a)); ++x)
        for (int y = view.box.y; y < view.box.br().y; ++y)
          if (x >= 0 && x < view.leftMask.cols && view.leftMask.at<std::uint8_t>(y, x)) {
            m.silhouetteTop.emplace_back(x, y - 0.5);
            break;
          }
    }
  }
  return m;
}

std::vector<Perturbation<BoxMeasurements>> boxPerturbations(const BoxMeasurements& m, const ReconstructionOptions& o) {
  std::vector<Perturbation<BoxMeasurements>> moves;
  for (int i = 0; i < 4; ++i) {
    moves.push_back([i](BoxMeasurements& b) { b.lines[i].mid += b.lines[i].sigmaMid; });
    moves.push_back([i](BoxMeasurements& b) { b.lines[i].slope += b.lines[i].sigmaSlope; });
  }
  const double end = o.endFloor, e = o.erosionSigma;
  moves.push_back([end](BoxMeasurements& b) {
    for (double& r : b.topRow) r -= end;
    if (b.frontTopRow > 0) b.frontTopRow -= end;
  });
  moves.push_back([end](BoxMeasurements& b) {
    for (double& r : b.bottomRow) r += end;
  });
  moves.push_back([e](BoxMeasurements& b) {
    b.lines[kLeftStart].mid -= e, b.lines[kRightStart].mid -= e, b.lines[kLeftEnd].mid += e, b.lines[kRightEnd].mid += e;
    for (cv::Point2d& p : b.silhouetteTop) p.y -= e;
  });
  if (m.frontTopRow <= 0 || m.silhouetteTop.empty())
    moves.push_back([](BoxMeasurements& b) { b.depthShift = b.depthPriorSigma; });
  return moves;
}

}  // namespace

ShapeEstimate reconstructBox(const ClassModel& model, const ObjectView& view, const RectifiedGeometry& geometry,
                             const CameraMount& mount, const ReconstructionOptions& options) {
  const BoxMeasurements m = measureBox(model, view, geometry, mount, options);
  return propagate<BoxMeasurements>(m, fitBox, boxPerturbations(m, options), 2);
}

}  // namespace fv::detail
