// One system: the skills over CORBA compute what the in-process cycle
// computes. With a real omniNames and real `serve` processes:
//  - `evaluate --naming` prints the table `evaluate` prints, digit for digit;
//  - every built-in scenario succeeds under every lighting of its scene, by
//    the container path, and stores the object it answered with at its
//    true size;
//  - DefineROI poses a container with the frame's own geometry (a rig whose
//    focal length is not the default 820 px);
//  - every container of the catalogue is served by the default `serve`, and
//    a catalogue that cannot be served stops `serve` before READY.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <memory>
#include <regex>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "base/data_paths.hpp"
#include "camera/simulator/scene.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "camera/sources/stereo_sources.hpp"
#include "cli_runner.hpp"
#include "client/cli/shape_truth.hpp"
#include "client/processes/local_processes.hpp"
#include "expect_throw_with.hpp"
#include "held_frames.hpp"
#include "idl/corba/idl_conversions.hpp"
#include "idl/corba/orb_runtime.hpp"
#include "served_skills.hpp"
#include "server/frame_access.hpp"
#include "server/skill_servants.hpp"
#include "skills/reconstruction/class_model.hpp"
#include "test_support.hpp"
#include "worldmodel/world_model.hpp"

namespace fv {
namespace {

namespace V = ::FRIEND::Vision;
using namespace std::chrono_literals;

std::string testName() { return testing::UnitTest::GetInstance()->current_test_info()->name(); }

/// The fixture of these tests: a serve named after the running test.
class ServedSkills : public test::ServedSkills {
 public:
  explicit ServedSkills(const std::vector<std::string>& args) : test::ServedSkills(scratchName(), args) {}

 private:
  static std::string scratchName() {
    std::string name = testName();
    std::replace(name.begin(), name.end(), '/', '-');
    return "one-system-" + name;
  }
};

// ---- the evaluate table, in process and distributed ----

nlohmann::json readJson(const std::filesystem::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

TEST(OneSystem, EvaluateOverCorbaPrintsTheInProcessTableDigitForDigit) {
  const ServedSkills skills({});
  ASSERT_TRUE(skills.ready()) << "serve did not start";
  const std::filesystem::path localJson = skills.scratch() / "local.json", remoteJson = skills.scratch() / "remote.json";
  const test::CliRun local = skills.cli("evaluate --json-file " + localJson.string());
  const test::CliRun remote = skills.cli("evaluate --json-file " + remoteJson.string() + " --naming " + skills.address());
  ASSERT_EQ(local.code, 0) << local.err;
  ASSERT_EQ(remote.code, 0) << remote.err;
  // 4 scenes x 5 lightings; 45 targets, every one found within 3%.
  EXPECT_NE(local.out.find("45 of 45 measured objects within 3% of the truth (45 targets)"), std::string::npos)
      << local.out;
  EXPECT_EQ(remote.out, local.out);
  // The JSON of the same runs carries every figure unrounded: equal too.
  const nlohmann::json localFigures = readJson(localJson), remoteFigures = readJson(remoteJson);
  EXPECT_EQ(localFigures["summary"]["within_3_percent"], 45);
  EXPECT_EQ(remoteFigures, localFigures);
}

TEST(OneSystem, ShapesOverCorbaAreTheInProcessShapesDigitForDigit) {
  // Reconstruct, the fifth skill, against the truth in the robot's frame:
  // every scene straight and from the rack, under two lightings (the unit
  // test takes all five in process).
  const ServedSkills skills({});
  ASSERT_TRUE(skills.ready()) << "serve did not start";
  const std::string args = "evaluate --shapes --lighting neutral,dim";
  const test::CliRun local = skills.cli(args);
  const test::CliRun remote = skills.cli(args + " --naming " + skills.address());
  ASSERT_EQ(local.code, 0) << local.err;
  ASSERT_EQ(remote.code, 0) << remote.err;
  EXPECT_NE(local.out.find("objects reconstructed; the truth within 2 sigma for"), std::string::npos) << local.out;
  EXPECT_EQ(remote.out, local.out);
}

TEST(OneSystem, ASecondDistributedEvaluationDoesNotDependOnTheFirst) {
  // DefineROI remembers poses; evaluate starts every scene without one.
  const ServedSkills skills({});
  ASSERT_TRUE(skills.ready());
  const test::CliRun first = skills.cli("evaluate fridge library --naming " + skills.address());
  const test::CliRun second = skills.cli("evaluate fridge library --naming " + skills.address());
  ASSERT_EQ(first.code, 0) << first.err;
  EXPECT_EQ(second.out, first.out);
}

// ---- every built-in scenario, over CORBA, under every lighting ----

struct ScenarioCase {
  const char* scenario;
  const char* scene;
  const char* lighting;
  const char* phaseAnswer;  ///< the last phase's line starts with this
  const char* container;    ///< what the ROI operation finds
  const char* objectClass;  ///< what the scenario answered with
  const char* truthObject;  ///< the scene's object it must be
};

void PrintTo(const ScenarioCase& c, std::ostream* os) { *os << c.scenario << " on " << c.scene << ":" << c.lighting; }

std::string caseName(const testing::TestParamInfo<ScenarioCase>& info) {
  std::string name = std::string(info.param.scenario) + "_" + info.param.scene + "_" + info.param.lighting;
  std::replace(name.begin(), name.end(), '-', '_');
  std::replace(name.begin(), name.end(), '@', '_');
  return name;
}

class ScenarioOverCorba : public testing::TestWithParam<ScenarioCase> {};

/// The meal's answer: the handle stored as its class's lying bar, its ends
/// within 8 mm and its axis within 2 degrees of the truth (the
/// reconstruction's own tolerances, here over CORBA), and the answer's
/// grasp frame at the bar's middle, approached from above.
void expectTheHandleAsABarWithItsGraspFrame(const std::string& said, const ObjectRecord& stored,
                                            const ObjectTruth& object, const CameraMount& mount) {
  ASSERT_TRUE(stored.shape.has_value()) << "the handle was stored without its shape";
  EXPECT_EQ(stored.shape->kind, "lying_bar");
  const ClassModel model = findClassModel(loadClassModels(classDir()), "handle");
  const TruthShape truth = truthShapeOf(model, object, mount);
  ASSERT_EQ(stored.shape->featurePoints.size(), truth.featurePoints.size());
  for (std::size_t k = 0; k < truth.featurePoints.size(); ++k) {
    const cv::Vec3d end(stored.shape->featurePoints[k].data());
    EXPECT_LT(cv::norm(end - truth.featurePoints[k]), 0.008) << model.featurePoints[k].name;
  }
  const cv::Vec3d axis(stored.shape->rotation[0], stored.shape->rotation[3], stored.shape->rotation[6]);
  EXPECT_LT(angleDegrees(axis, truth.mainAxis(ShapeKind::LyingBar), true), 2.0);
  const std::regex grasp(R"(a bar [0-9.]+ cm long, [0-9.]+ cm thick; grasp at \((-?[0-9.]+), (-?[0-9.]+), (-?[0-9.]+)\) m )"
                         R"(approaching along \((-?[0-9.]+), (-?[0-9.]+), (-?[0-9.]+)\))");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(said, m, grasp)) << said;
  const cv::Vec3d at(std::stod(m[1]), std::stod(m[2]), std::stod(m[3]));
  const cv::Vec3d approach(std::stod(m[4]), std::stod(m[5]), std::stod(m[6]));
  EXPECT_LT(cv::norm(at - truth.position), 0.008) << "the grasp is the handle's middle";
  EXPECT_LT(approach[2], -0.99) << "the gripper comes from above";
}

TEST_P(ScenarioOverCorba, SucceedsByTheContainerPathAndStoresTheObjectAtItsTrueSize) {
  const ScenarioCase& c = GetParam();
  const ServedSkills skills({"--source", std::string("synthetic:") + c.scene + ":" + c.lighting});
  ASSERT_TRUE(skills.ready());
  const std::string db = (skills.scratch() / "world.db").string();
  const test::CliRun r = skills.cli(std::string("run ") + c.scenario + " --naming " + skills.address() + " --db " + db);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find(c.phaseAnswer), std::string::npos) << r.out;

  WorldModel world(db);
  const RunRecord run = world.runs().at(0);
  EXPECT_EQ(run.outcome, Outcome::Succeeded);
  int containerPath = 0, fallback = 0;
  for (const EventRecord& e : world.eventsOf(run.id)) {
    if (e.kind != EventKind::Succeeded) continue;
    containerPath += e.detail.rfind(std::string("container path: ") + c.container + " at ", 0) == 0;
    fallback += e.detail.rfind("fallback path", 0) == 0;
  }
  const int phases = static_cast<int>(world.phasesOf(run.id).size());
  EXPECT_EQ(containerPath, phases) << "one container ROI per phase";
  EXPECT_EQ(fallback, 0);

  const RenderedScene truth = renderScene(loadBuiltinScene(c.scene), lightingByName(c.lighting));
  const ObjectTruth& object = truth.truth.object(c.truthObject);
  std::vector<ObjectSighting> seen;  // of the answer's colour: the library stores every book
  for (const ObjectSighting& s : world.objectsOfClass(c.objectClass, 10))
    if (s.object.colour == object.colour) seen.push_back(s);
  ASSERT_EQ(static_cast<int>(seen.size()), phases) << "one sighting per phase";
  const bool lying = object.cls == "handle";  // its size is its length, as evaluate measures it
  for (const ObjectSighting& s : seen) {
    EXPECT_EQ(s.object.container, c.container);
    ASSERT_TRUE(s.object.metric.has_value());
    if (lying) {
      EXPECT_NEAR(s.object.metric->width, object.length, 0.03 * object.length);
    } else {
      EXPECT_NEAR(s.object.metric->height, object.height, 0.03 * object.height);
    }
    // Stereo sees the object's front: its depth lies between the near face
    // and the centre of its 3D bounds (a book is 17 cm deep).
    EXPECT_GE(s.object.metric->z, object.centre.z - object.size[2] / 2 - 0.02);
    EXPECT_LE(s.object.metric->z, object.centre.z + 0.02);
  }
  if (lying) expectTheHandleAsABarWithItsGraspFrame(r.out, seen.front().object, object, truth.truth.mount);
}

std::vector<ScenarioCase> scenarioCases() {
  std::vector<ScenarioCase> out;
  for (const char* lighting : {"neutral", "dim", "warm", "cool", "bright"}) {
    out.push_back({"serve-a-drink", "fridge", lighting, "grasp: succeeded: a green bottle is in the fridge at",
                   "fridge", "bottle", "bottle"});
    out.push_back({"library", "library", lighting, "survey: succeeded: a red book is on the shelf at", "book-shelf",
                   "book", "book-red"});
    // The meal, straight ahead and from the rack.
    for (const char* view : {"microwave", "microwave@rack"})
      out.push_back({"prepare-a-meal", view, lighting, "grasp: succeeded: a red handle is in the microwave at",
                     "microwave", "handle", "handle"});
  }
  return out;
}

INSTANTIATE_TEST_SUITE_P(EveryLighting, ScenarioOverCorba, testing::ValuesIn(scenarioCases()), caseName);

// ---- DefineROI with the frame's own geometry ----

double boxOverlap(const cv::Rect& a, const cv::Rect& b) {
  const double either = (a | b).area();
  return either == 0 ? 0.0 : (a & b).area() / either;
}

/// The servant's own fromContainer (called as the ORB would call it) on a
/// fridge rendered by a rig of `focalPx`, given `geometry` on the wire.
cv::Rect servedFridgeBox(const RenderedScene& rendered, const V::Geometry& geometry) {
  corba::DefineROIServant servant(loadContainerLocator(catalogueDir()));
  cv::Mat grey;
  cv::cvtColor(rendered.left, grey, cv::COLOR_BGR2GRAY);
  V::ROI_var roi = servant.fromContainer(corba::inlineImage(grey), geometry, "fridge", V::Points());
  return corba::toRect(roi->box);
}

TEST(OneSystem, DefineROIPosesTheContainerWithTheFramesOwnFocalLength) {
  RenderOptions options;
  options.rig.focalPx = 1100.0;  // a longer lens than the default 820 px
  const RenderedScene rendered = renderScene(loadBuiltinScene("fridge"), lightingByName("neutral"), options);
  const cv::Rect truth = rendered.truth.containerBoxLeft;
  const cv::Rect posed = servedFridgeBox(rendered, corba::toIdl(geometryOf(*rendered.calibration)));
  EXPECT_GE(boxOverlap(posed, truth), 0.95) << "posed " << posed << ", truth " << truth;
  // Without the geometry (a pair with no calibration) DefineROI can only
  // assume 820 px: the box lands elsewhere, which is why it must travel.
  const cv::Rect assumed = servedFridgeBox(rendered, V::Geometry{0, 0, 0, 0});
  EXPECT_LT(boxOverlap(assumed, truth), 0.9) << "assumed " << assumed << ", truth " << truth;
}

TEST(OneSystem, AFreshLocatorStartsFromWhereTheContainerWasLastSeen) {
  const RenderedScene rendered = renderScene(loadBuiltinScene("fridge"), lightingByName("cool"));
  const RectifiedGeometry geometry = geometryOf(*rendered.calibration);
  const ContainerRoi first = loadContainerLocator(catalogueDir())->find("fridge", rendered.left, geometry);
  EXPECT_EQ(first.path, FindPath::Pyramid);  // nothing known: a search
  // A restarted server: its locator knows nothing, the World Model the corners.
  const ContainerRoi again = loadContainerLocator(catalogueDir())->find("fridge", rendered.left, geometry, first.corners);
  EXPECT_EQ(again.path, FindPath::Confirm);
  EXPECT_GE(boxOverlap(again.rect, rendered.truth.containerBoxLeft), 0.95);
  // Corners far from where it is now (the fridge was moved): a search finds it.
  ContainerLocator::Corners elsewhere = first.corners;
  for (cv::Point2d& p : elsewhere) p += cv::Point2d(300, 200);
  const ContainerRoi moved = loadContainerLocator(catalogueDir())->find("fridge", rendered.left, geometry, elsewhere);
  EXPECT_EQ(moved.path, FindPath::Pyramid);
  EXPECT_GE(boxOverlap(moved.rect, rendered.truth.containerBoxLeft), 0.95);
}

TEST(OneSystem, ARestartedDefineROIConfirmsFromTheWorldModelInsteadOfSearching) {
  ServedSkills skills({});
  ASSERT_TRUE(skills.ready());
  const std::string db = (skills.scratch() / "world.db").string();
  const std::string run = "run serve-a-drink --phase monitor --naming " + skills.address() + " --db " + db;
  const test::CliRun first = skills.cli(run);
  ASSERT_EQ(first.code, 0) << first.out << first.err;
  EXPECT_NE(first.out.find("inliers, pyramid)"), std::string::npos) << first.out;
  skills.restartServer({});
  const test::CliRun second = skills.cli(run);
  ASSERT_EQ(second.code, 0) << second.out << second.err;
  EXPECT_NE(second.out.find("inliers, confirm)"), std::string::npos) << second.out;
  EXPECT_EQ(second.out.find("inliers, pyramid)"), std::string::npos) << second.out;
}

TEST(OneSystem, LastSeenCornersThatAreNotFourFinitePointsAreRefused) {
  corba::DefineROIServant servant(loadContainerLocator(catalogueDir()));
  const RenderedScene rendered = renderScene(loadBuiltinScene("fridge"), lightingByName("neutral"));
  cv::Mat grey;
  cv::cvtColor(rendered.left, grey, cv::COLOR_BGR2GRAY);
  V::Points three;
  three.length(3);
  V::Points notANumber;
  notANumber.length(4);
  notANumber[2].x = std::nan("");
  const V::Geometry geometry = corba::toIdl(geometryOf(*rendered.calibration));
  for (const auto& [points, reason] :
       {std::pair{three, "a container's last-seen corners are 4 points or none, got 3"},
        std::pair{notANumber, "last-seen corner x is not a finite number"}}) {
    try {
      V::ROI_var never = servant.fromContainer(corba::inlineImage(grey), geometry, "fridge", points);
      ADD_FAILURE() << "expected InvalidArgument for " << reason;
    } catch (const V::InvalidArgument& e) {
      EXPECT_STREQ(e.info.reason.in(), reason);
    }
  }
  EXPECT_EQ(servant.state(), V::IDLE);  // bad input leaves the skill as it was
}

// ---- frames by reference across processes ----

TEST(OneSystem, SkillsInAnotherProcessDecodeTheRawPairIntoTheVeryPixelsHeld) {
  // The camera server acts as a Bumblebee (RAW16 kept); the skills run in a
  // process of their own and fetch the raw pair once, decoding it there.
  ServedSkills camera({"--skills", "AcquireStereo", "--source", "synthetic:fridge:dim:raw"});
  ASSERT_TRUE(camera.ready());
  const test::ScratchDir scratch("one-system-raw-skills");
  ChildProcess skillServer({FV_CLI, "serve", "--naming", camera.address(), "--skills", "ClosedLoopSegment"},
                           (scratch.path() / "skills.log").string());
  ASSERT_FALSE(skillServer.waitForLine("READY", 60s).empty());
  {
    V::AcquireStereo_var acquire = camera.resolve<V::AcquireStereo>("AcquireStereo");
    V::ClosedLoopSegment_var segment = camera.resolve<V::ClosedLoopSegment>("ClosedLoopSegment");
    V::FrameInfo_var frame = acquire->acquire(0);
    V::RawStereoFrame_var raw = acquire->rawPair(frame->frame);
    EXPECT_EQ(raw->data.length(), 2u * 1024u * 768u);  // 1.5 MB against 4.7 MB of BGR
    EXPECT_EQ(raw->tile, V::BGGR);
    EXPECT_GE(test::segmentsHeldAsInline(acquire.in(), segment.in(), frame->frame, {224, 0, 573, 587}), 3u);
  }
}

/// serve-a-drink's output against a camera server of its own (`camera`
/// args) and the other skills in a second process: what the run said, and
/// the objects it stored.
std::pair<std::string, std::vector<ObjectSighting>> drinkWithSkillsElsewhere(const std::vector<std::string>& camera) {
  std::vector<std::string> args{"--skills", "AcquireStereo"};
  args.insert(args.end(), camera.begin(), camera.end());
  ServedSkills served(args);
  EXPECT_TRUE(served.ready());
  ChildProcess skills({FV_CLI, "serve", "--naming", served.address(), "--skills",
                       "DefineROI,ClosedLoopSegment,ExtractFeatures,Reconstruct"},
                      (served.scratch() / "skills.log").string());
  EXPECT_FALSE(skills.waitForLine("READY", 60s).empty());
  const std::string db = (served.scratch() / "world.db").string();
  const test::CliRun r = served.cli("run serve-a-drink --naming " + served.address() + " --db " + db);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  skills.stop();
  // What it said, without the times it took.
  const std::regex times(R"( \(\d+ ms\)|stored [0-9.]+ s ago)");
  return {std::regex_replace(r.out, times, ""), WorldModel(db).latestObjectsIn("fridge")};
}

TEST(OneSystem, SkillsOnAnotherHostFollowingALookingAheadCameraAnswerAsWithout) {
  // The pairs the look-ahead grabs are fetched by the skills' process
  // before they are asked for; the answers and the stored sizes must not
  // change by a digit.
  const auto without = drinkWithSkillsElsewhere({"--source", "synthetic:fridge:neutral:raw"});
  const auto with = drinkWithSkillsElsewhere({"--source", "synthetic:fridge:neutral:raw", "--grab-ahead", "10000"});
  EXPECT_EQ(with.first, without.first);
  ASSERT_EQ(with.second.size(), without.second.size());
  ASSERT_FALSE(with.second.empty());
  for (std::size_t k = 0; k < with.second.size(); ++k) {
    const ObjectRecord &a = with.second[k].object, &b = without.second[k].object;
    EXPECT_EQ(a.objectClass, b.objectClass);
    EXPECT_EQ(a.area, b.area);
    ASSERT_EQ(a.metric.has_value(), b.metric.has_value());
    if (a.metric) {
      EXPECT_EQ(a.metric->height, b.metric->height);
    }
  }
}

TEST(OneSystem, ARawFrameFromTheWireIsCheckedBeforeItIsDecoded) {
  V::RawStereoFrame raw;
  raw.width = 1024;
  raw.height = 192;
  raw.firstRow = 0;
  raw.frameHeight = 768;
  raw.tile = V::BGGR;
  raw.method = V::HQLINEAR;
  raw.firstIsLeft = false;
  raw.data.length(100);
  Raw16Bands bands = corba::rawBandsFor(raw);
  EXPECT_EQ(bands.height(), 768);
  EXPECT_THROW_WITH(corba::addRawBand(bands, raw), InvalidInput,
                    "a raw band of 1024x192 from row 0 has 100 bytes, expected 393216");
  raw.data.length(2 * 1024 * 192);
  raw.firstRow = 192;  // not the rows that come next
  EXPECT_THROW_WITH(corba::addRawBand(bands, raw), InvalidInput,
                    "a raw band of 1024x192 from row 192: expected rows from 0 within the frame's 768");
  raw.firstRow = 0;
  raw.width = 512;
  raw.data.length(2 * 512 * 192);
  EXPECT_THROW_WITH(corba::addRawBand(bands, raw), InvalidInput,
                    "a raw band of 512x192 from row 0 of a 512x768 frame: expected one of the 1024x768 frame begun");
  raw.width = 1024;
  raw.data.length(2 * 1024 * 192);
  raw.method = V::VNG;
  EXPECT_THROW_WITH(corba::addRawBand(bands, raw), InvalidInput,
                    "a raw band of 1024x192 from row 0: its tile, method or sensor order differs from the frame's first band");
  EXPECT_EQ(bands.rowsArrived(), 0);  // nothing taken from a band refused
  raw.method = V::HQLINEAR;
  corba::addRawBand(bands, raw);
  EXPECT_EQ(bands.rowsArrived(), 192);
  raw.width = 100000;
  EXPECT_THROW_WITH(corba::rawBandsFor(raw), InvalidInput,
                    "a raw frame of 100000x768: expected 1..8192 a side and at most 8388608 pixels");
  raw.width = 8192;  // each side within the limit, the frame 64 Mpx: refused before anything is allocated for it
  raw.frameHeight = 8192;
  EXPECT_THROW_WITH(corba::rawBandsFor(raw), InvalidInput,
                    "a raw frame of 8192x8192: expected 1..8192 a side and at most 8388608 pixels");
  raw.width = 10;
  raw.frameHeight = 5;
  raw.tile = static_cast<V::BayerTile>(99);
  EXPECT_THROW_WITH(corba::rawBandsFor(raw), InvalidInput, "unknown Bayer tile 99");
}

TEST(OneSystem, RawRowsAreTheRawPairsRowsAndRowsPastItsEndAreRefused) {
  ServedSkills camera({"--skills", "AcquireStereo", "--source", "synthetic:fridge:neutral:raw"});
  ASSERT_TRUE(camera.ready());
  V::AcquireStereo_var acquire = camera.resolve<V::AcquireStereo>("AcquireStereo");
  V::FrameInfo_var frame = acquire->acquire(0);
  V::RawStereoFrame_var whole = acquire->rawPair(frame->frame);
  EXPECT_EQ(whole->firstRow, 0u);
  EXPECT_EQ(whole->height, 768u);
  EXPECT_EQ(whole->frameHeight, 768u);
  V::RawStereoFrame_var last = acquire->rawRows(frame->frame, 700, 192);  // fewer at the frame's end
  EXPECT_EQ(last->firstRow, 700u);
  EXPECT_EQ(last->height, 68u);
  EXPECT_EQ(last->frameHeight, 768u);
  ASSERT_EQ(last->data.length(), 2u * 1024 * 68);
  EXPECT_EQ(std::memcmp(last->data.get_buffer(), whole->data.get_buffer() + 2 * 1024 * 700, last->data.length()), 0);
  for (const auto& [first, count] : {std::pair<CORBA::ULong, CORBA::ULong>{768, 1}, {0, 0}}) {
    try {
      acquire->rawRows(frame->frame, first, count);
      ADD_FAILURE() << "expected InvalidArgument";
    } catch (const V::InvalidArgument& e) {
      EXPECT_EQ(std::string(e.info.reason.in()), "raw rows from " + std::to_string(first) + ", " + std::to_string(count) +
                                                " of them: expected at least one row of the frame's 0..767");
    }
  }
}

// ---- the catalogue and the default serve ----

TEST(OneSystem, EveryContainerOfTheCatalogueIsServedByTheDefaultServe) {
  ServedSkills skills({"--skills", "DefineROI"});
  ASSERT_TRUE(skills.ready());
  {
    V::DefineROI_var roi = skills.resolve<V::DefineROI>("DefineROI");
    struct Case {
      std::string container;
      cv::Mat scene;
      cv::Rect truth;  ///< empty: checked by inliers only
    };
    const RenderedScene library = renderScene(loadBuiltinScene("library"), lightingByName("warm"));
    const RenderedScene fridge = renderScene(loadBuiltinScene("fridge"), lightingByName("dim"));
    const RenderedScene microwave = renderScene(loadBuiltinScene("microwave"), lightingByName("cool"));
    const std::vector<Case> cases{
        {"box", cv::imread(test::sampleDir() + "/box_in_scene.png", cv::IMREAD_GRAYSCALE), {}},
        {"book-shelf", library.left, library.truth.containerBoxLeft},
        {"fridge", fridge.left, fridge.truth.containerBoxLeft},
        {"microwave", microwave.left, microwave.truth.containerBoxLeft}};
    for (const Case& c : cases) {
      ASSERT_FALSE(c.scene.empty()) << c.container;
      cv::Mat grey = c.scene;
      if (grey.channels() == 3) cv::cvtColor(c.scene, grey, cv::COLOR_BGR2GRAY);
      const V::Geometry geometry =
          c.truth.empty() ? V::Geometry{0, 0, 0, 0} : corba::toIdl(geometryOf(syntheticCalibration()));
      V::ROI_var found = roi->fromContainer(corba::inlineImage(grey), geometry, c.container.c_str(), V::Points());
      EXPECT_EQ(std::string(found->container.in()), c.container);
      EXPECT_GE(found->inliers, 15) << c.container;
      if (!c.truth.empty()) {
        EXPECT_GE(boxOverlap(corba::toRect(found->box), c.truth), 0.9) << c.container;
      }
    }
    try {
      roi->fromContainer(corba::inlineImage(cv::Mat(64, 64, CV_8UC1, cv::Scalar(0))), V::Geometry{0, 0, 0, 0}, "shelf", V::Points());
      ADD_FAILURE() << "expected InvalidArgument";
    } catch (const V::InvalidArgument& e) {
      EXPECT_STREQ(e.info.reason.in(), "no container 'shelf' in the catalogue; it has: box, fridge, book-shelf, microwave");
    }
  }
}

/// A catalogue folder of `scratch` holding one entry, `file` with `text`.
std::filesystem::path catalogueOf(const test::ScratchDir& scratch, const std::string& file, const std::string& text) {
  const std::filesystem::path folder = scratch.path() / "catalogue";
  std::filesystem::create_directories(folder);
  std::ofstream(folder / file) << text;
  return folder;
}

/// The 120-byte entry OpenCV 4.6's YAML reader loops on for ever
/// (scripts/fuzz found it, issue 23; also fuzz/regressions/catalogue).
std::filesystem::path loopingCatalogue(const test::ScratchDir& scratch) {
  return catalogueOf(scratch, "library.yml",
                     "%YAML:1.0  image: \"scene:library\"\n  width: 0.20\n  height: 0.15\n"
                     "# ene \"\xdd\n0---\n# ont(\"Bng other.\nnime:  # ]\n");
}

/// `serve` of DefineROI on `folder`'s catalogue, which must not start: exit
/// 2 without READY, saying `reason` on stderr.
void expectServeRefuses(const test::ScratchDir& scratch, const std::filesystem::path& folder, const std::string& reason) {
  NamingService naming(scratch.path() / "names");
  const test::CliRun r = test::runCli("serve --skills DefineROI --naming " + naming.address() + " --catalogue " +
                                          folder.string(),
                                      scratch.path());
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_EQ(r.out.find("READY"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find(reason), std::string::npos) << r.err;
}

TEST(OneSystem, ACatalogueThatCannotBeServedStopsServeBeforeReady) {
  const test::ScratchDir scratch("one-system-bad-catalogue");
  const std::filesystem::path folder =
      catalogueOf(scratch, "cupboard.yml",
                  "%YAML:1.0\n---\nname: cupboard\nmodel:\n  image: \"no-such-label.png\"\n"
                  "  width: 0.2\nbox:\n  min: [0, 0, 0]\n  max: [0.2, 0.2, 0.1]\n");
  expectServeRefuses(scratch, folder,
                     "the catalogue's container 'cupboard' cannot be served: model image '" +
                         (folder / "no-such-label.png").string() + "' of container 'cupboard' is missing or not an image");
}

TEST(OneSystem, ACatalogueFileOpenCVsReaderLoopsOnStopsServeNamingTheFile) {
  const test::ScratchDir scratch("one-system-looping-catalogue");
  const std::filesystem::path folder = loopingCatalogue(scratch);
  expectServeRefuses(scratch, folder,
                     "container catalogue '" + (folder / "library.yml").string() +
                         "' is not valid YAML: OpenCV's reader did not get to its end within 5000 ms");
}

TEST(OneSystem, ServeStopsOnSigtermWhileItIsStillStarting) {
  // Before, SIGTERM waited, blocked, for a start that never ended. Here the
  // start reads the looping file with a deadline of ten minutes, and is
  // told to stop once it is reading it (its reader's process is there).
  const test::ScratchDir scratch("one-system-sigterm-start");
  const std::filesystem::path folder = loopingCatalogue(scratch);
  NamingService naming(scratch.path() / "names");
  const std::string log = (scratch.path() / "serve.log").string();
  ChildProcess serve({"/usr/bin/env", "FRIEND_VISION_YAML_DEADLINE_MS=600000", FV_CLI, "serve", "--skills", "DefineROI",
                      "--naming", naming.address(), "--catalogue", folder.string()},
                     log);
  const auto readerStarted = [&] {
    std::ifstream children("/proc/" + std::to_string(serve.pid()) + "/task/" + std::to_string(serve.pid()) + "/children");
    std::string any;
    return static_cast<bool>(children >> any);
  };
  // Bounded by what it waits for: the ORB and the catalogue's first files.
  for (int k = 0; k < 3000 && !readerStarted() && serve.running(); ++k) std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(readerStarted()) << "serve never read the catalogue";
  ::kill(serve.pid(), SIGTERM);
  const std::optional<int> code = serve.waitForExit(30s);  // the deadline it would otherwise wait out: 600 s
  ASSERT_TRUE(code.has_value()) << "serve did not stop on SIGTERM while starting";
  EXPECT_EQ(*code, 128 + SIGTERM);
  std::ifstream in(log);
  const std::string said((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(said.find("serve: stopped by signal 15 while starting"), std::string::npos) << said;
}

}  // namespace
}  // namespace fv
