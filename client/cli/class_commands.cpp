#include "client/cli/class_commands.hpp"

#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "base/english.hpp"
#include "worldmodel/world_model.hpp"

namespace fv {
namespace {

std::string sizeRangeText(const SizeRange& r) { return fixed(r.min, 3) + "-" + fixed(r.max, 3) + " m"; }

std::string unitsText(const cv::Point3d& p) { return "(" + fixed(p.x, 2) + ", " + fixed(p.y, 2) + ", " + fixed(p.z, 2) + ")"; }

std::string classLine(const ClassModel& m) {
  std::string sizes, points;
  for (const std::string& d : dimensionsOf(m.shape)) sizes += (sizes.empty() ? "" : ", ") + d + " " + sizeRangeText(m.sizes.at(d));
  for (const FeaturePoint& p : m.featurePoints) points += (points.empty() ? "" : ", ") + p.name;
  const cv::Vec3d& r = m.grasp.rpyDegrees;
  return m.name + ": " + toString(m.shape) + "; " + sizes + "; feature points: " + points + "; grasp at " +
         unitsText(m.grasp.position) + ", roll pitch yaw " + fixed(r[0], 0) + " " + fixed(r[1], 0) + " " +
         fixed(r[2], 0) + " degrees";
}

nlohmann::json classJson(const ClassModel& m) {
  nlohmann::json sizes = nlohmann::json::object(), points = nlohmann::json::array();
  for (const auto& [dimension, range] : m.sizes) sizes[dimension] = {range.min, range.max};
  for (const FeaturePoint& p : m.featurePoints) points.push_back({{"name", p.name}, {"at", {p.at.x, p.at.y, p.at.z}}});
  const cv::Vec3d& r = m.grasp.rpyDegrees;
  return {{"name", m.name},
          {"shape", toString(m.shape)},
          {"sizes_m", sizes},
          {"feature_points", points},
          {"grasp", {{"position", {m.grasp.position.x, m.grasp.position.y, m.grasp.position.z}}, {"rpy_degrees", {r[0], r[1], r[2]}}}}};
}

}  // namespace

void runClasses(const ClassesRequest& request, std::ostream& out) {
  WorldModelOptions options;
  options.classes = request.folder;
  WorldModel world(":memory:", options);
  std::vector<ClassModel> chosen = world.classModels();
  if (!request.name.empty()) chosen = {world.classModel(request.name)};
  if (request.json) {
    nlohmann::json all = nlohmann::json::array();
    for (const ClassModel& m : chosen) all.push_back(classJson(m));
    out << all.dump() << "\n";
    return;
  }
  for (const ClassModel& m : chosen) out << classLine(m) << "\n";
}

void addClassCommands(CLI::App& app) {
  auto request = std::make_shared<ClassesRequest>();
  CLI::App* cmd = app.add_subcommand("classes", "The object classes the World Model knows: shape, sizes, feature points, grasp");
  cmd->add_option("NAME", request->name, "one class (default: every one)");
  cmd->add_option("--classes", request->folder, "a folder of class model files to read instead of the shipped ones");
  cmd->add_flag("--json", request->json, "print the models as JSON");
  cmd->callback([request] { runClasses(*request, std::cout); });
}

}  // namespace fv
