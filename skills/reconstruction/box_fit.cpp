// A box (a book, a tray) from its front face: each vertical edge is what
// both cameras see of the face at the face's disparity; the front face's
// top and bottom cut those lines (reconstruction.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>

#include "base/errors.hpp"
#include "skills/reconstruction/shape_fits.hpp"
#include "skills/reconstruction/silhouette.hpp"

namespace fv::detail {
namespace {

struct BoxMeasurements {
  RectifiedGeometry geometry;
  CameraMount mount;
  std::array<Line, 4> lines;
  // Moves the front face's disparity by this share of its ambiguity (the
  // perturbation of faceDisparityOf's spread).
  double disparityShift = 0;
  // The mask's top and bottom boundary over the face's central columns
  // (pixel edges): the front face's top and bottom edge, or with the top
  // face in view, the top face's far edge.
  std::vector<cv::Point2d> silhouetteTop, silhouetteBottom;
  // > 0: the row of the front face's top edge at its left and right edge,
  // seen inside the mask (the top face in view)
  std::array<double, 2> frontTopRows{0, 0};
  double endQuantile = 0.25;
  double depthPrior = 0, depthPriorSigma = 0;   // the class's range, for a depth the view does not show
  double depthShift = 0;                        // the perturbation of the prior
};


struct Line3 {
  cv::Vec3d point, direction;
};

// The point of `edge` that the left image shows on row `y`.
cv::Vec3d atRow(const RectifiedGeometry& g, const Line3& edge, double y) {
  const double k = (y - g.cy) / g.focalPx;
  const double t = (k * edge.point[2] - edge.point[1]) / (edge.direction[1] - k * edge.direction[2]);
  return edge.point + t * edge.direction;
}

cv::Vec3d atHeight(const Line3& edge, const cv::Vec3d& up, double h) {
  return edge.point + (h - up.dot(edge.point)) / up.dot(edge.direction) * edge.direction;
}

// The front face's disparity on row `y`. Each side's edges give one, and
// a side face that a camera sees beside the front (through a gap, or off to
// one side) moves one of them: widening that camera's silhouette, it makes
// its side's disparity smaller. Which camera sees one shows as the wider of
// the two silhouettes; which side it is, the box's place tells: a camera
// right of a box's left side sees that side, one left of its right side
// that one. The other side's disparity is then the face's (the leaning
// green book from the rack: the left camera sees 4 px of its left cover,
// which put the face 2 cm deep). When the widths agree, or the wider
// camera can see neither side, the face's is the middle of the two. Half
// their difference is its ambiguity, which the 1-sigma carries
// (boxPerturbations) as a uniform spread.
struct FaceDisparity {
  double at = 0, spread = 0;
};

constexpr double kWiderPx = 1.0;  // silhouettes this much wider than the other's show a side face

FaceDisparity faceDisparityOf(const BoxMeasurements& m, double y) {
  const double leftStart = m.lines[kLeftStart].at(y), leftEnd = m.lines[kLeftEnd].at(y);
  const double rightStart = m.lines[kRightStart].at(y), rightEnd = m.lines[kRightEnd].at(y);
  const double start = leftStart - rightStart, end = leftEnd - rightEnd;
  const double spread = std::abs(end - start) / std::sqrt(12.0);
  const double wider = (leftEnd - leftStart) - (rightEnd - rightStart), cx = m.geometry.cx;
  double at = 0.5 * (start + end);
  if (wider > kWiderPx) {           // the left camera sees a side face
    if (rightStart + 0.5 * (start + end) > cx) at = end;  // right of the box's left side: that one
    else if (leftEnd < cx) at = start;                     // left of its right side
  } else if (wider < -kWiderPx) {   // the right camera sees one
    if (rightEnd < cx) at = start;                          // left of the box's right side
    else if (rightStart > cx) at = end;                     // right of its left side
  }
  return {at + m.disparityShift * spread, spread};
}

// A vertical edge of the front face, camera frame: what both cameras see
// of the face. A side face seen beside it only widens one camera's
// silhouette, so at the face's disparity each row takes the inner of the
// two images' edges.
Line3 faceEdge(const BoxMeasurements& m, const Line& left, const Line& right, bool start, const cv::Vec3d& up) {
  std::array<cv::Vec3d, 2> p;
  for (int k = 0; k < 2; ++k) {
    const double y = left.yMid + (k == 0 ? -50.0 : 50.0), d = faceDisparityOf(m, y).at;
    const double x = start ? std::max(left.at(y), right.at(y) + d) : std::min(left.at(y), right.at(y) + d);
    p[k] = rayOf(m.geometry, x, y) * (m.geometry.focalPx * m.geometry.baseline / d);  // the ray at depth f B / d
  }
  cv::Vec3d direction = cv::normalize(p[1] - p[0]);
  if (direction.dot(up) < 0) direction = -direction;
  return {p[0], direction};
}

ShapeParameters fitBox(const BoxMeasurements& m) {
  const cv::Vec3d upCamera = m.mount.rotation.t() * cv::Vec3d(0, 0, 1);
  const Line3 start = faceEdge(m, m.lines[kLeftStart], m.lines[kRightStart], true, upCamera);
  const Line3 end = faceEdge(m, m.lines[kLeftEnd], m.lines[kRightEnd], false, upCamera);
  const cv::Vec3d up = cv::normalize(start.direction + end.direction);
  // The front face's plane holds both edges; its top and bottom are where
  // the rays of the mask's boundary meet it, from the outside in (an
  // occluder cuts columns short, never long).
  cv::Vec3d normal = cv::normalize(up.cross(end.point - start.point));
  if (normal.dot(start.point) > 0) normal = -normal;  // toward the camera
  const auto heightsOf = [&](const std::vector<cv::Point2d>& boundary, bool top) {
    std::vector<double> h;
    for (const cv::Point2d& p : boundary) {
      const cv::Vec3d w = rayOf(m.geometry, p.x, p.y);
      if (std::abs(w.dot(normal)) < 1e-9) continue;
      h.push_back((top ? -1 : 1) * up.dot(normal.dot(start.point) / w.dot(normal) * w));
    }
    if (h.empty()) throw RuntimeFailure("box: its mask's boundary does not meet its front face");
    std::sort(h.begin(), h.end());
    return (top ? -1 : 1) * h[std::size_t(std::lround(m.endQuantile * double(h.size() - 1)))];
  };
  const auto height = [&](const Line3& e, double row) { return up.dot(atRow(m.geometry, e, row)); };
  const bool topSeen = m.frontTopRows[0] > 0;
  const double top = topSeen ? 0.5 * (height(start, m.frontTopRows[0]) + height(end, m.frontTopRows[1]))
                                       : heightsOf(m.silhouetteTop, true);
  const double bottom = heightsOf(m.silhouetteBottom, false);
  const std::array<cv::Vec3d, 4> corners = {atHeight(start, up, top), atHeight(end, up, top),
                                            atHeight(start, up, bottom), atHeight(end, up, bottom)};
  cv::Vec3d x = (corners[1] - corners[0]) + (corners[3] - corners[2]);
  x = cv::normalize(x - x.dot(up) * up);
  cv::Vec3d y = up.cross(x);
  const cv::Vec3d front = 0.25 * (corners[0] + corners[1] + corners[2] + corners[3]);
  if (y.dot(front) < 0) x = -x, y = -y;  // depth away from the camera
  double depth = m.depthPrior + m.depthShift;
  if (topSeen && !m.silhouetteTop.empty()) {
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

// The slope dx/dy that the image of a vertical line (the robot's) has at
// left-image pixel (x, y): a box stands, so its front face's side edges
// are vertical, and the top face's receding edges, which the silhouette
// follows above them when the camera looks down, are not.
double verticalSlopeAt(const RectifiedGeometry& g, const CameraMount& mount, double x, double y) {
  const cv::Vec3d up = mount.rotation.t() * cv::Vec3d(0, 0, 1), ray = rayOf(g, x, y);
  return (up[0] - ray[0] * up[2]) / (up[1] - ray[1] * up[2]);
}

bool nearlyVertical(const EdgeLine& line, const RectifiedGeometry& g, const CameraMount& mount, double maxLean) {
  const double y = 0.5 * (line.yMin + line.yMax);
  const double off = std::abs(std::atan(line.slope) - std::atan(verticalSlopeAt(g, mount, line.at(y), y)));
  return off * 180 / CV_PI <= maxLean;
}

// The rows (y) of the longest block of `on` rows, gaps of up to 3 rows
// bridged: a row of the top face may lie on the front's line by chance.
cv::Range longestBlock(const Silhouette& s, const std::vector<bool>& on) {
  cv::Range best(0, 0), current(0, 0);
  int lastY = 0;
  for (std::size_t i = 0; i < s.rows.size(); ++i) {
    if (!on[i]) continue;
    const int y = s.rows[i].y;
    if (current.empty() || y - lastY > 3) current = cv::Range(y, y + 1);
    current.end = y + 1, lastY = y;
    if (current.size() > best.size()) best = current;
  }
  return best;
}

// One of the front face's four edges (Edge): the line most of its rows
// lie on, among those as vertical as a standing box's edge, fitted on the
// longest block of those rows. Above the front face the silhouette turns
// along the top face when the camera looks down on it, an occluder cuts a
// side elsewhere (the bookend before the green book), and a side face
// that shading only sometimes tells from the front moves a few rows: none
// of them lies on that line.
EdgeLine frontEdge(const Silhouette& s, Edge edge, const RectifiedGeometry& g, const CameraMount& mount,
                   const ReconstructionOptions& o) {
  const RowFilter matched = [](const SilhouetteRow& r) { return r.hasRight; };
  const LineFilter standing = [&](const EdgeLine& l) {
    // A right image's line is seen from the right camera: its x shifts by
    // the disparity, its slope is the same image of the vertical.
    EdgeLine inLeft = l;
    if (edge == kRightStart || edge == kRightEnd) inLeft.offset += s.disparity;
    return nearlyVertical(inLeft, g, mount, o.maxLean);
  };
  const cv::Range block = longestBlock(s, onStraightLine(s, edge, o.edgeTolerance, matched, standing));
  std::vector<cv::Point2d> points;
  for (const SilhouetteRow& r : s.rows)
    if (r.hasRight && r.y >= block.start && r.y < block.end) points.emplace_back(edgeOf(r, edge), r.y);
  const std::optional<EdgeLine> line = fitEdgeLine(points, o.edgeTolerance);
  const char* names[] = {"left image's left", "left image's right", "right image's left", "right image's right"};
  if (!line || line->points < o.minRows)
    throw RuntimeFailure(std::string("box: its ") + names[edge] + " edge is straight and upright over " +
                         std::to_string(line ? line->points : 0) + " rows, fewer than " + std::to_string(o.minRows));
  return *line;
}

// The row where a side's front edge meets the top face's receding edge
// above it, left image: seen from above, the silhouette turns there, at
// the front face's top corner. The turn is the corner even where the grey
// level shows no edge (the shelf above shades the front's top strip as
// dark as the top face). 0 when fewer than 4 rows lie above the front
// edge, or the two lines do not meet within 4 rows of its top.
double cornerRow(const Silhouette& s, const EdgeLine& front, bool start) {
  std::vector<cv::Point2d> above;
  for (const SilhouetteRow& r : s.rows)
    if (r.y < front.yMin - 2) above.emplace_back(start ? r.left0 : r.left1, r.y);
  const std::optional<EdgeLine> receding = fitEdgeLine(above, 1.0);
  if (int(above.size()) < 4 || !receding || std::abs(receding->slope - front.slope) < 0.05) return 0;
  const double y = (receding->offset - front.offset) / (front.slope - receding->slope);
  // The front edge's straight rows reach up to the corner: lines that meet
  // elsewhere are not a front and a top face's edge (a block cut short).
  return std::abs(y - front.yMin) <= 4 ? y : 0;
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

// The front face's extent in one row of one image: the run about the
// silhouette's middle whose grey level stays within `kFaceLevels` of the
// middle's. A side face the camera also sees (a book beside a gap, or off
// to one side of the camera) is shaded otherwise, so its edge with the
// front is a step inside the silhouette: the face's edge moves there.
constexpr double kFaceLevels = 10.0;

std::pair<double, double> faceExtent(const cv::Mat& grey, const cv::Mat& mask, int y, double from, double to) {
  const std::uint8_t* g = grey.ptr<std::uint8_t>(y);
  const std::uint8_t* in = mask.ptr<std::uint8_t>(y);
  const int a = std::max(0, int(std::ceil(from))), b = std::min(grey.cols - 1, int(std::floor(to)));  // its first and last pixel
  if (b - a < 4) return {from, to};
  const int mid = (a + b) / 2, half = std::max(1, int(0.15 * (b - a)));
  std::vector<int> levels;
  for (int x = std::max(a, mid - half); x <= std::min(b, mid + half); ++x) levels.push_back(g[x]);
  std::nth_element(levels.begin(), levels.begin() + std::ptrdiff_t(levels.size() / 2), levels.end());
  const double level = levels[levels.size() / 2];
  int x0 = mid, x1 = mid;
  while (x0 - 1 >= a && in[x0 - 1] && std::abs(g[x0 - 1] - level) <= kFaceLevels) --x0;
  while (x1 + 1 <= b && in[x1 + 1] && std::abs(g[x1 + 1] - level) <= kFaceLevels) ++x1;
  // Within a pixel of the silhouette: the silhouette's own (sub-pixel) edge.
  return {x0 <= a + 1 ? from : refinedEdge(grey, y, x0, true), x1 >= b - 1 ? to : refinedEdge(grey, y, x1, false)};
}

void toFrontFace(Silhouette& s, const ObjectView& view) {
  if (view.leftGrey.empty() || view.rightGrey.empty()) return;
  for (SilhouetteRow& r : s.rows) {
    if (!r.hasRight) continue;
    std::tie(r.left0, r.left1) = faceExtent(view.leftGrey, view.leftMask, r.y, r.left0, r.left1);
    std::tie(r.right0, r.right1) = faceExtent(view.rightGrey, view.rightMask, r.y, r.right0, r.right1);
  }
}

// The mask's boundary at the top (or bottom) over the face's columns
// between its edge lines at `row` (a pixel in from each), one point a
// column. A box's edge is straight, so unlike a rim every column counts.
std::vector<cv::Point2d> faceBoundary(const ObjectView& view, const BoxMeasurements& m, double row, bool top) {
  const double a = m.lines[kLeftStart].at(row), b = m.lines[kLeftEnd].at(row);
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a) - 1;
  std::vector<cv::Point2d> out;
  for (int x = std::max(view.box.x, int(std::ceil(mid - half))); x <= std::min(view.box.br().x - 1, int(mid + half)); ++x)
    for (int k = 0; k < view.box.height; ++k) {
      const int y = top ? view.box.y + k : view.box.br().y - 1 - k;
      if (view.leftMask.at<std::uint8_t>(y, x)) {
        out.emplace_back(x, top ? y - 0.5 : y + 0.5);
        break;
      }
    }
  if (out.empty())
    throw RuntimeFailure("box: its mask has no columns at its " + std::string(top ? "top" : "bottom") +
                         " between its edges (" + std::to_string(a) + " to " + std::to_string(b) + " at row " +
                         std::to_string(row) + ")");
  return out;
}

BoxMeasurements measureBox(const ClassModel& model, const ObjectView& view, const RectifiedGeometry& g,
                           const CameraMount& mount, const ReconstructionOptions& o) {
  Silhouette s = silhouetteOf(view.leftMask, view.rightMask, view.box, view.disparity, o.search, o.edgeTolerance,
                               view.leftGrey, view.rightGrey);
  if (!(s.disparity > 0)) throw RuntimeFailure("box: its masks do not match along the rows, so it has no disparity");
  toFrontFace(s, view);
  // The front face's rows first, by the left image's edges alone: seen
  // from above, the top face's far edge is farther than the front, and an
  // edge's own disparity (the farthest line along the rows) would take it
  // for the object's and the front's upper rows for an occluder's. Then
  // the edges are judged on the front's rows only (the bookend before the
  // green book is still nearer).
  BoxMeasurements m;
  m.geometry = g, m.mount = mount;
  const EdgeLine leftStart = frontEdge(s, kLeftStart, g, mount, o), leftEnd = frontEdge(s, kLeftEnd, g, mount, o);
  const EdgeLine rightStart = frontEdge(s, kRightStart, g, mount, o), rightEnd = frontEdge(s, kRightEnd, g, mount, o);
  m.lines = {lineOf(leftStart, o.edgeFloor), lineOf(leftEnd, o.edgeFloor), lineOf(rightStart, o.edgeFloor),
             lineOf(rightEnd, o.edgeFloor)};
  m.endQuantile = o.boxEndQuantile;
  m.silhouetteTop = faceBoundary(view, m, s.rows.front().y, true);
  m.silhouetteBottom = faceBoundary(view, m, s.rows.back().y, false);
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
    m.frontTopRows = {cornerRow(s, leftStart, true), cornerRow(s, leftEnd, false)};
    if (m.frontTopRows[0] <= 0 || m.frontTopRows[1] <= 0) {
      const double row = m.frontTopRows[0] > 0   ? m.frontTopRows[0]
                         : m.frontTopRows[1] > 0 ? m.frontTopRows[1]
                                                 : frontTopEdge(view, m, firstRow, firstRow + 0.45 * (lastRow - firstRow));
      m.frontTopRows = {row, row};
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
    for (cv::Point2d& p : b.silhouetteTop) p.y -= end;
    if (b.frontTopRows[0] > 0) b.frontTopRows[0] -= end, b.frontTopRows[1] -= end;
  });
  moves.push_back([end](BoxMeasurements& b) {
    for (cv::Point2d& p : b.silhouetteBottom) p.y += end;
  });
  moves.push_back([e](BoxMeasurements& b) {
    b.lines[kLeftStart].mid -= e, b.lines[kRightStart].mid -= e, b.lines[kLeftEnd].mid += e, b.lines[kRightEnd].mid += e;
    for (cv::Point2d& p : b.silhouetteTop) p.y -= e;
    for (cv::Point2d& p : b.silhouetteBottom) p.y += e;
  });
  if (m.frontTopRows[0] <= 0 || m.silhouetteTop.empty())
    moves.push_back([](BoxMeasurements& b) { b.depthShift = b.depthPriorSigma; });
  moves.push_back([](BoxMeasurements& b) { b.disparityShift = 1; });
  return moves;
}

}  // namespace

ShapeEstimate reconstructBox(const ClassModel& model, const ObjectView& view, const RectifiedGeometry& geometry,
                             const CameraMount& mount, const ReconstructionOptions& options) {
  const BoxMeasurements m = measureBox(model, view, geometry, mount, options);
  return propagate<BoxMeasurements>(m, fitBox, boxPerturbations(m, options), 2);
}

}  // namespace fv::detail
