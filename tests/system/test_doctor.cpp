// `friend-vision doctor` against a real installation: a private omniNames
// and one `friend-vision serve` of every skill but DefineROI (whose name is
// then the unbound one), configured by a config file as on a robot. Each
// check that fails says what is wrong in words; the exit code is 1.
#include <gtest/gtest.h>

#include <fstream>

#include "camera/calibration.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "served_skills.hpp"

namespace fv {
namespace {

namespace fs = std::filesystem;

class Doctor : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    served_ = new test::ServedSkills(
        "doctor", {"--skills", "AcquireStereo,ClosedLoopSegment,ExtractFeatures,Reconstruct,WorldModel", "--db", "{scratch}/world.db"});
  }
  static void TearDownTestSuite() {
    delete served_;
    served_ = nullptr;
  }
  void SetUp() override { ASSERT_TRUE(served_->ready()) << "the server did not start"; }

  /// A config file of the installation, with `extra` lines after it.
  static std::string config(const std::string& extra = "") {
    const fs::path file = served_->scratch() / "friend-vision.conf";
    std::ofstream(file) << "naming = " << served_->address() << "\ndb = " << (served_->scratch() / "world.db").string()
                        << "\nmin-free-mb = 1\n" << extra;
    return file.string();
  }
  static test::CliRun doctor(const std::string& configFile, const std::string& args = "") {
    return served_->cli("--config " + configFile + " doctor " + args);
  }
  static bool has(const test::CliRun& r, const std::string& line) { return r.out.find(line + "\n") != std::string::npos; }

  static test::ServedSkills* served_;
};
test::ServedSkills* Doctor::served_ = nullptr;

TEST_F(Doctor, SaysWhichNameIsNotBoundAndWhichUnitToStart) {
  const test::CliRun r = doctor(config());
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_TRUE(has(r, "ok    naming service: " + served_->address() + " answers")) << r.out;
  EXPECT_TRUE(has(r, "ok    FRIEND/Vision/AcquireStereo: bound, its server answers")) << r.out;
  EXPECT_TRUE(has(r, "FAIL  FRIEND/Vision/DefineROI: not bound in the naming service; start "
                     "friend-vision-serve@DefineROI.service"))
      << r.out;
  EXPECT_TRUE(has(r, "ok    FRIEND/WorldModel: bound, its server answers")) << r.out;
  EXPECT_TRUE(has(r, "ok    camera (synthetic source): synthetic scene 'fridge', lighting 'neutral' delivered a "
                     "1024x768 pair, calibration 'synthetic-bumblebee2-1024x768'"))
      << r.out;
  EXPECT_TRUE(has(r, "ok    World Model " + (served_->scratch() / "world.db").string() +
                         ": writable, open in a server (its journal is there)"))
      << r.out;
  EXPECT_NE(r.out.find("ok    free disk: "), std::string::npos) << r.out;
  EXPECT_EQ(r.err, "friend-vision: 1 of 10 checks failed\n");
}

TEST_F(Doctor, AWorldModelThatCannotBeWrittenFails) {
  const fs::path missing = served_->scratch() / "no-such-folder" / "world.db";
  test::CliRun r = doctor(config(), "--db " + missing.string());  // the command line beats the file
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r, "FAIL  World Model " + missing.string() + ": its folder " + missing.parent_path().string() +
                         " does not exist"))
      << r.out;

  const fs::path text = served_->scratch() / "notes.db";
  std::ofstream(text) << std::string(200, 'x');
  r = doctor(config(), "--db " + text.string());
  EXPECT_TRUE(has(r, "FAIL  World Model " + text.string() + ": is not an SQLite file")) << r.out;
  r = doctor(config(), "--db " + served_->scratch().string());
  EXPECT_TRUE(has(r, "FAIL  World Model " + served_->scratch().string() + ": is not a regular file")) << r.out;
}

TEST_F(Doctor, ACalibrationOfAnotherCameraFailsAndTheRightOnePasses) {
  StereoCalibration calibration = syntheticCalibration();
  const fs::path right = served_->scratch() / "synthetic.yaml";
  saveCalibration(calibration, right.string());
  test::CliRun r = doctor(config("calibration = " + right.string() + "\n"));
  EXPECT_TRUE(has(r, "ok    calibration " + right.string() +
                         ": readable, 'synthetic-bumblebee2-1024x768' for 1024x768 pairs, matches the camera's pairs"))
      << r.out;

  calibration.id = "bumblebee-640";
  calibration.imageSize = cv::Size(640, 480);
  const fs::path other = served_->scratch() / "other.yaml";
  saveCalibration(calibration, other.string());
  r = doctor(config("calibration = " + other.string() + "\n"));
  EXPECT_TRUE(has(r, "FAIL  calibration " + other.string() +
                         ": is 'bumblebee-640' for 640x480 pairs, but the camera delivers 1024x768: calibrate this "
                         "camera (friend-vision calibrate)"))
      << r.out;

  const fs::path unreadable = served_->scratch() / "missing.yaml";
  r = doctor(config("calibration = " + unreadable.string() + "\n"));
  EXPECT_NE(r.out.find("FAIL  calibration " + unreadable.string() + ": not readable: "), std::string::npos) << r.out;
}

TEST_F(Doctor, TooLittleFreeDiskFails) {
  const test::CliRun r = doctor(config(), "--min-free-mb 1e12");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("FAIL  free disk: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" (1000000000000 MB wanted)\n"), std::string::npos) << r.out;
}

TEST_F(Doctor, ANamingServiceThatDoesNotAnswerStopsTheNameChecks) {
  const std::string nowhere = "corbaname::127.0.0.1:" + std::to_string(freeLoopbackPort());
  const test::CliRun r = doctor(config(), "--naming " + nowhere);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("FAIL  naming service: " + nowhere + " does not answer ("), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("is friend-vision-names.service running?\n"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("FRIEND/Vision"), std::string::npos) << r.out;  // nothing to resolve names in
}

TEST_F(Doctor, AServerThatIsGoneLeavesAStaleNameThatIsReported) {
  served_->server().stop();
  const test::CliRun r = doctor(config());
  served_->restartServer({"--skills", "AcquireStereo,ClosedLoopSegment,ExtractFeatures,Reconstruct,WorldModel", "--db",
                          "{scratch}/world.db"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("FAIL  FRIEND/Vision/AcquireStereo: bound, but its server does not answer (TRANSIENT); is "
                       "friend-vision-serve@AcquireStereo.service running?"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("camera"), std::string::npos) << r.out;  // no server to take a pair
}

TEST(DoctorConfig, AnUnknownKeyIsNamedWithItsLine) {
  test::ScratchDir dir("doctor-config");
  const fs::path file = dir.path() / "bad.conf";
  std::ofstream(file) << "# a comment\nnaming = corbaname::127.0.0.1:2809\ncolour = red\n";
  const test::CliRun r = test::runCli("--config " + file.string() + " doctor", dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "friend-vision: config file '" + file.string() +
                       "' line 3: unknown key 'colour' (known: allow-servers, calibration, db, db-max-pages, keep-days, keep-looks, "
                       "min-free-mb, naming, root, source, endpoint.<Skill> (AcquireStereo, DefineROI, "
                       "ClosedLoopSegment, ExtractFeatures, Reconstruct, WorldModel))\n");
}

TEST(DoctorConfig, AMissingExplicitFileAndALineWithoutEqualsAreErrors) {
  test::ScratchDir dir("doctor-config-2");
  test::CliRun r = test::runCli("--config " + (dir.path() / "none.conf").string() + " doctor", dir.path());
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "friend-vision: config file '" + (dir.path() / "none.conf").string() + "' cannot be read\n");
  const fs::path file = dir.path() / "bad.conf";
  std::ofstream(file) << "naming corbaname::127.0.0.1:2809\n";
  r = test::runCli("--config " + file.string() + " doctor", dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "friend-vision: config file '" + file.string() +
                       "' line 1: expected KEY = VALUE, got 'naming corbaname::127.0.0.1:2809'\n");
}

TEST(DoctorConfig, VersionIsTheProjectsVersion) {
  test::ScratchDir dir("doctor-version");
  const test::CliRun r = test::runCli("--version", dir.path());
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, "friend-vision " FV_PROJECT_VERSION "\n");
}

}  // namespace
}  // namespace fv
