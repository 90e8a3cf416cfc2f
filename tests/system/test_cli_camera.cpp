// friend-vision camera list and calibrate, run as a user runs them.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "camera/calibration.hpp"
#include "cli_runner.hpp"
#include "test_support.hpp"

namespace fv {
namespace {

class CliCamera : public testing::Test {
 protected:
  test::ScratchDir scratch{"cli-camera"};
  std::string pairs() {
    const std::string d = test::sampleDir();
    return "--left '" + d + "/left[0-9][0-9].jpg' --right '" + d + "/right[0-9][0-9].jpg'";
  }
};

TEST_F(CliCamera, ListSaysPlainlyThatThereIsNoCamera) {
  // This machine has no FireWire bus: the command must say so, not hang.
  const test::CliRun r = test::runCli("camera list", scratch.path());
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(r.err.rfind("friend-vision: no IIDC camera found", 0), 0u) << r.err;
}

TEST_F(CliCamera, CalibrateOnTheRealChessboardPairsWritesALoadableFile) {
  const std::string out = (scratch.path() / "stereo.yaml").string();
  const test::CliRun r =
      test::runCli("calibrate " + pairs() + " --board 9x6 --square 0.025 --out " + out + " --json", scratch.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_LT(j["rms"].get<double>(), 1.0);
  EXPECT_EQ(j["pairs_used"], 13);  // opencv-doc ships 13 of the 14 pairs
  EXPECT_GT(j["baseline"].get<double>(), 0.0);
  EXPECT_GT(j["focal_px"].get<double>(), 100.0);
  const StereoCalibration loaded = loadCalibration(out);
  EXPECT_DOUBLE_EQ(loaded.rms, j["rms"].get<double>());
}

TEST_F(CliCamera, CalibrateRefusesABadBoardOrSquare) {
  const std::string out = (scratch.path() / "x.yaml").string();
  test::CliRun r = test::runCli("calibrate " + pairs() + " --board 9by6 --square 0.025 --out " + out, scratch.path());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("9by6"), std::string::npos) << r.err;
  r = test::runCli("calibrate " + pairs() + " --board 9x6 --square 0 --out " + out, scratch.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--square"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace fv
