#pragma once
// The camera mount from views of a chessboard the gripper holds, eye to
// hand: the camera stands on its rack, the arm moves the board to known
// poses, and the transform base <- camera that makes every view agree is
// the mount (OpenCV's calibrateHandEye, Tsai-Lenz then refined by Park-
// Martin, with each gripper pose inverted as eye-to-hand asks).
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "base/camera_mount.hpp"
#include "camera/calibration.hpp"

namespace fv {

/// One view: the rectified left image and where the gripper was.
struct MountView {
  cv::Mat image;                    ///< CV_8UC1 or CV_8UC3
  cv::Matx33d gripperRotation;      ///< base <- gripper
  cv::Vec3d gripperTranslation;     ///< metres
  std::string name;                 ///< for messages (a file name)
};

struct MountCalibration {
  CameraMount mount;
  int viewsUsed = 0;
  std::vector<std::string> skipped;  ///< views whose board was not found
  /// px: the board's corners as the mount and the board's fitted place on
  /// the gripper put them, against where each view found them (RMS).
  double reprojectionRms = 0.0;
  /// How far the views disagree on where the board sits on the gripper:
  /// the largest distance (m) and angle (degrees) of one view's from their mean.
  double boardSpreadMetres = 0.0, boardSpreadDegrees = 0.0;
};

/// The mount from `views` of `board` seen by a rectified camera of focal
/// length `f` and principal point (cx, cy) (RectifiedGeometry's). Needs 3
/// views with the board found; InvalidInput when fewer, when a gripper
/// pose is not a rotation (within 1e-4: it is orthonormalised then), or when the motions between the views turn
/// about one axis only (or hardly turn): such a set leaves the mount's
/// position along that axis unknown, and the message says so.
MountCalibration calibrateMount(const std::vector<MountView>& views, const ChessboardSpec& board, double f,
                                double cx, double cy);

}  // namespace fv
