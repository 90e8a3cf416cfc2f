#include "skills/reconstruction/reconstruction.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "base/english.hpp"
#include "base/errors.hpp"
#include "base/rect_text.hpp"
#include "skills/features/object_features.hpp"
#include "skills/reconstruction/shape_fits.hpp"
#include "skills/reconstruction/silhouette.hpp"

namespace fv {
namespace detail {

cv::Vec3d rayOf(const RectifiedGeometry& g, double u, double v) {
  return {(u - g.cx) / g.focalPx, (v - g.cy) / g.focalPx, 1.0};
}

cv::Vec3d planeThrough(const RectifiedGeometry& g, const Line& line) {
  const cv::Vec3d r1 = rayOf(g, line.at(line.yMid - 50), line.yMid - 50);
  const cv::Vec3d r2 = rayOf(g, line.at(line.yMid + 50), line.yMid + 50);
  return cv::normalize(r1.cross(r2));
}

ShapeEstimate estimateOf(const ShapeParameters& best, const std::vector<Eigen::VectorXd>& changes, int mainAxis) {
  ShapeEstimate e;
  e.position = best.position;
  e.rotation = best.rotation;
  e.dimensions = best.dimensions;
  const Eigen::Index n = 12 + Eigen::Index(best.dimensions.size());
  Eigen::MatrixXd covariance = Eigen::MatrixXd::Zero(n, n);
  for (const Eigen::VectorXd& g : changes) covariance += g * g.transpose();
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) e.positionCovariance(i, k) = covariance(i, k);
  for (int i = 0; i < 3; ++i) e.positionSigma[i] = std::sqrt(covariance(i, i));
  double axisVariance = 0;  // a unit vector's change is across it: its length is the angle
  for (int row = 0; row < 3; ++row) axisVariance += covariance(3 + 3 * row + mainAxis, 3 + 3 * row + mainAxis);
  e.axisSigmaDegrees = std::sqrt(axisVariance) * 180.0 / CV_PI;
  for (std::size_t i = 0; i < best.dimensions.size(); ++i)
    e.dimensionSigmas.push_back(std::sqrt(covariance(12 + Eigen::Index(i), 12 + Eigen::Index(i))));
  return e;
}

}  // namespace detail

namespace {

int mainAxisOf(ShapeKind kind) { return kind == ShapeKind::LyingBar ? 0 : 2; }

void checkView(const ObjectView& v, const RectifiedGeometry& geometry, const CameraMount& mount) {
  if (v.leftMask.empty() || v.leftMask.type() != CV_8UC1 || v.rightMask.type() != CV_8UC1 ||
      v.leftMask.size() != v.rightMask.size())
    throw InvalidInput("reconstruction: expected two masks of one size, 8-bit one-channel, got " +
                       sizeText(v.leftMask.size()) + " and " + sizeText(v.rightMask.size()));
  if (v.box.empty() || (v.box & cv::Rect(cv::Point(), v.leftMask.size())) != v.box)
    throw InvalidInput("reconstruction: the object's box " + toString(v.box) + " is empty or leaves the " +
                       sizeText(v.leftMask.size()) + " masks");
  if (!(v.disparity > 0) || !(v.disparity < v.leftMask.cols))
    throw InvalidInput("reconstruction: expected the object's disparity in (0, " + std::to_string(v.leftMask.cols) +
                       ") px, the masks' width, got " + std::to_string(v.disparity));
  geometry.validate();
  requireRigid(mount, "reconstruction's camera mount");
}

// The class's feature points: model units scaled by the dimensions, placed
// on the shape (class_model.hpp, FeaturePoint).
cv::Vec3d scaled(ShapeKind kind, const cv::Point3d& at, const std::vector<double>& d) {
  switch (kind) {
    case ShapeKind::StandingCylinder: return {at.x * d[0], at.y * d[0], at.z * d[1]};
    case ShapeKind::LyingBar: return {at.x * d[1], at.y * d[0], at.z * d[0]};
    case ShapeKind::Box: return {at.x * d[0] / 2, at.y * d[1] / 2, at.z * d[2] / 2};
  }
  return {};
}

std::string rangeProblem(const ClassModel& model, const ShapeEstimate& e) {
  const std::vector<std::string>& names = dimensionsOf(model.shape);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const SizeRange& range = model.sizes.at(names[i]);
    if (!std::isfinite(e.dimensions[i]) || !range.holds(e.dimensions[i]))
      return names[i] + " " + fixed(e.dimensions[i] * 100, 1) + " cm is outside " + withArticle(model.name) +
             "'s " + fixed(range.min * 100, 1) + "-" + fixed(range.max * 100, 1) + " cm";
  }
  return {};
}

// A piece continues the object when its own edges lie where the object's
// edges' disparity, along the rows (seen from above a bottle's top is
// nearer than its foot), puts them at the piece's rows.
bool continuesObject(const ObjectView& v, const detail::EdgeLine& own, const cv::Rect& piece, const ReconstructionOptions& o) {
  const detail::Silhouette s = detail::silhouetteOf(v.leftMask, v.rightMask, piece, v.disparity, o.search, o.edgeTolerance);
  const std::optional<detail::EdgeLine> line = detail::ownDisparityLine(s, o.edgeTolerance);
  if (!line || line->points < 4) return false;
  const double y = piece.y + 0.5 * piece.height;
  return std::abs(line->at(y) - own.at(y)) <= std::max(2 * o.edgeTolerance, 0.02 * own.at(y));
}

ObjectView withPieces(const ObjectView& v, const ReconstructionOptions& o) {
  if (v.pieces.empty()) return v;
  const std::optional<detail::EdgeLine> own = detail::ownDisparityLine(
      detail::silhouetteOf(v.leftMask, v.rightMask, v.box, v.disparity, o.search, o.edgeTolerance), o.edgeTolerance);
  if (!own) return v;
  // groupParts joins by place those whose disparity is known: the ones
  // that continue the object are given its own.
  std::vector<Blob> blobs(1);
  blobs[0].bbox = v.box;
  std::vector<std::optional<double>> disparities{v.disparity};
  for (const cv::Rect& piece : v.pieces) {
    if (piece.empty() || (piece & cv::Rect(cv::Point(), v.leftMask.size())) != piece) continue;
    Blob b;
    b.bbox = piece;
    blobs.push_back(b);
    disparities.push_back(continuesObject(v, *own, piece, o) ? std::optional<double>(v.disparity) : std::nullopt);
  }
  ObjectView out = v;
  for (std::size_t k : groupParts(blobs, disparities)) out.box |= blobs[k].bbox;
  out.pieces.clear();
  return out;
}

}  // namespace

cv::Vec3d ShapeEstimate::mainAxis() const {
  const int k = mainAxisOf(shape);
  return {rotation(0, k), rotation(1, k), rotation(2, k)};
}

ShapeEstimate reconstruct(const ClassModel& model, const ObjectView& given, const RectifiedGeometry& geometry,
                          const CameraMount& mount, const ReconstructionOptions& options) {
  checkView(given, geometry, mount);
  const ObjectView view = withPieces(given, options);
  ShapeEstimate e;
  switch (model.shape) {
    case ShapeKind::StandingCylinder: e = detail::reconstructStandingCylinder(view, geometry, mount, options); break;
    case ShapeKind::LyingBar: e = detail::reconstructLyingBar(view, geometry, mount, options); break;
    case ShapeKind::Box: e = detail::reconstructBox(model, view, geometry, mount, options); break;
  }
  e.cls = model.name;
  e.shape = model.shape;
  e.featurePoints = featurePointsOf(model, e.position, e.rotation, e.dimensions);
  e.outOfRange = rangeProblem(model, e);
  return e;
}

std::vector<cv::Vec3d> featurePointsOf(const ClassModel& model, const cv::Vec3d& position,
                                       const cv::Matx33d& rotation, const std::vector<double>& dimensions) {
  if (dimensions.size() != dimensionsOf(model.shape).size())
    throw InvalidInput("feature points of " + model.name + ": expected " +
                       std::to_string(dimensionsOf(model.shape).size()) + " dimensions, got " +
                       std::to_string(dimensions.size()));
  std::vector<cv::Vec3d> out;
  for (const FeaturePoint& p : model.featurePoints)
    out.push_back(position + rotation * scaled(model.shape, p.at, dimensions));
  return out;
}

std::string shapeWords(const ShapeEstimate& e) {
  const auto cm = [](double metres) { return fixed(100 * metres, 1) + " cm"; };
  const std::vector<double>& d = e.dimensions;
  if (d.size() != dimensionsOf(e.shape).size()) return toString(e.shape);
  switch (e.shape) {
    case ShapeKind::StandingCylinder: return "a standing cylinder " + cm(d[1]) + " high, " + cm(2 * d[0]) + " across";
    case ShapeKind::LyingBar: return "a bar " + cm(d[1]) + " long, " + cm(2 * d[0]) + " thick";
    case ShapeKind::Box: return "a box " + cm(d[2]) + " high, " + cm(d[0]) + " wide, " + cm(d[1]) + " deep";
  }
  return {};
}

std::string whereInWords(const ShapeEstimate& e) {
  const double sigma = std::max({e.positionSigma[0], e.positionSigma[1], e.positionSigma[2]});
  return "(" + fixed(e.position[0], 3) + ", " + fixed(e.position[1], 3) + ", " + fixed(e.position[2], 3) +
         ") m in the robot's frame (+-" + fixed(1000 * sigma, 0) + " mm), " + shapeWords(e);
}

ShapeEstimate transformed(const ShapeEstimate& e, const CameraMount& frame) {
  ShapeEstimate out = e;
  out.position = frame.toBase(e.position);
  out.rotation = frame.rotation * e.rotation;
  for (cv::Vec3d& p : out.featurePoints) p = frame.toBase(p);
  // The uncertainty's ellipsoid turns with the frame.
  out.positionCovariance = frame.rotation * e.positionCovariance * frame.rotation.t();
  for (int i = 0; i < 3; ++i) out.positionSigma[i] = std::sqrt(out.positionCovariance(i, i));
  return out;
}

}  // namespace fv
