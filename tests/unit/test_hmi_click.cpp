// The HMI's click through the seam of a cycle's calls, on scripted skills
// and no process: DefineROI.fromPixel, segment and extract in that order,
// the object classified, the answer in words; a pixel outside the image is
// refused before any skill is called.
#include <gtest/gtest.h>

#include "client/hmi/hmi_actions.hpp"
#include "scripted_skills.hpp"

namespace fv {
namespace {

using test::ScriptedSkills;

const std::vector<ObjectClass> kClasses{{"box", "green", "height", 1, 1000}};

TEST(HmiClick, TheObjectUnderThePixelIsSegmentedMeasuredAndClassified) {
  ScriptedSkills skills;
  const CyclePair pair = skills.acquire({}, kNoLease);
  const ClickResult click = clickObject(skills, pair, {60, 45}, kClasses, {});
  EXPECT_EQ(skills.calls(ScriptedSkills::kRoi), 1);
  EXPECT_EQ(skills.calls(ScriptedSkills::kSegment), 1);
  EXPECT_EQ(skills.calls(ScriptedSkills::kExtract), 1);
  ASSERT_EQ(click.segmentation.objects.size(), 1u);
  EXPECT_EQ(click.classes, std::vector<std::string>{"box"});
  EXPECT_TRUE(click.roi.box.contains({60, 45}));
  const nlohmann::json j = toJson(click);
  EXPECT_EQ(j["chosen"], 0);
  EXPECT_EQ(j["answer"], "a green box, hue interval [46,66], 125.0 cm high and 100.0 cm wide, 12.5 m away");
}

TEST(HmiClick, APixelOutsideTheImageIsRefusedBeforeAnySkillIsCalled) {
  ScriptedSkills skills;
  const CyclePair pair = skills.acquire({}, kNoLease);
  EXPECT_THROW(clickObject(skills, pair, {128, 10}, kClasses, {}), InvalidInput);
  EXPECT_EQ(skills.calls(ScriptedSkills::kRoi), 0);
}

TEST(HmiClick, ABusyDefineROIIsTheClicksFailure) {
  ScriptedSkills skills;
  skills.fail(ScriptedSkills::kRoi, SkillFailure("SkillBusy", "busy: finding the fridge for another caller"));
  const CyclePair pair = skills.acquire({}, kNoLease);
  EXPECT_THROW(clickObject(skills, pair, {60, 45}, kClasses, {}), SkillFailure);
  EXPECT_EQ(skills.calls(ScriptedSkills::kSegment), 0);
}

}  // namespace
}  // namespace fv
