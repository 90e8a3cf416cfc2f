#pragma once
// Where the camera sits on the robot: the rigid transform from the left
// camera's frame (x right, y down, z along the optical axis; metres) to the
// robot base's frame, in a file of its own beside the calibration
// (`mount.yml`). On FRIEND II the Bumblebee sits on a rack behind the
// user's head and looks down; positions and shapes for the arm are in the
// base frame, heights along the base's vertical.
#include <string>

#include <opencv2/core.hpp>

namespace fv {

struct CameraMount {
  cv::Matx33d rotation = cv::Matx33d::eye();  ///< base <- camera
  cv::Vec3d translation{0, 0, 0};              ///< the camera's origin in the base frame, metres

  /// A point of the camera frame in the base frame.
  cv::Vec3d toBase(const cv::Vec3d& camera) const { return rotation * camera + translation; }
  /// A direction (an axis) of the camera frame in the base frame.
  cv::Vec3d directionToBase(const cv::Vec3d& camera) const { return rotation * camera; }
  /// The base's point in the camera frame (the inverse of toBase).
  cv::Vec3d toCamera(const cv::Vec3d& base) const { return rotation.t() * (base - translation); }
  /// The camera's position in the base frame, the same as translation.
  cv::Vec3d cameraCentre() const { return translation; }
};

/// A camera level at the base's origin looking along the base's x (REP
/// 103: x forward, y left, z up): the camera's z is the base's x, its -x
/// the base's y, its -y the base's z. The mount of a pair that names none.
CameraMount levelCameraMount();

/// `outer` after `inner`: a point p goes to outer.toBase(inner.toBase(p)).
/// (The simulator composes a scene's camera pose with its base this way.)
CameraMount compose(const CameraMount& outer, const CameraMount& inner);

/// The transform back: inverse(m).toBase(m.toBase(p)) == p.
CameraMount inverse(const CameraMount& transform);

/// InvalidInput unless `mount` is a rigid transform: every value finite,
/// the rotation orthonormal and proper (R^T R = I and det R = +1 within
/// 1e-6, so no scale, shear or mirror) and the translation within 10 m.
/// `what` names it in the message.
/// `tolerance` loosens the 1e-6 for poses written with fewer digits (a
/// robot controller's, which calibrate-mount reads and orthonormalises).
void requireRigid(const CameraMount& mount, const std::string& what, double tolerance = 1e-6);

/// Writes `mount` (OpenCV YAML: rotation 3x3, translation 3x1, metres).
void saveCameraMount(const CameraMount& mount, const std::string& path);

/// Reads what saveCameraMount wrote; InvalidInput naming the file and the
/// key for one that cannot be read, a missing or malformed key, or a mount
/// that is not rigid.
CameraMount loadCameraMount(const std::string& path);

}  // namespace fv
