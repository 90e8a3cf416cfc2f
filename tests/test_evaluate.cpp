// `friend-vision evaluate` against the target: heights (the lying
// handle's length) within 3% of the truth at 0.6-1.2 m under every lighting.
// What is not achieved is listed, with what is measured instead, so that a
// regression and an improvement both fail here (docs/results-metric.md).
#include <cmath>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "client/evaluate_command.hpp"

namespace fv {
namespace {

struct Known { double maxErrorPercent; const char* why; };

/// scene/lighting/object -> the bound that is achieved instead of 3%.
const std::map<std::string, Known> kShortOfTarget = {
    {"fridge/dim/glass", {4.0, "top band's depth is between the rim's apex and the centroid's"}},
    {"fridge/warm/glass", {4.0, "same"}},
    {"fridge/cool/glass", {4.0, "same"}},
    {"fridge/warm/bottle", {5.0, "the warm cast leaves part of the lower bottle achromatic"}},
    {"tray/neutral/glass", {6.0, "steeper view from above: same as the fridge glass"}},
    {"tray/dim/glass", {6.0, "same"}},
    {"tray/warm/glass", {6.0, "same"}},
    {"tray/cool/glass", {6.0, "same"}},
    {"tray/bright/glass", {6.0, "same"}},
};
/// Not found as its own object (see the doc): handle and carton merge under
/// the warm lamp; in the dim fridge the handle is not found.
const std::map<std::string, const char*> kNotMeasured = {
    {"fridge/warm/handle", "merged with the orange carton"},
    {"fridge/dim/handle", "not found"},
};

TEST(Evaluate, HeightsWithinThreePercentExceptTheListedCases) {
  const std::vector<Evaluation> results = evaluateScenes({});
  ASSERT_EQ(results.size(), 40u);
  for (const Evaluation& e : results) {
    const std::string key = e.scene + "/" + e.lighting + "/" + e.object;
    SCOPED_TRACE(key + ": " + (e.found ? e.colour + " " + std::to_string(e.sizeCm) + " cm" : "not found"));
    EXPECT_GE(e.distance, 0.6);
    EXPECT_LE(e.distance, 1.25);
    if (kNotMeasured.count(key)) {
      EXPECT_FALSE(e.found && std::abs(e.errorPercent()) <= 3.0) << "now achieved: update the lists and the doc";
      continue;
    }
    ASSERT_TRUE(e.found);
    ASSERT_FALSE(std::isnan(e.errorPercent()));
    const auto known = kShortOfTarget.find(key);
    const double bound = known == kShortOfTarget.end() ? 3.0 : known->second.maxErrorPercent;
    EXPECT_LE(std::abs(e.errorPercent()), bound);
    if (known != kShortOfTarget.end()) {
      EXPECT_GT(std::abs(e.errorPercent()), 3.0) << "now achieved: update the lists and the doc";
    }
    EXPECT_EQ(e.colour, e.truthColour);
  }
}

TEST(Evaluate, JsonHasTheKeysPerObjectAndASummary) {
  const nlohmann::json j = toJson(evaluateScenes({{"library"}, {"neutral"}, true}));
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
