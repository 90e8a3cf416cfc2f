// `friend-vision scene export` after the main job, as a user runs it:
// `demo` runs serve-a-drink over CORBA (five skill servers and the World
// Model on a private omniNames), DefineROI measures the fridge's model pose
// from both images of the held pair, the World Model keeps it; the export
// then places the fridge's parts in the robot's frame within 1 cm of the
// scene's truth, cutting no object, and gives the bottle's shape, in a
// .scene MoveIt's loader rules read and a .glb Khronos's validator passes.
// The meal's microwave likewise after prepare-a-meal over CORBA, its handle
// a bar with its grasp frame. Bad input: exit 2 naming what is wrong,
// nothing written.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/data_paths.hpp"
#include "camera/simulator/scene.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "cli_runner.hpp"
#include "client/processes/local_processes.hpp"
#include "client/scene/moveit_scene.hpp"
#include "container_truth.hpp"
#include "gltf_validator.hpp"
#include "moveit_reader.hpp"
#include "skills/roi/container_catalogue.hpp"
#include "skills/roi/container_parts.hpp"

namespace fv {
namespace {

namespace fs = std::filesystem;

class SceneExportCli : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new test::ScratchDir("cli-scene");
    const test::CliRun demo = test::runCli("demo --out " + (scratch_->path() / "out").string(), scratch_->path());
    demoOk_ = demo.code == 0;
    if (!demoOk_) std::cerr << demo.err;
  }
  static void TearDownTestSuite() { delete scratch_; }
  void SetUp() override { ASSERT_TRUE(demoOk_) << "the demo did not run"; }

  static fs::path dir() { return scratch_->path(); }
  static std::string db() { return (dir() / "out" / "friend-vision.db").string(); }
  static test::CliRun run(const std::string& args) { return test::runCli("scene export " + args, dir()); }

  static test::ScratchDir* scratch_;
  static bool demoOk_;
};
test::ScratchDir* SceneExportCli::scratch_ = nullptr;
bool SceneExportCli::demoOk_ = false;

std::string readText(const fs::path& file) {
  std::ifstream in(file);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

/// The export's first objects are `container`'s parts: each within 1 cm of
/// where the scene's truth puts the catalogue's part, cutting no object of
/// the scene's truth. Returns the worst corner's distance.
double expectPartsAtTheTruth(const std::vector<test::MoveItObject>& read, const std::string& container,
                             const SceneTruth& truth) {
  const ContainerSpec spec = findSpec(loadCatalogue(catalogueDir()), container);
  const std::vector<PlacedBox> parts = placedParts(spec, test::trueModelToBase(truth));
  EXPECT_GT(read.size(), parts.size());
  std::vector<PlacedBox> exported;
  for (std::size_t k = 0; k < parts.size() && k < read.size(); ++k) {
    EXPECT_EQ(read[k].id, planning::moveItId(container + "/" + parts[k].name));
    exported.push_back({parts[k].name, read[k].pose.t, test::rotationOf(read[k].pose.q),
                        {read[k].dimensions[0], read[k].dimensions[1], read[k].dimensions[2]}});
  }
  const double worstOfAll = test::expectPartsWithinOneCentimetre(exported, parts, truth);
  std::printf("[figures] the %s exported: %zu parts, worst corner %.1f mm from the truth\n", container.c_str(),
              parts.size(), 1000 * worstOfAll);
  return worstOfAll;
}

void expectValidGltf(const fs::path& gltf) {
  const nlohmann::json report = test::validatedGltf(gltf);
  ASSERT_TRUE(report.is_object()) << report;
  EXPECT_EQ(report["errors"], 0) << report["messages"];
  EXPECT_TRUE(report["messages"].empty()) << report["messages"];
}

TEST_F(SceneExportCli, PlacesTheFridgesPartsWithinOneCentimetreOfTheTruthAndGivesTheBottle) {
  const fs::path moveit = dir() / "fridge.scene", gltf = dir() / "fridge.glb";
  const test::CliRun r = run("--db " + db() + " --moveit " + moveit.string() + " --gltf " + gltf.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("fridge: 7 parts, seen"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("in the fridge: a standing cylinder 28.0 cm high"), std::string::npos) << r.out;

  // The truth: the demo's scene (the synthetic fridge, straight, neutral).
  const RenderedScene truth = renderScene(loadBuiltinScene("fridge"), lightingByName("neutral"));
  const std::string text = readText(moveit);
  std::string name;
  const std::vector<test::MoveItObject> read = test::readMoveIt(text, name);
  ASSERT_EQ(read.size(), 7u + 1) << text;  // the parts and the grasp phase's bottle
  expectPartsAtTheTruth(read, "fridge", truth.truth);
  EXPECT_EQ(read.back().id.rfind("bottle-", 0), 0u) << read.back().id;
  EXPECT_EQ(read.back().shape, "cylinder");
  expectValidGltf(gltf);
}

TEST(MealSceneExport, PlacesTheMicrowavesPartsWithinOneCentimetreOfTheTruthAndGivesTheHandleAsABar) {
  // prepare-a-meal over CORBA, as a user runs it: every skill and the
  // World Model served on a private omniNames, the camera the synthetic
  // microwave; then the export of the World Model it left.
  const test::ScratchDir scratch("cli-scene-meal");
  const std::string db = (scratch.path() / "meal.db").string();
  {
    NamingService naming(scratch.path() / "names");
    ChildProcess serve({FV_CLI, "serve", "--naming", naming.address(), "--source", "synthetic:microwave:neutral"},
                       (scratch.path() / "serve.log").string());
    ASSERT_FALSE(serve.waitForLine("READY", std::chrono::seconds(60)).empty()) << "serve did not start";
    const test::CliRun meal = test::runCli("run prepare-a-meal --naming " + naming.address() + " --db " + db, scratch.path());
    ASSERT_EQ(meal.code, 0) << meal.out << meal.err;
  }
  const fs::path moveit = scratch.path() / "microwave.scene", gltf = scratch.path() / "microwave.glb";
  const test::CliRun r = test::runCli("scene export --db " + db + " --container microwave --moveit " + moveit.string() +
                                          " --gltf " + gltf.string(),
                                      scratch.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("microwave: 5 parts, seen"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("in the microwave: a bar 18."), std::string::npos) << r.out;

  const RenderedScene truth = renderScene(loadBuiltinScene("microwave"), lightingByName("neutral"));
  const std::string text = readText(moveit);
  std::string name;
  const std::vector<test::MoveItObject> read = test::readMoveIt(text, name);
  ASSERT_EQ(read.size(), 5u + 1) << text;  // the oven's shell and the grasp phase's handle
  expectPartsAtTheTruth(read, "microwave", truth.truth);
  // The handle: a cylinder along the bar (its z), at the bar's truth, with
  // its grasp frame at its middle, the gripper's z down.
  const test::MoveItObject& handle = read.back();
  EXPECT_EQ(handle.id.rfind("handle-", 0), 0u) << handle.id;
  ASSERT_EQ(handle.shape, "cylinder");
  const ObjectTruth& bar = truth.truth.object("handle");
  EXPECT_NEAR(handle.dimensions[0], bar.size[1] / 2, 0.002);  // radius
  EXPECT_NEAR(handle.dimensions[1], bar.size[0], 0.004);      // length
  EXPECT_LT(cv::norm(handle.pose.t - cv::Vec3d(bar.baseCentre)), 0.008);
  const cv::Matx33d turn = test::rotationOf(handle.pose.q);
  const cv::Vec3d along(turn(0, 2), turn(1, 2), turn(2, 2)), truthAlong(bar.baseRotation(0, 0), bar.baseRotation(1, 0),
                                                                             bar.baseRotation(2, 0));
  EXPECT_GT(std::abs(along.dot(truthAlong)), std::cos(2.0 * CV_PI / 180)) << "the bar's axis off by more than 2 degrees";
  ASSERT_EQ(handle.subframes.size(), 1u);
  EXPECT_EQ(handle.subframes[0].first, "grasp");
  EXPECT_LT(cv::norm(handle.subframes[0].second.t), 1e-6) << "the grasp is the bar's middle";
  const cv::Matx33d grasp = turn * test::rotationOf(handle.subframes[0].second.q);
  EXPECT_LT(grasp(2, 2), -0.99) << "the gripper comes from above";
  expectValidGltf(gltf);
}

TEST_F(SceneExportCli, ARunningWorldModelAnswersTheSameSceneAsItsFile) {
  // A WorldModel served on the demo's file, on a naming service of its own.
  NamingService naming(dir() / "names");
  ChildProcess world({FV_CLI, "serve", "--naming", naming.address(), "--skills", "WorldModel", "--db", db()},
                     (dir() / "world-model.log").string());
  ASSERT_FALSE(world.waitForLine("READY", std::chrono::seconds(60)).empty()) << "the WorldModel did not start";
  const fs::path fromFile = dir() / "from-file.scene", fromServer = dir() / "from-server.scene";
  const test::CliRun a = run("--db " + db() + " --moveit " + fromFile.string());
  const test::CliRun b = run("--naming " + naming.address() + " --moveit " + fromServer.string());
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  std::ifstream fa(fromFile), fb(fromServer);
  const std::string ta((std::istreambuf_iterator<char>(fa)), {}), tb((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_EQ(ta, tb) << "the scene over CORBA differs from the file's";
  EXPECT_NE(tb.find("* fridge/left_wall"), std::string::npos) << tb;
  // The servant refuses what the file does, by the same words.
  const test::CliRun unknown = run("--naming " + naming.address() + " --container cupboard --moveit " +
                                   (dir() / "never.scene").string());
  EXPECT_EQ(unknown.code, 2) << unknown.err;
  EXPECT_NE(unknown.err.find("no container 'cupboard' in the catalogue; it has:"), std::string::npos) << unknown.err;
  EXPECT_FALSE(fs::exists(dir() / "never.scene"));
}

TEST_F(SceneExportCli, BadInputExitsTwoNamingItAndWritesNothing) {
  const fs::path out = dir() / "bad";
  fs::create_directories(out);
  struct Case {
    std::string args, says;
  };
  const std::vector<Case> cases = {
      {"--db " + db(), "give --moveit FILE, --gltf FILE or both"},
      {"--gltf " + (out / "a.glb").string(), "give --db FILE or --naming corbaname::HOST:PORT"},
      {"--db " + db() + " --container cupboard --gltf " + (out / "a.glb").string(), "no container 'cupboard' in the catalogue; it has:"},
      {"--db " + db() + " --container book-shelf --gltf " + (out / "a.glb").string(), "holds no look at the book-shelf"},
      {"--db " + (dir() / "no-such.db").string() + " --gltf " + (out / "a.glb").string(), "no-such.db' does not exist"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const test::CliRun r = run(c.args);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
  }
  // A path that cannot be written is a run-time failure (exit 1), and the
  // other file of the pair is not left behind either.
  const test::CliRun r = run("--db " + db() + " --moveit " + (out / "x.scene").string() + " --gltf " +
                             (out / "missing" / "x.glb").string());
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("cannot write " + (out / "missing" / "x.glb").string()), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(out));
}

}  // namespace
}  // namespace fv
