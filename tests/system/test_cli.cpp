// The front door as a user runs it: friend-vision segment, its JSON, its
// files, and its one-line refusals with exit code 2 and no partial output.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli_runner.hpp"
#include "test_support.hpp"

namespace fv {
namespace {

namespace fs = std::filesystem;

using test::CliRun;

class Cli : public testing::Test {
 protected:
  void SetUp() override {
    scratch = std::make_unique<test::ScratchDir>(
        std::string("cli-") + testing::UnitTest::GetInstance()->current_test_info()->name());
    dir = scratch->path();
    smarties = test::sampleDir() + "/smarties.png";
  }
  CliRun run(const std::string& args) { return test::runCli(args, dir); }
  std::size_t filesIn(const fs::path& folder) {
    if (!fs::exists(folder)) return 0;
    return std::distance(fs::directory_iterator(folder), fs::directory_iterator());
  }
  std::unique_ptr<test::ScratchDir> scratch;
  fs::path dir;
  std::string smarties;
};

TEST_F(Cli, JsonHasTheContractKeysAndTheMasksExist) {
  const fs::path masks = dir / "masks";
  const CliRun r = run("segment " + smarties + " --json --masks " + masks.string() + " --report " +
                    (dir / "report.png").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["roi"], (nlohmann::json{{"x", 0}, {"y", 0}, {"width", 413}, {"height", 356}}));
  EXPECT_EQ(j["mode"], "robust");
  ASSERT_EQ(j["characteristic"].size(), 180u);
  const auto& s = j["characteristic"][5];
  EXPECT_EQ(s["increment"], 5);
  EXPECT_EQ(s["interval"], (nlohmann::json{5, 25}));
  EXPECT_TRUE(s["segmented"].is_number_integer());
  EXPECT_TRUE(s["surrounded"].is_number_integer());
  EXPECT_TRUE(s["uncertainty"].is_number());
  ASSERT_EQ(j["objects"].size(), 5u);
  std::multiset<std::string> colours;
  for (std::size_t k = 0; k < 5; ++k) {
    const auto& o = j["objects"][k];
    EXPECT_EQ(o["interval"].size(), 2u);
    colours.insert(o.value("color", ""));
    EXPECT_EQ(o["mask"], (masks / ("object-" + std::to_string(k) + ".png")).string());
    const cv::Mat mask = cv::imread(o["mask"].get<std::string>(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(mask.type(), CV_8UC1);
    EXPECT_EQ(mask.size(), cv::Size(413, 356));
    const auto& b = o["blobs"][0];
    EXPECT_EQ(b["dominant"], true);
    EXPECT_EQ(b["hu"].size(), 7u);
    EXPECT_EQ(b["bbox"].size(), 4u);
    EXPECT_EQ(b["centroid"].size(), 2u);
    EXPECT_GE(b["area"].get<int>(), 30);
  }
  EXPECT_EQ(colours, (std::multiset<std::string>{"blue", "brown", "green", "orange", "red"}));  // smarties' candies
  const cv::Mat report = cv::imread((dir / "report.png").string());
  EXPECT_FALSE(report.empty());
  EXPECT_EQ(filesIn(masks), 5u);  // no temporaries left behind
}

TEST_F(Cli, HumanSummaryNamesTheObjects) {
  const CliRun r = run("segment " + smarties + " --roi 240,85,60,62");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("1 object from"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("object 0: green"), std::string::npos) << r.out;
}

TEST_F(Cli, PaperAndOpenLoopModesAreReported) {
  for (const char* mode : {"paper", "open-loop"}) {
    const CliRun r = run("segment " + smarties + " --json --" + mode);
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["mode"], mode);
    EXPECT_EQ(j["characteristic"].size(), 160u);
  }
}

void expectRefusal(const CliRun& r, const std::string& reason) {
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(reason), std::string::npos) << r.err;
}

TEST_F(Cli, BadInputIsOneLineExitTwoAndNoFiles) {
  const std::string outputs =
      " --masks " + (dir / "m").string() + " --report " + (dir / "r.png").string();
  expectRefusal(run("segment " + (dir / "nope.png").string() + outputs), "does not exist");
  std::ofstream(dir / "junk.png") << "not a png";
  expectRefusal(run("segment " + (dir / "junk.png").string() + outputs), "cannot be read as an image");
  cv::imwrite((dir / "grey1.png").string(), cv::Mat(20, 20, CV_8UC1, cv::Scalar(90)));
  expectRefusal(run("segment " + (dir / "grey1.png").string() + outputs), "not a colour image: it has 1 channel");
  cv::imwrite((dir / "grey3.png").string(), cv::Mat(20, 20, CV_8UC3, cv::Scalar(90, 90, 90)));
  expectRefusal(run("segment " + (dir / "grey3.png").string() + outputs), "every pixel is grey");
  expectRefusal(run("segment " + smarties + " --roi 400,10,50,50" + outputs), "is not inside the 413x356 image");
  expectRefusal(run("segment " + smarties + " --roi 0,0,0,0" + outputs), "at least 3x3");
  expectRefusal(run("segment " + smarties + " --roi 1,2,3" + outputs), "is not X,Y,W,H");
  expectRefusal(run("segment " + smarties + " --width 0" + outputs), "interval width must be in [1,60], got 0");
  expectRefusal(run("segment " + smarties + " --width 99" + outputs), "got 99");
  expectRefusal(run("segment " + smarties + " --paper --open-loop" + outputs), "excludes");
  expectRefusal(run("segment " + smarties + " --report " + (dir / "r.txt").string()), "cannot encode");
  expectRefusal(run("frobnicate"), "frobnicate");
  EXPECT_FALSE(fs::exists(dir / "m"));
  EXPECT_FALSE(fs::exists(dir / "r.png"));
}

TEST_F(Cli, UnwritableOutputIsARuntimeFailureThatLeavesNothing) {
  std::ofstream(dir / "file") << "x";
  const CliRun r = run("segment " + smarties + " --masks " + (dir / "file" / "m").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("cannot create mask folder"), std::string::npos) << r.err;
}

TEST_F(Cli, HelpIsNotAnError) {
  const CliRun r = run("segment --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--open-loop"), std::string::npos);
}

TEST_F(Cli, ClassesPrintsWhatTheWorldModelKnowsOfEachClass) {
  const CliRun all = run("classes");
  ASSERT_EQ(all.code, 0) << all.err;
  EXPECT_EQ(std::count(all.out.begin(), all.out.end(), '\n'), 6) << all.out;
  EXPECT_NE(all.out.find("bottle: standing_cylinder; radius 0.020-0.060 m, height 0.150-0.400 m; feature points: top centre,"),
            std::string::npos)
      << all.out;
  const CliRun one = run("classes handle --json");
  ASSERT_EQ(one.code, 0) << one.err;
  const nlohmann::json handle = nlohmann::json::parse(one.out);
  ASSERT_EQ(handle.size(), 1u);
  EXPECT_EQ(handle[0]["shape"], "lying_bar");
  EXPECT_EQ(handle[0]["sizes_m"]["length"], nlohmann::json::array({0.08, 0.30}));
  EXPECT_EQ(handle[0]["feature_points"].size(), 2u);

  const CliRun unknown = run("classes cup");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_EQ(unknown.err, "friend-vision: no class 'cup' among the class models; there are: book, bottle, "
                         "fridge-door-handle, glass, handle, tray\n");
  const std::filesystem::path folder = dir / "classes";
  std::filesystem::create_directories(folder);
  std::ofstream(folder / "glass.yml") << "%YAML:1.0\n---\nname: glass\nshape: cone\n";
  const CliRun bad = run("classes --classes " + folder.string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.err, "friend-vision: class model '" + (folder / "glass.yml").string() +
                         "', key 'shape': 'cone' is not a shape: expected standing_cylinder, lying_bar or box\n");
}

}  // namespace
}  // namespace fv
