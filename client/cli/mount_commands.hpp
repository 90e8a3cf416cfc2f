#pragma once
// `friend-vision calibrate-mount`: the camera mount, eye to hand, from
// views of a chessboard the gripper holds at known poses (docs/cli.md).
#include <iosfwd>
#include <string>

namespace CLI {
class App;
}

namespace fv {

struct CalibrateMountRequest {
  std::string views;        ///< YAML: views: [{image, rotation (9, base <- gripper), translation (3, m)}]
  std::string calibration;  ///< the stereo calibration whose rectified left camera took the views
  std::string board;        ///< "COLSxROWS" inner corners
  double square = 0.0;      ///< metres
  std::string out;          ///< mount.yml to write
  bool json = false;
};

/// Calibrates, writes the mount and reports it with its residual.
/// InvalidInput naming the file and key for a views file that cannot be
/// read, and calibrateMount's reasons for a set that cannot tell the mount.
void runCalibrateMount(const CalibrateMountRequest& request, std::ostream& out);

void addMountCommands(CLI::App& app);

}  // namespace fv
