// friend-vision demo, the main job, as a user runs it: the answer, the
// Table 1 keys, the files it leaves, and no process left behind, also when
// it is interrupted.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <thread>

#include "cli_runner.hpp"
#include "proc_files.hpp"
#include "client/processes/local_processes.hpp"
#include "worldmodel/world_model.hpp"

namespace fv {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

/// Processes whose command line mentions `text` (read from /proc).
int processesMentioning(const std::string& text) {
  int found = 0;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    std::string cmdline = test::readProcFileOrEmpty(entry.path() / "cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    if (cmdline.find(text) != std::string::npos && cmdline.find("test_demo") == std::string::npos) ++found;
  }
  return found;
}

std::string namingAddress(const std::string& progress) {
  std::smatch m;
  if (!std::regex_search(progress, m, std::regex("corbaname::127\\.0\\.0\\.1:[0-9]+"))) return "";
  return m.str();
}

TEST(Demo, FindsTheBottleMeasuresTheObjectsAndLeavesNoProcess) {
  test::ScratchDir scratch("demo");
  const fs::path out = scratch.path() / "out";
  const test::CliRun r = test::runCli("demo --json --out " + out.string(), scratch.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["succeeded"].get<bool>());
  // One row per target of the scene's truth, found or not: each must have
  // been found by the run and measured within 3 %.
  std::set<std::string> targets;
  for (const auto& o : j["objects"]) {
    targets.insert(o.value("object", ""));
    ASSERT_TRUE(o.value("found", false)) << o.dump();
    for (const char* key : {"color", "interval", "height_px", "height_cm", "truth", "error_percent"})
      EXPECT_TRUE(o.contains(key)) << key << ": " << o.dump();
    EXPECT_EQ(o["color"], o["truth"]["color"]) << o.dump();
    EXPECT_LE(std::abs(o.value("error_percent", 100.0)), 3.0) << o.dump();
  }
  EXPECT_EQ(targets, (std::set<std::string>{"bottle", "glass", "handle"}));
  EXPECT_EQ(j["summary"]["within_3_percent"], 3) << j["summary"].dump();
  EXPECT_TRUE(fs::exists(out / "demo-report.png"));
  WorldModel world((out / "friend-vision.db").string());
  EXPECT_EQ(world.runs().size(), 1u);
  EXPECT_EQ(world.phasesOf(world.runs()[0].id).size(), 2u);
  const std::vector<ObjectSighting> bottles = world.objectsOfClass("bottle", 5);
  ASSERT_FALSE(bottles.empty());
  // Its label splits the bottle in two blobs: the World Model keeps both
  // parts' box (the paper's height), and the demo's px is that box's.
  const ObjectRecord& bottle = bottles.front().object;
  ASSERT_TRUE(bottle.extent.has_value());
  EXPECT_GT(bottle.extent->height, bottle.bbox.height + 50);
  int bottleRows = 0;
  for (const auto& o : j["objects"])
    if (o["object"] == "bottle") {
      ++bottleRows;
      EXPECT_EQ(o["height_px"].get<int>(), bottle.extent->height) << o.dump();
    }
  EXPECT_EQ(bottleRows, 1);
  const std::string naming = namingAddress(r.err);
  ASSERT_FALSE(naming.empty()) << r.err;
  EXPECT_EQ(processesMentioning(naming), 0) << "a server of the demo is still running";
}

TEST(Demo, CtrlCStopsEveryProcessItStarted) {
  test::ScratchDir scratch("demo-interrupted");
  ChildProcess demo({FV_CLI, "demo", "--out", (scratch.path() / "out").string()});
  const std::string line = demo.waitForLine("naming service:", 30s);
  const std::string naming = namingAddress(line);
  ASSERT_FALSE(naming.empty()) << line;
  ASSERT_FALSE(demo.waitForLine("skill servers:", 60s).empty());
  EXPECT_GE(processesMentioning(naming), 4);  // the four skill servers
  demo.stop(SIGINT);
  for (int k = 0; k < 50 && processesMentioning(naming) > 0; ++k) std::this_thread::sleep_for(100ms);
  EXPECT_EQ(processesMentioning(naming), 0);
}

}  // namespace
}  // namespace fv
