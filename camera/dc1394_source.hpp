#pragma once
// Point Grey Bumblebee2 / Bumblebee XB3 stereo cameras through libdc1394:
// Format7 mode 3, RAW16 (colour) or MONO16, both sensors in one frame.
//
// It never hangs: frames are awaited by poll() on the capture descriptor
// with a timeout, then dequeued with DC1394_CAPTURE_POLICY_POLL (the WAIT
// policy blocks forever when the camera stops sending).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camera/raw16.hpp"
#include "camera/stereo_source.hpp"

namespace fv {

/// One IIDC camera on the bus.
struct IidcCamera {
  std::uint64_t guid = 0;
  int unit = 0;
  std::string vendor;  ///< empty if the camera could not be opened to ask
  std::string model;
  bool stereo = false;  ///< a Bumblebee2 or XB3, by model name
  std::string note;     ///< why vendor/model are unknown, if they are
};

/// Every IIDC camera libdc1394 finds. Empty when there is none, including
/// when no bus backend initialises (no FireWire on the machine). Throws
/// CameraFailure only if the bus is there but enumeration fails.
std::vector<IidcCamera> listIidcCameras();

/// "0x00b09d0100a01a9a" (16 hex digits as printed by formatGuid; the 0x is
/// optional). Throws InvalidInput for anything else or for 0.
std::uint64_t parseGuid(const std::string& text);
std::string formatGuid(std::uint64_t guid);

struct Dc1394Options {
  std::uint64_t guid = 0;  ///< 0: the first camera found
  BayerMethod method = BayerMethod::HqLinear;
  /// The camera's tile register (0x1040) decides unless this is set.
  std::optional<BayerTile> tile;
  /// Point Grey's convention (first image = right camera) is the default;
  /// true swaps, for rigs where the disparity sign says so.
  bool swapLeftRight = false;
  int timeoutMs = 1000;  ///< longest wait for one frame in grab()
  int ringSize = 4;      ///< DMA ring buffers
  /// Format7 bytes per packet; 0 uses the camera's recommended size. A
  /// smaller one needs less ISO bandwidth (and gives fewer frames/s).
  int packetSize = 0;
  /// Before set-up, release all ISO resources and reset the camera: the fix
  /// for a camera left streaming by a process that crashed.
  bool resetOnOpen = false;
  std::shared_ptr<const StereoCalibration> calibration;  ///< attached to frames
};

/// A Bumblebee2/XB3 as a StereoSource. open(): CameraFailure "no IIDC
/// camera found" (or naming the GUID) when there is none; other failures
/// say which step failed and what usually fixes it.
class Dc1394StereoSource : public StereoSource {
 public:
  explicit Dc1394StereoSource(Dc1394Options options = {});
  ~Dc1394StereoSource() override;

  void open() override;
  bool isOpen() const override;
  /// InvalidInput before open(); CameraFailure if no complete frame comes
  /// within timeoutMs.
  StereoFrame grab() override;
  /// Stops transmission, frees the ring and the camera.
  void close() noexcept override;
  std::string description() const override;

  /// Valid after open(): the camera's GUID, tile and per-sensor image size.
  std::uint64_t guid() const;
  BayerTile tile() const;
  cv::Size imageSize() const;

 private:
  struct Device;
  Dc1394Options options_;
  std::unique_ptr<Device> device_;
  std::uint64_t sequence_ = 0;
};

}  // namespace fv
