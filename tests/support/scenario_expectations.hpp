#pragma once
// What a successful run of tests/fixtures/scenario-glass.json leaves in the
// World Model, checked the same way wherever the scenario runs (one
// machine, or three network namespaces).
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "worldmodel/world_model.hpp"

namespace fv::test {

inline void expectGlassScenarioStored(const std::string& db) {
  WorldModel world(db);
  const std::vector<RunRecord> runs = world.runs();
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].outcome, Outcome::Succeeded);
  const std::vector<PhaseRecord> phases = world.phasesOf(runs[0].id);
  ASSERT_EQ(phases.size(), 2u);
  EXPECT_EQ(phases[0].name, "monitor");
  EXPECT_EQ(phases[0].outcome, Outcome::Succeeded);
  EXPECT_EQ(phases[1].name, "grasp");
  EXPECT_EQ(phases[1].outcome, Outcome::Succeeded);
  const auto glasses = world.objectsOfClass("glass", 10);
  ASSERT_EQ(glasses.size(), 2u);  // one sighting per phase
  ASSERT_TRUE(glasses[0].object.metric.has_value());
  EXPECT_NEAR(glasses[0].object.metric->z, 0.86, 0.05);  // the scene's glass stands 0.86 m away
  EXPECT_EQ(world.stats().segmentations, 2);
}

}  // namespace fv::test
