// The World Model over CORBA with a real omniNames and a real `serve
// --skills WorldModel --db` process: a look stored remotely is what the HMI
// then finds (`friend-vision ask`), a bad look is refused with the reason
// and leaves nothing behind, and a full file answers StoreFailed while
// every look stored before stays.
#include <gtest/gtest.h>

#include <limits>

#include <filesystem>
#include <memory>

#include "cli_runner.hpp"
#include "client/processes/local_processes.hpp"
#include "idl/corba/reconstruction_conversions.hpp"
#include "idl/corba/idl_conversions.hpp"
#include "idl/corba/orb_runtime.hpp"
#include "skills/features/object_features.hpp"
#include "skills/segmentation/segmentation.hpp"
#include "smarties_look.hpp"
#include "test_support.hpp"
#include "worldmodel/world_model.hpp"

namespace fv {
namespace {

namespace V = ::FRIEND::Vision;
using namespace std::chrono_literals;

class RemoteWorldModel : public testing::Test {
 protected:
  void SetUp() override {
    scratch = std::make_unique<test::ScratchDir>(std::string("remote-wm-") +
                                                 testing::UnitTest::GetInstance()->current_test_info()->name());
    naming = std::make_unique<NamingService>(scratch->path() / "names");
    db = (scratch->path() / "world.db").string();
    corba::OrbConfig config;
    config.naming = naming->address();
    config.callTimeoutMs = 20000;
    orb = corba::initOrb(config, "test");
  }
  void TearDown() override {
    server.stop();
    orb->destroy();
  }
  /// `serve --skills WorldModel --db` with `extra` arguments; the servant.
  V::WorldModel_ptr serve(std::vector<std::string> extra = {}) {
    std::vector<std::string> argv{FV_CLI, "serve", "--skills", "WorldModel", "--db", db, "--naming", naming->address()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    server = ChildProcess(argv, (scratch->path() / "server.log").string());
    EXPECT_EQ(server.waitForLine("READY", 30s), "READY FRIEND/WorldModel");
    CORBA::Object_var object = corba::resolvePath(orb, corba::worldModelPath("FRIEND"));
    return V::WorldModel::_narrow(object);
  }
  WorldModelStats stats() {
    WorldModelOptions options;
    options.readOnly = true;
    return WorldModel(db, options).stats();
  }

  std::unique_ptr<test::ScratchDir> scratch;
  std::unique_ptr<NamingService> naming;
  ChildProcess server;
  std::string db;
  CORBA::ORB_var orb;
};

TEST_F(RemoteWorldModel, AStoredLookIsWhatTheHmiThenFindsInTheContainer) {
  V::WorldModel_var world = serve();
  V::StoredLook_var stored = world->storeLook(test::smartiesLook());
  ASSERT_EQ(stored->objects.length(), 5u);
  EXPECT_GT(stored->frame, 0);

  V::StoredObjects_var found = world->latestInContainer("tray", "", 10);
  ASSERT_EQ(found->length(), 5u);
  for (CORBA::ULong k = 0; k < 5; ++k) EXPECT_EQ(found[k].id, stored->objects[k]) << k;
  EXPECT_STREQ(found[0].objectClass.in(), "cup");
  EXPECT_STREQ(found[0].container.in(), "tray");

  const test::CliRun r = test::runCli("ask cup --container tray --naming " + naming->address(), scratch->path());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("an orange cup is in the tray, seen ", 0), 0u) << r.out;
  const WorldModelStats s = stats();
  EXPECT_EQ(s.frames, 1);
  EXPECT_EQ(s.rois, 1);
  EXPECT_EQ(s.segmentations, 1);
  EXPECT_EQ(s.objects, 5);
}

/// A cup's shape as Reconstruct answers it: a standing cylinder in the
/// robot's frame, its four feature points.
V::ObjectShapes cupShape(double x) {
  ShapeEstimate e;
  e.cls = "cup";
  e.position = {x, 0.1, -0.2};
  e.dimensions = {0.04, 0.1};
  e.dimensionSigmas = {0.001, 0.002};
  e.positionSigma = {0.002, 0.001, 0.001};
  e.axisSigmaDegrees = 0.1;
  e.featurePoints = {{x, 0.1, -0.1}, {x, 0.1, -0.2}};
  return corba::toIdl(std::vector<ObjectShape>{{0, "cup", e, ""}});
}

TEST_F(RemoteWorldModel, AShapeStoredWithItsLookIsAnsweredInTheRobotsFrame) {
  V::WorldModel_var world = serve();
  V::Look look = test::smartiesLook();
  look.shapes = cupShape(0.9);
  look.cameraMount = corba::toIdl(levelCameraMount());
  world->storeLook(look);
  V::StoredObjects_var found = world->latestInContainer("tray", "", 10);
  ASSERT_EQ(found->length(), 5u);
  EXPECT_TRUE(found[0].hasShape);
  EXPECT_FALSE(found[1].hasShape);
  const ShapeEstimate back = corba::toShape(found[0].fittedShape);
  EXPECT_EQ(back.shape, ShapeKind::StandingCylinder);
  EXPECT_DOUBLE_EQ(back.position[0], 0.9);
  EXPECT_DOUBLE_EQ(back.dimensions[1], 0.1);
  EXPECT_DOUBLE_EQ(back.positionSigma[0], 0.002);
  ASSERT_EQ(back.featurePoints.size(), 2u);
  // The HMI's answer says it in the robot's frame.
  const test::CliRun r = test::runCli("ask cup --container tray --naming " + naming->address(), scratch->path());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("an orange cup is in the tray at (0.900, 0.100, -0.200) m in the robot's frame (+-2 mm), a "
                        "standing cylinder 10.0 cm high, 8.0 cm across, seen ",
                        0),
            0u)
      << r.out;
  // The frame keeps the mount, so the camera frame is known too.
  WorldModelOptions options;
  options.readOnly = true;
  WorldModel file(db, options);
  EXPECT_TRUE(file.frame(1).mount.has_value());
}

TEST_F(RemoteWorldModel, AShapeWithANotANumberOrAHugeValueIsRefusedAndNothingIsStored) {
  V::WorldModel_var world = serve();
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), 1e9}) {
    V::Look look = test::smartiesLook();
    look.shapes = cupShape(bad);
    try {
      world->storeLook(look);
      ADD_FAILURE() << "a shape at " << bad << " was stored";
    } catch (const V::InvalidArgument& e) {
      EXPECT_EQ(e.info.code, V::BAD_VALUE);
      EXPECT_NE(std::string(e.info.reason.in()).find("within 100 m"), std::string::npos) << e.info.reason.in();
    }
  }
  EXPECT_EQ(stats().frames, 0);
}

TEST_F(RemoteWorldModel, AClientAsksWhatAClassIs) {
  V::WorldModel_var world = serve();
  V::ClassModel_var bottle = world->describeClass("bottle");
  EXPECT_STREQ(bottle->name.in(), "bottle");
  EXPECT_EQ(bottle->shape, V::STANDING_CYLINDER);
  ASSERT_EQ(bottle->sizes.length(), 2u);
  EXPECT_STREQ(bottle->sizes[0].dimension.in(), "radius");
  EXPECT_DOUBLE_EQ(bottle->sizes[0].min, 0.02);
  EXPECT_DOUBLE_EQ(bottle->sizes[1].max, 0.40);
  ASSERT_EQ(bottle->featurePoints.length(), 4u);
  EXPECT_STREQ(bottle->featurePoints[0].name.in(), "top centre");
  EXPECT_DOUBLE_EQ(bottle->featurePoints[0].at.z, 1.0);
  EXPECT_DOUBLE_EQ(bottle->graspRpyDegrees.y, 90.0);
  V::ClassModelList_var all = world->listClasses();
  EXPECT_EQ(all->length(), 6u);
  try {
    V::ClassModel_var never = world->describeClass("cup");
    FAIL() << "expected InvalidArgument";
  } catch (const V::InvalidArgument& e) {
    EXPECT_STREQ(e.info.reason.in(),
                 "no class 'cup' among the class models; there are: book, bottle, fridge-door-handle, glass, handle, tray");
  }
}

TEST_F(RemoteWorldModel, ABadLookIsRefusedWithTheReasonAndLeavesNothingBehind) {
  V::WorldModel_var world = serve();
  V::StoredLook_var first = world->storeLook(test::smartiesLook());

  auto refusal = [&](const V::Look& look) -> std::string {
    try {
      world->storeLook(look);
    } catch (const V::InvalidArgument& e) {
      return e.info.reason.in();
    }
    return "(stored)";
  };
  V::Look shifted = test::smartiesLook();
  shifted.region.box.x = 5;
  EXPECT_EQ(refusal(shifted), "the segmentation's ROI 413x356 at 0,0 is not the look's ROI 413x356 at 5,0");
  V::Look tooManyClasses = test::smartiesLook();
  tooManyClasses.classes.length(6);
  EXPECT_EQ(refusal(tooManyClasses), "the look has 5 objects but 5 features and 6 classes");
  // Found only inside the transaction, after the frame row went in: the
  // ROI is outside the frame the look says it belongs to.
  V::Look smallFrame = test::smartiesLook();
  smallFrame.width = 400;
  EXPECT_EQ(refusal(smallFrame).rfind("ROI rect", 0), 0u) << refusal(smallFrame);

  V::Look huge = test::smartiesLook();
  huge.width = 100000;
  EXPECT_EQ(refusal(huge), "the look's frame is 100000x356, larger than the limit of 8192 a side");

  const WorldModelStats s = stats();
  EXPECT_EQ(s.frames, 1);  // the first look's, and no frame of the refused ones
  EXPECT_EQ(s.rois, 1);
  EXPECT_EQ(s.objects, 5);
  V::StoredObjects_var found = world->latestInContainer("tray", "", 10);
  ASSERT_EQ(found->length(), 5u);
  EXPECT_EQ(found[0].id, first->objects[0]);
}

TEST_F(RemoteWorldModel, AQuotaThatIsNotANumberOfPagesIsRefusedAtStart) {
  const test::CliRun r = test::runCli("serve --skills WorldModel --db " + db + " --db-max-pages -1 --naming " +
                                          naming->address(),
                                      scratch->path());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--db-max-pages: a number of pages, 0 or more, is expected; got '-1'"), std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(db));
}

TEST_F(RemoteWorldModel, AFullFileAnswersStoreFailedAndKeepsEveryLookStoredBefore) {
  V::WorldModel_var world = serve({"--db-max-pages", "40"});
  const V::Look look = test::smartiesLook();
  int stored = 0;
  CORBA::LongLong lastObject = 0;
  std::string reason;
  for (int k = 0; k < 500 && reason.empty(); ++k) {
    try {
      V::StoredLook_var ids = world->storeLook(look);
      lastObject = ids->objects[0];
      ++stored;
    } catch (const V::StoreFailed& e) {
      reason = e.info.reason.in();
    }
  }
  ASSERT_FALSE(reason.empty()) << "40 pages took " << stored << " looks";
  EXPECT_GT(stored, 0);
  EXPECT_NE(reason.find("storing a look failed, nothing of it was stored"), std::string::npos) << reason;
  EXPECT_NE(reason.find("full"), std::string::npos) << reason;

  // Still serving, and every earlier look is there, whole.
  V::StoredObjects_var found = world->latestInContainer("tray", "", 10);
  ASSERT_EQ(found->length(), 5u);
  EXPECT_EQ(found[0].id, lastObject);
  const WorldModelStats s = stats();
  EXPECT_EQ(s.frames, stored);
  EXPECT_EQ(s.rois, stored);
  EXPECT_EQ(s.segmentations, stored);
  EXPECT_EQ(s.objects, 5 * stored);
}

}  // namespace
}  // namespace fv
