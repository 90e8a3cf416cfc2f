#include "client/cli/mount_commands.hpp"

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "base/data_file.hpp"
#include "base/errors.hpp"
#include "camera/calibration.hpp"
#include "camera/mount_calibration.hpp"
#include "camera/sources/stereo_sources.hpp"

namespace fv {
namespace {

MountView readView(const DataFile& file, const cv::FileNode& node, std::size_t k) {
  const std::string key = "views[" + std::to_string(k) + "]";
  MountView view;
  const std::string image = file.text(node["image"], key + ".image");
  const std::filesystem::path path = std::filesystem::path(file.file()).parent_path() / image;
  view.name = image;
  view.image = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  if (view.image.empty()) file.bad(key + ".image", "cannot read the image '" + path.string() + "'");
  const cv::FileNode rotation = node["rotation"], translation = node["translation"];
  if (!rotation.isSeq() || rotation.size() != 9) file.bad(key + ".rotation", "expected 9 numbers, base <- gripper, row by row");
  if (!translation.isSeq() || translation.size() != 3) file.bad(key + ".translation", "expected 3 numbers, metres");
  for (int i = 0; i < 9; ++i) view.gripperRotation.val[i] = file.number(rotation[i], key + ".rotation");
  for (int i = 0; i < 3; ++i) view.gripperTranslation[i] = file.number(translation[i], key + ".translation");
  return view;
}

std::vector<MountView> readViews(const std::string& path) {
  const DataFile file("mount views", path);
  return file.read([&] {
    const cv::FileNode list = file["views"];
    if (!list.isSeq() || list.size() == 0) file.bad("views", "expected a list of {image, rotation, translation}");
    std::vector<MountView> views;
    for (std::size_t k = 0; k < list.size(); ++k) views.push_back(readView(file, list[int(k)], k));
    return views;
  });
}

}  // namespace

void runCalibrateMount(const CalibrateMountRequest& request, std::ostream& out) {
  if (!(request.square > 0.0))
    throw InvalidInput("--square must be the chessboard square side in metres, above 0, got " + std::to_string(request.square));
  const ChessboardSpec board{parseBoardSize(request.board), request.square};
  const RectifiedGeometry g = geometryOf(loadCalibration(request.calibration));
  const MountCalibration c = calibrateMount(readViews(request.views), board, g.focalPx, g.cx, g.cy);
  saveCameraMount(c.mount, request.out);
  const cv::Vec3d& t = c.mount.translation;
  if (request.json) {
    out << nlohmann::json{{"views_used", c.viewsUsed},
                          {"skipped", c.skipped},
                          {"rms_px", c.reprojectionRms},
                          {"board_spread_m", c.boardSpreadMetres},
                          {"board_spread_deg", c.boardSpreadDegrees},
                          {"translation", {t[0], t[1], t[2]}},
                          {"file", request.out}}
               .dump()
        << "\n";
    return;
  }
  out << std::fixed << "calibrated the mount from " << c.viewsUsed << " views (" << c.skipped.size()
      << " without the board): reprojection RMS " << std::setprecision(3) << c.reprojectionRms
      << " px; the views agree on the board's grip within " << std::setprecision(1) << 1000 * c.boardSpreadMetres
      << " mm and " << std::setprecision(2) << c.boardSpreadDegrees << " degrees\ncamera at (" << std::setprecision(3)
      << t[0] << ", " << t[1] << ", " << t[2] << ") m in the base frame\nwritten to " << request.out << "\n";
}

void addMountCommands(CLI::App& app) {
  auto request = std::make_shared<CalibrateMountRequest>();
  CLI::App* cmd = app.add_subcommand("calibrate-mount", "Where the camera sits on the robot, from chessboard views at known gripper poses");
  cmd->add_option("--views", request->views, "YAML of views: image, rotation (9), translation (3) of the gripper")->required();
  cmd->add_option("--calibration", request->calibration, "the stereo calibration of the camera")->required();
  cmd->add_option("--board", request->board, "inner corners COLSxROWS, e.g. 7x5")->required();
  cmd->add_option("--square", request->square, "square side in metres")->required();
  cmd->add_option("--out", request->out, "mount YAML to write")->required();
  cmd->add_flag("--json", request->json, "print views_used, rms_px, the spreads and the translation as JSON");
  cmd->callback([request] { runCalibrateMount(*request, std::cout); });
}

}  // namespace fv
