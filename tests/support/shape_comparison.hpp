#pragma once
// One reconstructed shape against the renderer's truth of its object
// (client/cli/shape_truth.hpp): the errors the issues' figures are in.
#include <cmath>
#include <string>
#include <vector>

#include "client/cli/shape_truth.hpp"
#include "skills/reconstruction/reconstruction.hpp"

namespace fv::test {

struct Comparison {
  std::string what;  ///< scene, lighting, object
  ShapeKind shape;
  ShapeEstimate estimate;
  TruthShape truth;

  double positionError() const { return cv::norm(estimate.position - truth.position); }
  double axisError() const {
    return angleDegrees(estimate.mainAxis(), truth.mainAxis(shape), shape == ShapeKind::LyingBar);
  }
  double worstPointError() const {
    double worst = 0;
    for (std::size_t i = 0; i < truth.featurePoints.size(); ++i)
      worst = std::max(worst, cv::norm(estimate.featurePoints[i] - truth.featurePoints[i]));
    return worst;
  }
  /// Each parameter's error over its sigma: position x y z, the
  /// dimensions, the axis.
  std::vector<double> zScores() const {
    std::vector<double> z;
    for (int i = 0; i < 3; ++i) z.push_back(std::abs(estimate.position[i] - truth.position[i]) / estimate.positionSigma[i]);
    for (std::size_t i = 0; i < truth.dimensions.size(); ++i)
      z.push_back(std::abs(estimate.dimensions[i] - truth.dimensions[i]) / estimate.dimensionSigmas[i]);
    z.push_back(axisError() / estimate.axisSigmaDegrees);
    return z;
  }
};

}  // namespace fv::test
