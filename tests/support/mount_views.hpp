#pragma once
// Chessboard views for calibrate-mount with a known mount: the board's
// plane drawn exactly through its homography into a rectified camera,
// with sensor noise, at gripper poses a known mount and a known grip
// explain (tests/unit/test_mount_calibration.cpp, the CLI's test).
#include <string>
#include <utility>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "base/camera_mount.hpp"
#include "camera/mount_calibration.hpp"

namespace fv::test::mount_views {

inline constexpr double kF = 820, kCx = 511.5, kCy = 383.5;
inline constexpr double kSquare = 0.03;
inline const ChessboardSpec kBoard{cv::Size(7, 5), kSquare};

inline cv::Matx33d turn(const cv::Vec3d& axis, double degrees) {
  cv::Matx33d r;
  cv::Rodrigues(cv::normalize(axis) * (degrees * CV_PI / 180), r);
  return r;
}

/// The rack's mount: 30 degrees down, 1.25 m up, a little to the left.
inline CameraMount trueMount() {
  return {levelCameraMount().rotation * turn({1, 0, 0}, -30), {-0.2, 0.05, 1.25}};
}

/// How the gripper holds the board: gripper <- board.
inline CameraMount trueGrip() { return {turn({1, 1, 0}, 40), {0.01, -0.02, 0.12}}; }

/// The board drawn as the camera sees it at `board` (camera <- board): a
/// 40 px a square texture, black and white squares in a white border,
/// warped by the plane's homography; grey around, noise on top.
inline cv::Mat drawView(const CameraMount& board, cv::RNG& rng) {
  constexpr int kTexel = 40;
  const int cols = kBoard.innerCorners.width + 3, rows = kBoard.innerCorners.height + 3;  // border of one square
  cv::Mat texture(rows * kTexel, cols * kTexel, CV_8UC1, cv::Scalar(255));
  for (int j = 1; j < rows - 1; ++j)
    for (int i = 1; i < cols - 1; ++i)
      if ((i + j) % 2 == 0) texture(cv::Rect(i * kTexel, j * kTexel, kTexel, kTexel)).setTo(0);
  // Texture pixel -> board metres (inner corner (0,0) sits two squares in).
  const double m = kSquare / kTexel;
  const cv::Matx33d toBoard(m, 0, -2 * kSquare, 0, m, -2 * kSquare, 0, 0, 1);
  const cv::Matx33d k(kF, 0, kCx, 0, kF, kCy, 0, 0, 1);
  const cv::Matx33d plane(board.rotation(0, 0), board.rotation(0, 1), board.translation[0],  //
                          board.rotation(1, 0), board.rotation(1, 1), board.translation[1],  //
                          board.rotation(2, 0), board.rotation(2, 1), board.translation[2]);
  cv::Mat image(768, 1024, CV_8UC1, cv::Scalar(128)), noise(image.size(), CV_16SC1);
  cv::warpPerspective(texture, image, cv::Mat(k * plane * toBoard), image.size(), cv::INTER_AREA, cv::BORDER_TRANSPARENT);
  rng.fill(noise, cv::RNG::NORMAL, 0, 2);
  cv::Mat out;
  cv::add(image, noise, out, cv::noArray(), CV_8UC1);
  return out;
}

/// A view with the board at `board` in the camera: the gripper is where
/// the mount and the grip put it (base <- gripper = mount . board . grip^-1).
inline MountView viewAt(const CameraMount& board, int index, cv::RNG& rng) {
  const CameraMount gripper = compose(trueMount(), compose(board, inverse(trueGrip())));
  return {drawView(board, rng), gripper.rotation, gripper.translation, "view " + std::to_string(index)};
}

/// The board 0.75 m in front of the camera, turned about several axes.
inline std::vector<MountView> goodViews() {
  cv::RNG rng(7);
  std::vector<MountView> views;
  const std::vector<std::pair<cv::Vec3d, double>> turns{{{1, 0, 0}, 0},   {{1, 0, 0}, 25}, {{1, 0, 0}, -25},
                                                         {{0, 1, 0}, 25}, {{0, 1, 0}, -25}, {{1, 1, 0}, 20},
                                                         {{0, 0, 1}, 30}, {{1, -1, 0}, 20}};
  for (std::size_t i = 0; i < turns.size(); ++i) {
    const cv::Vec3d at(-0.08 + 0.02 * double(i % 3), -0.06 + 0.02 * double(i % 2), 0.72 + 0.02 * double(i % 4));
    views.push_back(viewAt({turn(turns[i].first, turns[i].second), at}, int(i), rng));
  }
  return views;
}

}  // namespace fv::test::mount_views
