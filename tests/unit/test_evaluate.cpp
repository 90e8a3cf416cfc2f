// `friend-vision evaluate` against its target: heights (the lying
// handle's length) within 3% of the truth at 0.6-1.2 m under every lighting.
// Every one of the 45 targets is found, in its own colour, and within 3%
// (docs/results-metric.md has the table).
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "base/errors.hpp"
#include "client/cli/evaluate_command.hpp"

namespace fv {
namespace {

TEST(Evaluate, EveryHeightWithinThreePercent) {
  const std::vector<Evaluation> results = evaluateScenes({});
  ASSERT_EQ(results.size(), 45u);
  for (const Evaluation& e : results) {
    const std::string key = e.scene + "/" + e.lighting + "/" + e.object;
    SCOPED_TRACE(key + ": " + (e.found ? e.colour + " " + std::to_string(e.sizeCm) + " cm" : "not found"));
    EXPECT_GE(e.distance, 0.6);
    EXPECT_LE(e.distance, 1.25);
    ASSERT_TRUE(e.found);
    ASSERT_FALSE(std::isnan(e.errorPercent()));
    EXPECT_LE(std::abs(e.errorPercent()), 3.0);
    EXPECT_EQ(e.colour, e.truthColour);
  }
}

TEST(Evaluate, JsonHasTheKeysPerObjectAndASummary) {
  EvaluateRequest request;
  request.scenes = {"library"};
  request.lightings = {"neutral"};
  request.json = true;
  const nlohmann::json j = toJson(evaluateScenes(request));
  ASSERT_EQ(j["objects"].size(), 3u);
  for (const auto& row : j["objects"])
    for (const char* key : {"color", "interval", "height_px", "height_cm", "truth", "measure", "within_3_percent"})
      EXPECT_TRUE(row.contains(key)) << key;
  EXPECT_TRUE(j["objects"][0]["truth"].contains("height_cm"));
  EXPECT_EQ(j["summary"]["within_3_percent"], 3);
  EXPECT_TRUE(j["summary"].contains("measure"));
  EXPECT_TRUE(j["summary"].contains("matching"));
}

TEST(Evaluate, TheJsonFileHoldsWhatJsonPrintsBesideTheTable) {
  EvaluateRequest request;
  request.scenes = {"library"};
  request.lightings = {"neutral"};
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("fv-evaluate-" + std::to_string(::getpid()) + ".json");
  request.jsonFile = file.string();
  std::ostringstream table;
  runEvaluate(request, table);
  EXPECT_NE(table.str().find("3 of 3 measured objects within 3% of the truth"), std::string::npos) << table.str();
  std::ifstream in(file);
  const nlohmann::json written = nlohmann::json::parse(in);
  std::filesystem::remove(file);
  EXPECT_EQ(written, toJson(evaluateScenes(request)));

  request.jsonFile = "/nonexistent-folder/table.json";
  try {
    runEvaluate(request, table);
    FAIL() << "expected RuntimeFailure";
  } catch (const RuntimeFailure& e) {
    EXPECT_STREQ(e.what(), "cannot write /nonexistent-folder/table.json: No such file or directory");
  }
  EXPECT_FALSE(std::filesystem::exists("/nonexistent-folder"));
}

}  // namespace
}  // namespace fv
