// The in-process skills (client/cycle/local_skills.hpp) are the steps of
// skills/cycle/vision_cycle.hpp: a cycle through them equals runCycle on
// the same pair digit for digit, acquired as AcquireStereo acquires, with
// no ORB in the process.
#include <gtest/gtest.h>

#include "base/data_paths.hpp"
#include "camera/sources/stereo_sources.hpp"
#include "client/cycle/local_skills.hpp"
#include "skills/cycle/vision_cycle.hpp"

namespace fv {
namespace {

class LocalSkillsTest : public testing::Test {
 protected:
  LocalSkillsTest()
      : configured(makeStereoSource("synthetic:fridge:neutral")),
        skills(loadContainerLocator(catalogueDir()), *configured.source, configured.geometry) {}

  ConfiguredSource configured;
  LocalSkills skills;
  const CallBudget budget;
};

TEST_F(LocalSkillsTest, ACycleThroughTheSeamEqualsRunCycleDigitForDigit) {
  const CyclePair pair = skills.acquire(budget, kNoLease);
  ASSERT_EQ(pair.size, cv::Size(pair.frame.left.cols, pair.frame.left.rows));
  EXPECT_EQ(pair.source, "AcquireStereo");
  const ContainerRoi fridge = skills.fromContainer(pair, "fridge", std::nullopt, budget);
  EXPECT_EQ(fridge.name, "fridge");
  const CycleSegmentation seg = skills.segment(pair, fridge.rect, SegmentationOptions{}, Masks::Held, budget);
  const std::vector<ObjectFeatures> features = skills.extract(pair, seg, budget);

  const CycleResult direct = runCycle(pair.frame.left, pair.frame.right, fridge.rect, configured.geometry);
  ASSERT_EQ(seg.objects.size(), direct.segmentation.objects.size());
  ASSERT_EQ(features.size(), direct.features.size());
  ASSERT_FALSE(features.empty()) << "the fridge holds objects";
  EXPECT_EQ(seg.roi, direct.segmentation.roi);
  for (std::size_t k = 0; k < features.size(); ++k) {
    EXPECT_EQ(seg.objects[k].interval, direct.segmentation.objects[k].interval);
    EXPECT_EQ(cv::countNonZero(seg.objects[k].mask != direct.segmentation.objects[k].mask), 0);
    EXPECT_EQ(features[k].extent.bbox, direct.features[k].extent.bbox);
    ASSERT_EQ(features[k].metric.has_value(), direct.features[k].metric.has_value());
    if (features[k].metric) {
      EXPECT_EQ(features[k].metric->height, direct.features[k].metric->height);
      EXPECT_EQ(features[k].metric->position, direct.features[k].metric->position);
    }
  }
}

TEST_F(LocalSkillsTest, EachAcquireIsTheSourcesNextPair) {
  EXPECT_EQ(skills.acquire(budget, kNoLease).frame.sequence, 0u);
  EXPECT_EQ(skills.acquire(budget, kNoLease).frame.sequence, 1u);
}

TEST_F(LocalSkillsTest, ARoiOutsideThePairIsInvalidInput) {
  const CyclePair pair = skills.acquire(budget, kNoLease);
  EXPECT_THROW(skills.segment(pair, cv::Rect(pair.size.width - 10, 0, 20, 20), SegmentationOptions{}, Masks::Held, budget),
               InvalidInput);
}

TEST(LocalSkills, APairWithoutItsPixelsHereIsInvalidInput) {
  LocalSkills skills(nullptr);
  CyclePair elsewhere;  // as the skills of a naming service hand one out: a handle, no pixels
  elsewhere.size = cv::Size(64, 48);
  EXPECT_THROW(skills.segment(elsewhere, cv::Rect(0, 0, 8, 8), SegmentationOptions{}, Masks::Held, {}), InvalidInput);
  EXPECT_THROW(skills.acquire({}, kNoLease), InvalidInput) << "no source: adopted pairs only";
  EXPECT_THROW(skills.adopt(cv::Mat(4, 4, CV_8UC3), cv::Mat(4, 5, CV_8UC3), {}), InvalidInput);
}

}  // namespace
}  // namespace fv
