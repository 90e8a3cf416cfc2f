// A stereo calibration file (camera/calibration.hpp) through
// loadCalibration: a calibration, or InvalidInput naming the file and key.
#include "base/errors.hpp"
#include "camera/calibration.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fv::fuzz::scratchFile(data, size, ".yml");
  try {
    const fv::StereoCalibration calibration = fv::loadCalibration(path);
    if (calibration.imageSize.width <= 0 || calibration.imageSize.height <= 0)
      fv::fuzz::finding("a calibration of an empty image size was accepted");
  } catch (const fv::InvalidInput&) {
  }
  return 0;
}
