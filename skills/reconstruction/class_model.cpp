#include "skills/reconstruction/class_model.hpp"

#include <cmath>

#include "base/data_file.hpp"
#include "base/errors.hpp"

namespace fv {
namespace {

constexpr double kMaxSizeMetres = 10;  ///< nothing FRIEND grasps is larger
constexpr double kMaxUnits = 2;        ///< feature points lie on or near the shape
constexpr double kMaxDegrees = 360;
constexpr const char* kKind = "class model";

ShapeKind readShape(const DataFile& file) {
  const std::string text = file.text(file["shape"], "shape");
  for (ShapeKind kind : {ShapeKind::StandingCylinder, ShapeKind::LyingBar, ShapeKind::Box})
    if (toString(kind) == text) return kind;
  file.bad("shape", "'" + text + "' is not a shape: expected standing_cylinder, lying_bar or box");
}

SizeRange readRange(const DataFile& file, const cv::FileNode& node, const std::string& key) {
  if (!node.isSeq() || node.size() != 2) file.bad(key, "expected [min, max] in metres");
  const SizeRange range{file.number(node[0], key), file.number(node[1], key)};
  if (!(range.min > 0) || !(range.min <= range.max) || !(range.max <= kMaxSizeMetres))
    file.bad(key, "expected 0 < min <= max <= " + std::to_string(int(kMaxSizeMetres)) + " m, got [" +
                      std::to_string(range.min) + ", " + std::to_string(range.max) + "]");
  return range;
}

std::map<std::string, SizeRange> readSizes(const DataFile& file, ShapeKind shape) {
  const cv::FileNode sizes = file["sizes"];
  if (!sizes.isMap()) file.bad("sizes", "expected a map of each dimension's [min, max]");
  std::map<std::string, SizeRange> out;
  for (const std::string& dimension : dimensionsOf(shape))
    out[dimension] = readRange(file, sizes[dimension], "sizes." + dimension);
  for (const cv::FileNode& entry : sizes)
    if (!out.count(entry.name()))
      file.bad("sizes." + entry.name(), "a " + toString(shape) + " has no dimension '" + entry.name() + "'");
  return out;
}

cv::Point3d readUnits(const DataFile& file, const cv::FileNode& node, const std::string& key) {
  if (!node.isSeq() || node.size() != 3) file.bad(key, "expected [x, y, z] in units of the shape's dimensions");
  const cv::Point3d p{file.number(node[0], key), file.number(node[1], key), file.number(node[2], key)};
  for (double c : {p.x, p.y, p.z})
    if (!(std::abs(c) <= kMaxUnits)) file.bad(key, "a coordinate of " + std::to_string(c) + " units lies off the shape (at most 2)");
  return p;
}

std::vector<FeaturePoint> readFeaturePoints(const DataFile& file) {
  const cv::FileNode list = file["feature_points"];
  if (!list.isSeq() || list.size() < 2) file.bad("feature_points", "expected a list of at least two {name, at}");
  std::vector<FeaturePoint> out;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string key = "feature_points[" + std::to_string(k) + "]";
    FeaturePoint point{file.text(list[int(k)]["name"], key + ".name"), readUnits(file, list[int(k)]["at"], key + ".at")};
    for (const FeaturePoint& before : out)
      if (before.name == point.name) file.bad(key + ".name", "'" + point.name + "' is named twice");
    out.push_back(std::move(point));
  }
  return out;
}

GraspFrame readGrasp(const DataFile& file) {
  const cv::FileNode grasp = file["grasp"];
  GraspFrame out;
  out.position = readUnits(file, grasp["position"], "grasp.position");
  const cv::FileNode rpy = grasp["rpy_degrees"];
  if (!rpy.isSeq() || rpy.size() != 3) file.bad("grasp.rpy_degrees", "expected [roll, pitch, yaw] in degrees");
  for (int k = 0; k < 3; ++k) {
    out.rpyDegrees[k] = file.number(rpy[k], "grasp.rpy_degrees");
    if (!(std::abs(out.rpyDegrees[k]) <= kMaxDegrees))
      file.bad("grasp.rpy_degrees", "an angle of " + std::to_string(out.rpyDegrees[k]) + " degrees: at most 360");
  }
  return out;
}

ClassModel readModel(const DataFile& file) {
  ClassModel model;
  model.name = file.text(file["name"], "name");
  model.shape = readShape(file);
  model.sizes = readSizes(file, model.shape);
  model.featurePoints = readFeaturePoints(file);
  model.grasp = readGrasp(file);
  return model;
}

}  // namespace

std::string toString(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::StandingCylinder: return "standing_cylinder";
    case ShapeKind::LyingBar: return "lying_bar";
    case ShapeKind::Box: return "box";
  }
  return "?";
}

const std::vector<std::string>& dimensionsOf(ShapeKind kind) {
  static const std::vector<std::string> cylinder{"radius", "height"}, bar{"radius", "length"},
      box{"width", "depth", "height"};
  switch (kind) {
    case ShapeKind::StandingCylinder: return cylinder;
    case ShapeKind::LyingBar: return bar;
    case ShapeKind::Box: return box;
  }
  return cylinder;
}

ClassModel loadClassModel(const std::string& path) {
  const DataFile file(kKind, path);
  return file.read([&] { return readModel(file); });
}

std::vector<ClassModel> loadClassModels(const std::string& folder) {
  return loadNamedEntries(folder, kKind, loadClassModel, [&](const std::string& name, const std::string& file) {
    throw InvalidInput("class models '" + folder + "': two are called '" + name + "' (" + file + ")");
  });
}

void validateClassModel(const ClassModel& m, const std::string& what) {
  const auto fail = [&](const std::string& why) { throw InvalidInput(what + " '" + m.name + "': " + why); };
  if (m.name.empty()) fail("it has no name");
  const std::vector<std::string>& dimensions = dimensionsOf(m.shape);
  if (m.sizes.size() != dimensions.size()) fail("a " + toString(m.shape) + " has " + std::to_string(dimensions.size()) + " dimensions, got " + std::to_string(m.sizes.size()));
  for (const std::string& d : dimensions) {
    const auto range = m.sizes.find(d);
    if (range == m.sizes.end()) fail("no size range for its " + d);
    if (!(range->second.min > 0) || !(range->second.min <= range->second.max) || !(range->second.max <= kMaxSizeMetres))
      fail("its " + d + " range is not 0 < min <= max <= 10 m");
  }
  if (m.featurePoints.size() < 2) fail("expected at least two feature points");
  for (std::size_t k = 0; k < m.featurePoints.size(); ++k) {
    const FeaturePoint& p = m.featurePoints[k];
    for (double c : {p.at.x, p.at.y, p.at.z})
      if (!(std::abs(c) <= kMaxUnits)) fail("feature point '" + p.name + "' lies off the shape (a coordinate past 2 units)");
    for (std::size_t j = 0; j < k; ++j)
      if (m.featurePoints[j].name == p.name) fail("feature point '" + p.name + "' is named twice");
  }
  for (double c : {m.grasp.position.x, m.grasp.position.y, m.grasp.position.z})
    if (!(std::abs(c) <= kMaxUnits)) fail("its grasp lies off the shape");
  for (int k = 0; k < 3; ++k)
    if (!(std::abs(m.grasp.rpyDegrees[k]) <= kMaxDegrees)) fail("a grasp angle past 360 degrees");
}

const ClassModel& findClassModel(const std::vector<ClassModel>& models, const std::string& name) {
  return findNamedEntry(models, name, [&](const std::string& names) {
    throw InvalidInput("no class '" + name + "' among the class models; there are: " + names);
  });
}

}  // namespace fv
