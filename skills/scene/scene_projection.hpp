#pragma once
// The scene's shapes as the left camera sees them: each primitive's edges
// projected into the rectified left image, so that the HMI can draw what
// the arm will reach for over what the camera shows.
#include <vector>

#include <opencv2/core.hpp>

#include "base/camera_mount.hpp"
#include "skills/scene/planning_scene.hpp"
#include "skills/stereo/stereo.hpp"

namespace fv::planning {

/// A connected piece of an outline, image pixels.
using Polyline = std::vector<cv::Point2d>;

/// The outline of `primitive` (base frame) in the left image of a camera
/// mounted at `mount` (base <- left camera) with `geometry`: a box's twelve
/// edges, a cylinder's two end circles and its two silhouette lines (the
/// generators whose tangent planes pass through the camera's centre). The
/// parts of an edge less than 1 cm in front of the camera, or behind it,
/// are left out, so a polyline may be split or missing; nothing is clipped
/// to the image. InvalidInput for an unknown geometry or a mount that is
/// not rigid.
std::vector<Polyline> outlineInImage(const Primitive& primitive, const CameraMount& mount,
                                     const RectifiedGeometry& geometry);

}  // namespace fv::planning
