// `friend-vision evaluate` against its target: heights (the lying
// handle's length) within 3% of the truth at 0.6-1.2 m under every lighting.
// Every one of the 40 targets is found, in its own colour, and within 3%
// (docs/results-metric.md has the table).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "client/cli/evaluate_command.hpp"

namespace fv {
namespace {

TEST(Evaluate, EveryHeightWithinThreePercent) {
  const std::vector<Evaluation> results = evaluateScenes({});
  ASSERT_EQ(results.size(), 40u);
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

}  // namespace
}  // namespace fv
