// The class models as data (skills/classes): the shipped ones load, every
// object of the built-in scenes fits its class's sizes, and a file with an
// impossible value is refused naming the file and the key.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "base/data_paths.hpp"
#include "base/errors.hpp"
#include "camera/simulator/scene.hpp"
#include "skills/reconstruction/class_model.hpp"
#include "worldmodel/world_model.hpp"

namespace fv {
namespace {

namespace fs = std::filesystem;

/// A scratch folder of class model files, removed at the end.
class ModelFolder {
 public:
  ModelFolder() : path_(fs::temp_directory_path() / ("fv-classes-" + std::to_string(::getpid()) + "-" + std::to_string(++count_))) {
    fs::create_directories(path_);
  }
  ~ModelFolder() { fs::remove_all(path_); }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path file = path_ / name;
    std::ofstream(file) << "%YAML:1.0\n---\n" << text;
    return file.string();
  }
  std::string path() const { return path_.string(); }

 private:
  static inline int count_ = 0;
  fs::path path_;
};

const char* kBottle =
    "name: bottle\nshape: standing_cylinder\nsizes:\n  radius: [0.02, 0.06]\n  height: [0.15, 0.40]\n"
    "feature_points:\n  - { name: top centre, at: [0, 0, 1] }\n  - { name: bottom centre, at: [0, 0, 0] }\n"
    "grasp:\n  position: [0, 0, 0.33]\n  rpy_degrees: [0, 90, 0]\n";

/// `kBottle` with `from` replaced by `to`.
std::string bottleWith(const std::string& from, const std::string& to) {
  std::string text = kBottle;
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

std::string refusal(const std::string& file) {
  try {
    loadClassModel(file);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "accepted";
}

TEST(ClassModels, TheShippedOnesAreTheSixClassesOfThePaper) {
  const std::vector<ClassModel> models = loadClassModels(classDir());
  std::vector<std::string> names;
  for (const ClassModel& m : models) names.push_back(m.name);
  EXPECT_EQ(names, (std::vector<std::string>{"book", "bottle", "fridge-door-handle", "glass", "handle", "tray"}));
  const ClassModel& bottle = findClassModel(models, "bottle");
  EXPECT_EQ(bottle.shape, ShapeKind::StandingCylinder);
  ASSERT_EQ(bottle.featurePoints.size(), 4u);
  EXPECT_EQ(bottle.featurePoints[0].name, "top centre");
  EXPECT_EQ(bottle.featurePoints[0].at, cv::Point3d(0, 0, 1));
  EXPECT_EQ(findClassModel(models, "handle").shape, ShapeKind::LyingBar);
  EXPECT_EQ(findClassModel(models, "book").featurePoints.size(), 4u);
  EXPECT_DOUBLE_EQ(findClassModel(models, "tray").sizes.at("height").max, 0.06);
}

/// The dimensions of a scene object as its class's shape measures them
/// (the scenes' frame: x right, y down, z away from the camera): a standing
/// cylinder over all its parts, a bar and a box by their largest part.
std::map<std::string, double> dimensionsInScene(const SceneObject& object, ShapeKind shape) {
  cv::Vec3d lo = object.parts[0].lo, hi = object.parts[0].hi;
  const ScenePrimitive* largest = &object.parts[0];
  auto volume = [](const ScenePrimitive& p) { return (p.hi[0] - p.lo[0]) * (p.hi[1] - p.lo[1]) * (p.hi[2] - p.lo[2]); };
  for (const ScenePrimitive& p : object.parts) {
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p.lo[k]), hi[k] = std::max(hi[k], p.hi[k]);
    if (volume(p) > volume(*largest)) largest = &p;
  }
  const cv::Vec3d size = largest->hi - largest->lo;
  switch (shape) {
    case ShapeKind::StandingCylinder: return {{"radius", (hi[0] - lo[0]) / 2}, {"height", hi[1] - lo[1]}};
    case ShapeKind::LyingBar: return {{"radius", size[1] / 2}, {"length", size[0]}};
    case ShapeKind::Box: return {{"width", size[0]}, {"height", size[1]}, {"depth", size[2]}};
  }
  return {};
}

TEST(ClassModels, EveryObjectOfTheBuiltInScenesFitsItsClass) {
  WorldModel world(":memory:");
  int fitted = 0;
  for (const std::string& name : builtinSceneNames())
    for (const SceneObject& object : loadBuiltinScene(name).objects) {
      if (object.cls == "clutter") continue;
      const ClassModel& model = world.classModel(object.cls);
      for (const auto& [dimension, value] : dimensionsInScene(object, model.shape))
        EXPECT_TRUE(model.sizes.at(dimension).holds(value))
            << name << " " << object.name << " " << dimension << " " << value;
      ++fitted;
    }
  EXPECT_EQ(fitted, 12);  // fridge 4, tray 3, library 3, microwave 2 (handle and tray)
}

TEST(ClassModels, AnUnknownClassIsNamedWithTheKnownOnes) {
  WorldModel world(":memory:");
  try {
    world.classModel("cup");
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "no class 'cup' among the class models; there are: book, bottle, fridge-door-handle, glass, handle, tray");
  }
}

TEST(ClassModels, AnImpossibleValueIsRefusedNamingTheFileAndTheKey) {
  const ModelFolder folder;
  EXPECT_EQ(refusal(folder.write("ok.yml", kBottle)), "accepted");
  const std::string f = folder.path() + "/bad.yml";
  const std::string prefix = "class model '" + f + "', key ";
  folder.write("bad.yml", bottleWith("[0.02, 0.06]", "[0.06, 0.02]"));
  EXPECT_EQ(refusal(f), prefix + "'sizes.radius': expected 0 < min <= max <= 10 m, got [0.060000, 0.020000]");
  folder.write("bad.yml", bottleWith("[0.02, 0.06]", "[-0.01, 0.06]"));
  EXPECT_EQ(refusal(f), prefix + "'sizes.radius': expected 0 < min <= max <= 10 m, got [-0.010000, 0.060000]");
  folder.write("bad.yml", bottleWith("[0.15, 0.40]", "[0.15, 40]"));
  EXPECT_EQ(refusal(f), prefix + "'sizes.height': expected 0 < min <= max <= 10 m, got [0.150000, 40.000000]");
  folder.write("bad.yml", bottleWith("standing_cylinder", "sphere"));
  EXPECT_EQ(refusal(f), prefix + "'shape': 'sphere' is not a shape: expected standing_cylinder, lying_bar or box");
  folder.write("bad.yml", bottleWith("  height: [0.15, 0.40]\n", "  height: [0.15, 0.40]\n  length: [0.1, 0.2]\n"));
  EXPECT_EQ(refusal(f), prefix + "'sizes.length': a standing_cylinder has no dimension 'length'");
  folder.write("bad.yml", bottleWith("  height: [0.15, 0.40]\n", ""));
  EXPECT_EQ(refusal(f), prefix + "'sizes.height': expected [min, max] in metres");
  folder.write("bad.yml", bottleWith("  - { name: bottom centre, at: [0, 0, 0] }\n", ""));
  EXPECT_EQ(refusal(f), prefix + "'feature_points': expected a list of at least two {name, at}");
  folder.write("bad.yml", bottleWith("bottom centre", "top centre"));
  EXPECT_EQ(refusal(f), prefix + "'feature_points[1].name': 'top centre' is named twice");
  folder.write("bad.yml", bottleWith("at: [0, 0, 1]", "at: [0, 0, 5]"));
  EXPECT_EQ(refusal(f), prefix + "'feature_points[0].at': a coordinate of 5.000000 units lies off the shape (at most 2)");
  folder.write("bad.yml", bottleWith("[0, 90, 0]", "[0, 400, 0]"));
  EXPECT_EQ(refusal(f), prefix + "'grasp.rpy_degrees': an angle of 400.000000 degrees: at most 360");
  folder.write("bad.yml", bottleWith("[0, 90, 0]", "[0, .nan, 0]"));
  EXPECT_EQ(refusal(f), prefix + "'grasp.rpy_degrees': expected a finite number, got a NaN or infinity");
  folder.write("bad.yml", bottleWith("[0.02, 0.06]", "[0.02, .inf]"));
  EXPECT_EQ(refusal(f), prefix + "'sizes.radius': expected a finite number, got a NaN or infinity");
  folder.write("bad.yml", bottleWith("grasp:\n  position: [0, 0, 0.33]\n  rpy_degrees: [0, 90, 0]\n", ""));
  EXPECT_EQ(refusal(f), prefix + "'grasp.position': expected [x, y, z] in units of the shape's dimensions");
  folder.write("bad.yml", "name: [unclosed\n");
  EXPECT_EQ(refusal(f).rfind("class model '" + f + "' is not valid YAML: ", 0), 0u) << refusal(f);
  EXPECT_EQ(refusal(folder.path() + "/none.yml"), "class model '" + folder.path() + "/none.yml' cannot be read");
}

TEST(ClassModels, TwoModelsOfOneNameAndAnEmptyFolderAreRefused) {
  const ModelFolder folder;
  folder.write("a.yml", kBottle);
  folder.write("b.yml", kBottle);
  try {
    loadClassModels(folder.path());
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), ("class models '" + folder.path() + "': two are called 'bottle' (" + folder.path() + "/b.yml)").c_str());
  }
  const ModelFolder empty;
  try {
    WorldModelOptions options;
    options.classes = empty.path();
    WorldModel(":memory:", options).classModels();
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), ("class model folder '" + empty.path() + "' holds no .yml entry").c_str());
  }
}

}  // namespace
}  // namespace fv
