#pragma once
// Where a rendered scene's container truly is, as the catalogue's model
// frame in the robot base's: what a container's placed parts are held to.
#include <algorithm>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "base/camera_mount.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "skills/roi/container_parts.hpp"

namespace fv::test {

/// The model frame the truth knows: origin at the model image's top-left
/// corner, x toward its top-right, y toward its bottom-left (left camera
/// frame), then into the base frame.
inline CameraMount trueModelToBase(const SceneTruth& t) {
  const cv::Vec3d tl(t.modelCorners[0]), tr(t.modelCorners[1]), bl(t.modelCorners[3]);
  const cv::Vec3d x = cv::normalize(tr - tl), y = cv::normalize(bl - tl), z = x.cross(y);
  const CameraMount modelToCamera{cv::Matx33d(x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]), tl};
  return compose(t.mount, modelToCamera);
}

/// The farthest a corner of `found` lies from the same corner of `wanted`, metres.
inline double worstCornerDistance(const PlacedBox& found, const PlacedBox& wanted) {
  double worst = 0;
  const std::vector<cv::Vec3d> a = found.corners(), b = wanted.corners();
  for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, cv::norm(a[k] - b[k]));
  return worst;
}

/// The deepest `part` goes into an object of `truth` (<= 0: none), each
/// expected within 1 mm: the objects stand on the shelves, their boxes
/// touch, and 1 mm is a found pose's error pressing one in.
inline double expectCutsNoObject(const PlacedBox& part, const SceneTruth& truth) {
  double deepest = -1;
  for (const ObjectTruth& o : truth.objects) {
    const double depth = overlapDepth(part, {o.name, cv::Vec3d(o.baseCentre), o.baseRotation, o.size});
    EXPECT_LE(depth, 0.001) << part.name << " cuts " << o.name;
    deepest = std::max(deepest, depth);
  }
  return deepest;
}

/// Each of `found` within 1 cm of the same part of `wanted` at every corner
/// and cutting no object of `truth`; the worst corner's distance.
inline double expectPartsWithinOneCentimetre(const std::vector<PlacedBox>& found, const std::vector<PlacedBox>& wanted,
                                             const SceneTruth& truth) {
  double worst = 0;
  for (std::size_t k = 0; k < found.size() && k < wanted.size(); ++k) {
    SCOPED_TRACE(wanted[k].name);
    const double corner = worstCornerDistance(found[k], wanted[k]);
    EXPECT_LE(corner, 0.010) << "a corner " << 1000 * corner << " mm from the truth";
    worst = std::max(worst, corner);
    expectCutsNoObject(found[k], truth);
  }
  return worst;
}

}  // namespace fv::test
