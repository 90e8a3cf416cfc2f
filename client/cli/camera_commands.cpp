#include "client/cli/camera_commands.hpp"

#include <iomanip>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "base/errors.hpp"
#include "camera/calibration.hpp"
#include "camera/dc1394_source.hpp"
#include "camera/errors.hpp"
#include "camera/file_source.hpp"

namespace fv {

void runCameraList(bool json, std::ostream& out) {
  const std::vector<IidcCamera> cameras = listIidcCameras();
  if (cameras.empty())
    throw CameraFailure("no IIDC camera found: check the FireWire cable, power and the "
                        "permissions of /dev/fw*");
  if (json) {
    nlohmann::json list = nlohmann::json::array();
    for (const IidcCamera& c : cameras)
      list.push_back({{"guid", formatGuid(c.guid)}, {"unit", c.unit}, {"vendor", c.vendor},
                      {"model", c.model}, {"stereo", c.stereo}, {"note", c.note}});
    out << nlohmann::json{{"cameras", list}}.dump() << "\n";
    return;
  }
  for (const IidcCamera& c : cameras)
    out << formatGuid(c.guid) << "  unit " << c.unit << "  " << c.vendor << " " << c.model
        << (c.stereo ? "  (stereo)" : "") << (c.note.empty() ? "" : "  " + c.note) << "\n";
}

void runCalibrate(const CalibrateRequest& request, std::ostream& out) {
  if (!(request.square > 0.0))
    throw InvalidInput("--square must be the chessboard square side in metres, above 0, got " +
                       std::to_string(request.square));
  const ChessboardSpec board{parseBoardSize(request.board), request.square};
  const StereoCalibration c =
      calibrateStereo(expandImageFiles(request.left), expandImageFiles(request.right), board);
  saveCalibration(c, request.out);
  if (request.json) {
    out << nlohmann::json{{"rms", c.rms},           {"baseline", c.baseline},
                          {"focal_px", c.focalPx},  {"pairs_used", c.pairsUsed},
                          {"skipped", c.skipped},   {"image_size", {c.imageSize.width, c.imageSize.height}},
                          {"file", request.out}}
               .dump()
        << "\n";
    return;
  }
  out << std::fixed << "calibrated from " << c.pairsUsed << " pairs (" << c.skipped.size()
      << " skipped): RMS reprojection error " << std::setprecision(3) << c.rms << " px, baseline "
      << std::setprecision(4) << c.baseline << " m, focal length " << std::setprecision(1)
      << c.focalPx << " px\nwritten to " << request.out << "\n";
}

void addCameraCommands(CLI::App& app) {
  CLI::App* camera = app.add_subcommand("camera", "The stereo camera");
  camera->require_subcommand(1);
  CLI::App* list = camera->add_subcommand("list", "List the IIDC (FireWire) cameras found");
  auto listJson = std::make_shared<bool>(false);
  list->add_flag("--json", *listJson, "print the list as JSON");
  list->callback([listJson] { runCameraList(*listJson, std::cout); });

  auto request = std::make_shared<CalibrateRequest>();
  CLI::App* cal = app.add_subcommand("calibrate", "Chessboard stereo calibration to a YAML file");
  cal->add_option("--left", request->left, "left images: glob, file or folder")->required();
  cal->add_option("--right", request->right, "right images, in the same order")->required();
  cal->add_option("--board", request->board, "inner corners COLSxROWS, e.g. 9x6")->required();
  cal->add_option("--square", request->square, "square side in metres")->required();
  cal->add_option("--out", request->out, "calibration YAML to write")->required();
  cal->add_flag("--json", request->json, "print rms, baseline, focal_px, pairs_used as JSON");
  cal->callback([request] { runCalibrate(*request, std::cout); });
}

}  // namespace fv
