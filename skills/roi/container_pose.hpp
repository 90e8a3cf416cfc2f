#pragma once
// The geometry behind a container ROI (container.cpp does the matching):
// the sanity check of the model's projected quadrilateral, the model's pose
// from its metric size, and the container's 3D box projected and clipped.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "skills/roi/container.hpp"

namespace fv {

/// The model image's corners (0,0), (w,0), (w,h), (0,h) through H, or
/// nullopt when H sends one of them to or beyond the horizon (w <= 0).
std::optional<std::array<cv::Point2d, 4>> projectModelCorners(const cv::Matx33d& H,
                                                              const cv::Size& modelSize);

/// Why the quadrilateral H makes of the model is not a plausible view of a
/// flat picture (crosses the horizon, not convex, an angle outside
/// [a, 180 - a], too small), or nullopt when it is.
std::optional<std::string> quadProblem(const cv::Matx33d& H, const cv::Size& modelSize,
                                       const FindOptions& options);

struct ModelPose {
  cv::Vec3d rvec, tvec;  ///< model frame -> camera frame
};

/// The model's pose from its four corners in the image and its metric size
/// (planar PnP, IPPE). NotFound when the model comes out behind the camera.
ModelPose modelPose(const std::array<cv::Point2d, 4>& corners, const cv::Size2d& metricSize,
                    const Intrinsics& intrinsics);

/// The part of the box in front of the camera (its vertices with z >= 1 cm
/// and where its edges cross that plane), projected. A convex solid's
/// bounding rectangle is that of these points. NotFound when none is.
std::vector<cv::Point2d> projectBox(const cv::Point3d& boxMin, const cv::Point3d& boxMax,
                                    const ModelPose& pose, const Intrinsics& intrinsics);

/// The bounding rectangle of `points`, clipped to the image. NotFound when
/// nothing of it is inside.
cv::Rect clippedBounds(const std::vector<cv::Point2d>& points, const cv::Size& imageSize);

}  // namespace fv
