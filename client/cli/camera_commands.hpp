#pragma once
// `friend-vision camera list` and `friend-vision calibrate`.
#include <iosfwd>
#include <string>

namespace CLI { class App; }

namespace fv {

struct CalibrateRequest {
  std::string left, right;  ///< globs, files or folders (camera/file_source.hpp)
  std::string board;        ///< "COLSxROWS" inner corners
  double square = 0.0;      ///< square side, metres
  std::string out;          ///< calibration YAML to write
  bool json = false;
};

/// Lists the IIDC cameras on the buses. Throws CameraFailure
/// ("no IIDC camera found") when there is none.
void runCameraList(bool json, std::ostream& out);

/// Chessboard stereo calibration to a YAML file the camera sources load.
void runCalibrate(const CalibrateRequest& request, std::ostream& out);

/// Adds both commands to the CLI.
void addCameraCommands(CLI::App& app);

}  // namespace fv
