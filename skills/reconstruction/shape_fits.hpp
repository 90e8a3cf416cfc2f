#pragma once
// Internal to reconstruction: one fit per shape, each in two halves. The
// measurements are what the images say (edge lines, end rows, each with
// its 1-sigma); the fit is a pure function of them, so the uncertainty is
// the fit repeated with each measurement moved by its sigma
// (propagate()).
#include <functional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "base/camera_mount.hpp"
#include "skills/reconstruction/reconstruction.hpp"
#include "skills/reconstruction/silhouette.hpp"

namespace fv::detail {

/// The fitted parameters in the base frame: the shape frame's origin and
/// rotation and the dimensions (dimensionsOf order).
struct ShapeParameters {
  cv::Vec3d position{0, 0, 0};
  cv::Matx33d rotation = cv::Matx33d::eye();
  std::vector<double> dimensions;
};

/// One way to move the measurements by their 1-sigma: applied to a copy.
template <typename Measurements>
using Perturbation = std::function<void(Measurements&)>;

/// The estimate and its 1-sigma: `fit` of `m`, and of `m` moved by each
/// perturbation; the covariance is the sum of the changes' outer products.
/// `mainAxis` picks the axis whose direction's sigma is reported (the
/// column of the rotation).
template <typename Measurements>
ShapeEstimate propagate(const Measurements& m, const std::function<ShapeParameters(const Measurements&)>& fit,
                        const std::vector<Perturbation<Measurements>>& perturbations, int mainAxis);

/// The ray of pixel (u, v) of a rectified camera, unnormalised (z = 1).
cv::Vec3d rayOf(const RectifiedGeometry& g, double u, double v);

/// The unit normal of the plane through a camera's centre and image line
/// `line` (its sign unchosen); the same for either camera of the pair.
cv::Vec3d planeThrough(const RectifiedGeometry& g, const Line& line);

ShapeEstimate reconstructStandingCylinder(const ObjectView& view, const RectifiedGeometry& geometry,
                                          const CameraMount& mount, const ReconstructionOptions& options);
ShapeEstimate reconstructLyingBar(const ObjectView& view, const RectifiedGeometry& geometry,
                                  const CameraMount& mount, const ReconstructionOptions& options);
ShapeEstimate reconstructBox(const ClassModel& model, const ObjectView& view, const RectifiedGeometry& geometry, const CameraMount& mount,
                             const ReconstructionOptions& options);

// --- propagate ------------------------------------------------------------

inline Eigen::VectorXd flatten(const ShapeParameters& p) {
  Eigen::VectorXd v(12 + p.dimensions.size());
  for (int i = 0; i < 3; ++i) v[i] = p.position[i];
  for (int i = 0; i < 9; ++i) v[3 + i] = p.rotation.val[i];
  for (std::size_t i = 0; i < p.dimensions.size(); ++i) v[12 + Eigen::Index(i)] = p.dimensions[i];
  return v;
}

ShapeEstimate estimateOf(const ShapeParameters& best, const std::vector<Eigen::VectorXd>& changes, int mainAxis);

template <typename Measurements>
ShapeEstimate propagate(const Measurements& m, const std::function<ShapeParameters(const Measurements&)>& fit,
                        const std::vector<Perturbation<Measurements>>& perturbations, int mainAxis) {
  const ShapeParameters best = fit(m);
  const Eigen::VectorXd base = flatten(best);
  std::vector<Eigen::VectorXd> changes;
  for (const Perturbation<Measurements>& move : perturbations) {
    Measurements moved = m;
    move(moved);
    changes.push_back(flatten(fit(moved)) - base);
  }
  return estimateOf(best, changes, mainAxis);
}

}  // namespace fv::detail
