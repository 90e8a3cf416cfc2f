#pragma once
// One interface in front of every stereo source (a Bumblebee on FireWire,
// image pairs on disk, ...): open, grab a synchronised pair, close.
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "base/camera_mount.hpp"

namespace fv {

struct StereoCalibration;

/// A camera's own frame of a pair, before decoding: a Bumblebee's RAW16
/// (both sensors' Bayer samples interleaved, 2 bytes a pixel: 1.5 MB for
/// 1024x768 where the decoded BGR pair is 4.7 MB) and how it decodes
/// (camera/raw16.hpp: tile, method, which sensor is first, as text so that
/// this header needs no decoder). decodeRaw16Stereo of it gives exactly the
/// frame's left and right.
struct RawStereo {
  cv::Mat bytes;  ///< CV_8UC2, H rows of W pixels
  std::string tile, method;
  bool firstIsLeft = false;
};

/// One synchronised stereo pair and what is needed to measure with it.
struct StereoFrame {
  cv::Mat left;   ///< CV_8UC3, BGR
  cv::Mat right;  ///< CV_8UC3, BGR, the size of `left`
  /// When the pair was taken; one stamp for both images, since both come
  /// from one exposure (a camera) or one grab call (files).
  std::chrono::system_clock::time_point stamp;
  std::uint64_t sequence = 0;  ///< 0, 1, 2, ... per open()
  /// The calibration the pair belongs to: id (empty if none) and contents
  /// (null if none). `rectified` says whether it has been applied already.
  std::string calibrationId;
  std::shared_ptr<const StereoCalibration> calibration;
  bool rectified = false;
  /// The raw frame `left` and `right` were decoded from, when the source
  /// has one and nothing changed the pixels since (rectification drops it).
  std::shared_ptr<const RawStereo> raw;
  /// Where the left camera sits on the robot (base <- camera): the
  /// simulator's scene says it; a camera's comes with serve --mount, else
  /// it is a level camera at the base's origin.
  CameraMount mount = levelCameraMount();
};

/// A source of stereo pairs. Errors: InvalidInput when used against its
/// contract (grab before open, files that do not pair up), CameraFailure
/// (a RuntimeFailure) when the device fails, NotFound when a finite source
/// has no more pairs.
class StereoSource {
 public:
  virtual ~StereoSource() = default;
  StereoSource() = default;
  StereoSource(const StereoSource&) = delete;
  StereoSource& operator=(const StereoSource&) = delete;

  /// Acquires the device or checks the files; a second open() is a no-op.
  virtual void open() = 0;
  virtual bool isOpen() const = 0;
  /// The next pair. Never blocks for longer than the source's timeout.
  virtual StereoFrame grab() = 0;
  /// Releases everything open() took; safe to call twice or when not open.
  virtual void close() noexcept = 0;
  /// What the source reads from, for messages and logs.
  virtual std::string description() const = 0;
};

}  // namespace fv
