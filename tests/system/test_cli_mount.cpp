// `friend-vision calibrate-mount` from files: views drawn with a known
// mount written as PNGs beside their views file, the calibration of the
// rig, the mount written, reported and loadable; a views file with a bad
// key is refused naming it.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <fstream>
#include <iomanip>

#include "camera/calibration.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "cli_runner.hpp"
#include "mount_views.hpp"
#include "test_support.hpp"

namespace fv {
namespace {

using namespace test::mount_views;

/// The views as files: view-N.png and views.yml; the rig's calibration.
void writeViews(const std::filesystem::path& dir, const std::vector<MountView>& views, const std::string& extra = "") {
  std::ofstream yml(dir / "views.yml");
  yml << std::setprecision(17) << "%YAML:1.0\n---\nviews:\n";
  for (std::size_t k = 0; k < views.size(); ++k) {
    const std::string name = "view-" + std::to_string(k) + ".png";
    cv::imwrite((dir / name).string(), views[k].image);
    yml << "  - { image: \"" << name << "\", rotation: [";
    for (int i = 0; i < 9; ++i) yml << (i ? ", " : "") << views[k].gripperRotation.val[i];
    yml << "], translation: [" << views[k].gripperTranslation[0] << ", " << views[k].gripperTranslation[1] << ", "
        << views[k].gripperTranslation[2] << "] }\n";
  }
  yml << extra;
  SyntheticRig rig;
  rig.principal = {kCx, kCy};
  saveCalibration(syntheticCalibration(rig), (dir / "calibration.yml").string());
}

TEST(CliMount, CalibrateMountWritesTheMountItReportsWithItsResidual) {
  test::ScratchDir scratch("cli-mount");
  writeViews(scratch.path(), goodViews());
  const std::string out = (scratch.path() / "mount.yml").string();
  const test::CliRun r = test::runCli("calibrate-mount --views " + (scratch.path() / "views.yml").string() +
                                          " --calibration " + (scratch.path() / "calibration.yml").string() +
                                          " --board 7x5 --square 0.03 --out " + out + " --json",
                                      scratch.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["views_used"], 8);
  EXPECT_LT(j["rms_px"].get<double>(), 0.5);
  const CameraMount back = loadCameraMount(out);
  EXPECT_LT(cv::norm(back.translation - trueMount().translation), 0.001);
}

TEST(CliMount, AViewWithoutItsTranslationIsRefusedNamingTheKey) {
  test::ScratchDir scratch("cli-mount-bad");
  std::vector<MountView> views = goodViews();
  writeViews(scratch.path(), views, "  - { image: \"view-0.png\", rotation: [1, 0, 0, 0, 1, 0, 0, 0, 1] }\n");
  const test::CliRun r = test::runCli("calibrate-mount --views " + (scratch.path() / "views.yml").string() +
                                          " --calibration " + (scratch.path() / "calibration.yml").string() +
                                          " --board 7x5 --square 0.03 --out " + (scratch.path() / "m.yml").string(),
                                      scratch.path());
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("views[8].translation"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(scratch.path() / "m.yml"));
}

}  // namespace
}  // namespace fv
