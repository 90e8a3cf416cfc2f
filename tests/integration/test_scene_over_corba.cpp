// The scene the arm plans in, for every built-in scenario under every
// lighting, straight and from the rack, through `serve` over CORBA: the
// scenario runs (`run --naming`, every skill and the WorldModel in one
// served process on a private omniNames), then the WorldModel's `scene`
// operation answers. Its containers' walls lie within 1 cm of the scene's
// truth and cut no object's truth, and its objects meet issue 21's figures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "base/data_paths.hpp"
#include "camera/simulator/scene.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "container_truth.hpp"
#include "idl/corba/scene_conversions.hpp"
#include "served_skills.hpp"
#include "shape_comparison.hpp"
#include "skills/reconstruction/class_model.hpp"
#include "skills/roi/container_catalogue.hpp"
#include "skills/roi/container_parts.hpp"

namespace fv {
namespace {

namespace V = ::FRIEND::Vision;

struct SceneCase {
  std::string scenario, scene, container, lighting;
  bool rack;
  /// A case known to fail, the line its run prints ("": none); issue 22
  /// stays open on it (docs/results.md, "The scene over CORBA").
  std::string knownFailure = "";
  std::string view() const { return rack ? scene + "@" + kRackView : scene; }
};

void PrintTo(const SceneCase& c, std::ostream* os) { *os << c.scenario << " on " << c.view() << ":" << c.lighting; }

std::vector<SceneCase> sceneCases() {
  std::vector<SceneCase> out;
  for (const std::string& lighting : lightingNames())
    for (const bool rack : {false, true}) {
      out.push_back({"serve-a-drink", "fridge", "fridge", lighting, rack});
      out.push_back({"prepare-a-meal", "microwave", "microwave", lighting, rack});
      // From the rack under warm light the red book touches the shelf at
      // a hue step that rule 4 (skills/segmentation/rule_regions.cpp)
      // takes for shading: its pixels go to the shelf's region, rejected
      // as background, and no red book is segmented.
      const bool redBookMerged = rack && lighting == "warm";
      out.push_back({"library", "library", "book-shelf", lighting, rack,
                     redBookMerged ? "survey: failed: answer: no red book on the shelf" : ""});
    }
  return out;
}

std::string caseName(const testing::TestParamInfo<SceneCase>& info) {
  std::string name = info.param.scenario + "_" + info.param.lighting + (info.param.rack ? "_rack" : "_straight");
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

/// The truth object a scene object is: of its class, the nearest.
const ObjectTruth* truthOf(const planning::Object& o, const SceneTruth& truth) {
  const ObjectTruth* best = nullptr;
  double nearest = 1e9;
  for (const ObjectTruth& t : truth.objects) {
    const double d = cv::norm(cv::Vec3d(t.baseCentre) - o.shape.position);
    if (t.cls == o.shape.cls && d < nearest) best = &t, nearest = d;
  }
  return best;
}

/// Issue 21's figures for one shape (the leaning green book excepted:
/// issue 21 stays open on it, docs/results.md).
void expectWithinTheFigures(const test::Comparison& c) {
  SCOPED_TRACE(c.what);
  switch (c.shape) {
    case ShapeKind::StandingCylinder:
      EXPECT_LT(c.positionError(), 0.005);
      EXPECT_LT(std::abs(c.estimate.dimensions[0] - c.truth.dimensions[0]), 0.003);
      EXPECT_LT(std::abs(c.estimate.dimensions[1] / c.truth.dimensions[1] - 1), 0.02);
      EXPECT_LT(c.axisError(), 2.0);
      break;
    case ShapeKind::LyingBar:
      EXPECT_LT(c.worstPointError(), 0.008);
      EXPECT_LT(c.axisError(), 2.0);
      break;
    case ShapeKind::Box:
      if (c.what.find("book-green") == std::string::npos) EXPECT_LT(c.worstPointError(), 0.008);
      break;
  }
}

class SceneOverCorba : public testing::TestWithParam<SceneCase> {};

TEST_P(SceneOverCorba, PlacesTheContainersWallsWithinOneCentimetreAndTheObjectsWithinTheirFigures) {
  const SceneCase& c = GetParam();
  std::string scratch = "scene-over-corba-" + caseName({c, 0});
  test::ServedSkills served(scratch, {"--source", "synthetic:" + c.view() + ":" + c.lighting, "--db", "{scratch}/world.db"});
  ASSERT_TRUE(served.ready());
  const std::string db = (served.scratch() / "world.db").string();
  const test::CliRun run = served.cli("run " + c.scenario + " --naming " + served.address() + " --db " + db);
  if (!c.knownFailure.empty()) {
    EXPECT_EQ(run.code, 1) << "fixed? then this case is no longer a known failure: " << run.out;
    EXPECT_NE(run.out.find(c.knownFailure), std::string::npos) << run.out;
    return;
  }
  ASSERT_EQ(run.code, 0) << run.out << run.err;

  V::Strings asked;
  asked.length(1);
  asked[0] = c.container.c_str();
  V::WorldModel_var world = served.resolve<V::WorldModel>("WorldModel");
  V::PlanningScene_var answered = world->scene(asked);
  const planning::Scene scene = corba::toScene(answered.in());
  ASSERT_EQ(scene.containers.size(), 1u);
  const planning::Container& container = scene.containers[0];
  EXPECT_EQ(container.name, c.container);

  const SceneTruth truth = renderScene(loadBuiltinScene(c.view()), lightingByName(c.lighting)).truth;
  const ContainerSpec spec = findSpec(loadCatalogue(catalogueDir()), c.container);
  const std::vector<PlacedBox> trueParts = placedParts(spec, test::trueModelToBase(truth));
  ASSERT_EQ(container.parts.size(), trueParts.size());
  const double worstPart = test::expectPartsWithinOneCentimetre(container.parts, trueParts, truth);

  ASSERT_FALSE(scene.objects.empty());
  const std::vector<ClassModel> models = loadClassModels(classDir());
  std::string figures;
  for (const planning::Object& o : scene.objects) {
    const ObjectTruth* t = truthOf(o, truth);
    ASSERT_NE(t, nullptr) << o.id << ": no " << o.shape.cls << " in the scene";
    const ClassModel& model = findClassModel(models, o.shape.cls);
    const test::Comparison compared{c.view() + " " + c.lighting + " " + t->name, model.shape, o.shape,
                                    truthShapeOf(model, *t, truth.mount)};
    expectWithinTheFigures(compared);
    char line[96];
    std::snprintf(line, sizeof line, ", %s %.1f mm", t->name.c_str(), 1000 * compared.worstPointError());
    figures += line;
  }
  std::printf("[figures] %s %s: %zu parts, worst corner %.1f mm%s\n", c.view().c_str(), c.lighting.c_str(),
              trueParts.size(), 1000 * worstPart, figures.c_str());
}

INSTANTIATE_TEST_SUITE_P(EveryScenarioLightingAndView, SceneOverCorba, testing::ValuesIn(sceneCases()), caseName);

}  // namespace
}  // namespace fv
