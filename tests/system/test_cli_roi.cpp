// friend-vision roi, run as a user runs it: opencv-doc's box found in
// box_in_scene.png (JSON against the hand-measured corners), NotFound on
// smarties.png (exit 1 with the figures), bad input (exit 2), a click.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli_runner.hpp"
#include "test_support.hpp"

namespace fv {
namespace {

class CliRoi : public testing::Test {
 protected:
  test::ScratchDir scratch{"cli-roi"};
  std::string sample(const std::string& name) { return "'" + test::sampleDir() + "/" + name + "'"; }
  test::CliRun run(const std::string& args) { return test::runCli("roi " + args, scratch.path()); }
};

/// tests/fixtures/box_in_scene_corners.csv: "name,x,y" lines, TL TR BR BL.
std::vector<cv::Point2d> fixtureCorners() {
  std::ifstream in(test::fixture("box_in_scene_corners.csv"));
  std::vector<cv::Point2d> corners;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    std::string name;
    cv::Point2d p;
    if (fields >> name >> p.x >> p.y) corners.push_back(p);
  }
  return corners;
}

TEST_F(CliRoi, FindsTheBoxAndPrintsTheContract) {
  const test::CliRun r = run("--model " + sample("box.png") + " --scene " + sample("box_in_scene.png") +
                             " --container box --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const auto truth = fixtureCorners();
  ASSERT_EQ(truth.size(), 4u);
  ASSERT_EQ(j["corners"].size(), 4u);
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d c(j["corners"][k][0].get<double>(), j["corners"][k][1].get<double>());
    EXPECT_LT(cv::norm(c - truth[k]), 3.0) << "corner " << k << " " << c << " vs " << truth[k];
  }
  for (const char* key : {"x", "y", "width", "height"}) EXPECT_TRUE(j["rect"][key].is_number_integer()) << key;
  EXPECT_GE(j["inliers"].get<int>(), 15);
  // The box's 3 cm of depth make the ROI larger than the model's face.
  const test::CliRun alone = run("--model " + sample("box.png") + " --scene " + sample("box_in_scene.png") + " --json");
  ASSERT_EQ(alone.code, 0) << alone.err;
  EXPECT_LE(nlohmann::json::parse(alone.out)["rect"]["width"].get<int>(), j["rect"]["width"].get<int>());
}

TEST_F(CliRoi, ABoxThatIsNotThereIsExitOneWithTheFigures) {
  const test::CliRun r = run("--model " + sample("box.png") + " --scene " + sample("smarties.png"));
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(r.err.rfind("friend-vision: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("inliers, need 15"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST_F(CliRoi, BadInputIsExitTwoWithOneLine) {
  const std::string grey = (scratch.path() / "grey.png").string();
  cv::imwrite(grey, test::sampleImage("box_in_scene.png"));
  const std::string notImage = (scratch.path() / "notes.png").string();
  std::ofstream(notImage) << "not a picture";
  for (const std::string& args :
       {"--model /nonexistent/box.png --scene " + sample("box_in_scene.png"),
        "--model " + sample("box.png") + " --scene " + notImage,
        "--model " + sample("box.png") + " --scene " + sample("box_in_scene.png") + " --container cupboard",
        "--pixel 100,100 --scene " + grey, "--pixel 100 --scene " + sample("smarties.png"),
        "--scene " + sample("smarties.png")}) {
    SCOPED_TRACE(args);
    const test::CliRun r = run(args);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(r.err.rfind("friend-vision: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

TEST_F(CliRoi, AClickGivesTheObjectsRoi) {
  // A blue candy of tests/fixtures/smarties_candies.csv (centre 347,238, radius 24).
  const test::CliRun r = run("--pixel 347,238 --scene " + sample("smarties.png") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const cv::Rect roi(j["rect"]["x"], j["rect"]["y"], j["rect"]["width"], j["rect"]["height"]);
  EXPECT_TRUE(roi.contains({347, 238})) << roi;
  EXPECT_LT(roi.area(), 100 * 100) << roi;
}

}  // namespace
}  // namespace fv
