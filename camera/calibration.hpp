#pragma once
// Chessboard stereo calibration (OpenCV calibrateCamera + stereoCalibrate +
// stereoRectify), its YAML file, and rectification of pairs with it.
//
// The factory calibration inside a Bumblebee is only readable with the
// proprietary Triclops SDK, so friend-vision calibrates from chessboard
// pairs and stores the result in a YAML file that sources and skills load.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "camera/raw16.hpp"  // StereoPair

namespace fv {

/// A chessboard: inner corners per row (cols) and per column (rows), e.g.
/// 9x6 for the opencv-doc pairs, and the side of one square in metres.
struct ChessboardSpec {
  cv::Size innerCorners;
  double squareSize = 0.0;
};

/// "9x6" -> cv::Size(9, 6). Throws InvalidInput for anything else, or for
/// fewer than 2 corners either way (no board has them).
cv::Size parseBoardSize(const std::string& text);

/// The result of a stereo calibration, everything in metres and pixels.
/// Camera 1 is the left camera: a point in front of the rig has
/// x_left - x_right > 0 after rectification.
struct StereoCalibration {
  std::string id;             ///< names the calibration in frames and logs
  cv::Size imageSize;         ///< of the images it was made from
  cv::Size board;             ///< inner corners used
  double squareSize = 0.0;    ///< metres
  double rms = 0.0;           ///< stereo RMS reprojection error, pixels
  double baseline = 0.0;      ///< |T|, metres
  double focalPx = 0.0;       ///< focal length of the rectified pair, pixels
  int pairsUsed = 0;          ///< pairs with the board found in both images
  cv::Mat K1, D1, K2, D2;     ///< intrinsics and distortion (CV_64F)
  cv::Mat R, T, E, F;         ///< camera 2 relative to camera 1
  cv::Mat R1, R2, P1, P2, Q;  ///< stereoRectify output
  /// Not saved: pairs (left file) skipped because a board was missing.
  std::vector<std::string> skipped;
};

/// Calibrates from matching lists of left and right image files.
/// InvalidInput: lists empty or of different lengths, a file missing or not
/// an image, images of different sizes, a bad board, or left and right
/// swapped (the "left" camera found to the right of the other).
/// NotFound: the board is in no pair. RuntimeFailure: fewer than 3 pairs.
StereoCalibration calibrateStereo(const std::vector<std::string>& leftFiles,
                                  const std::vector<std::string>& rightFiles,
                                  const ChessboardSpec& board);

/// Writes YAML (cv::FileStorage; the format is in camera/README.md).
/// Throws RuntimeFailure if the file cannot be written.
void saveCalibration(const StereoCalibration& calibration, const std::string& path);

/// Reads what saveCalibration wrote. Throws InvalidInput naming the file and
/// the key when a key is missing or a matrix has the wrong shape.
StereoCalibration loadCalibration(const std::string& path);

/// Lookup tables turning raw pairs of imageSize into rectified ones.
struct RectificationMaps {
  cv::Size imageSize;
  cv::Mat leftX, leftY, rightX, rightY;  ///< initUndistortRectifyMap output
};

/// Builds the maps once; rectifying a pair is then two remaps.
RectificationMaps makeRectificationMaps(const StereoCalibration& calibration);

/// Rectifies a pair (any type; same size as the maps, InvalidInput if not).
StereoPair rectifyPair(const cv::Mat& left, const cv::Mat& right, const RectificationMaps& maps);

}  // namespace fv
