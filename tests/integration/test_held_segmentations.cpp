// Segmentations by reference: ClosedLoopSegment keeps what it segmented in
// a bounded ring and answers a handle; ExtractFeatures and the WorldModel
// read it in memory in its process, and fetch it once from another. The
// masks reach a caller only when it asks for them.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "client/processes/local_processes.hpp"
#include "idl/corba/idl_conversions.hpp"
#include "served_skills.hpp"
#include "server/segmentation_store.hpp"
#include "smarties_look.hpp"
#include "test_support.hpp"

namespace fv {
namespace {

namespace V = ::FRIEND::Vision;
using namespace std::chrono_literals;

constexpr V::SegmentRequest kHeld{V::ROBUST, 20, false, {0, 0}, false};
constexpr V::SegmentRequest kWithMasks{V::ROBUST, 20, false, {0, 0}, true};

/// The features two ways of handing over one segmentation gave: the same.
void expectSameFeatures(const V::FeatureList& a, const V::FeatureList& b) {
  ASSERT_EQ(a.length(), b.length());
  for (CORBA::ULong k = 0; k < a.length(); ++k) {
    EXPECT_STREQ(a[k].colour.in(), b[k].colour.in()) << k;
    EXPECT_EQ(a[k].area, b[k].area) << k;
    EXPECT_EQ(a[k].extent.area, b[k].extent.area) << k;
    EXPECT_DOUBLE_EQ(a[k].dominant.centroid.x, b[k].dominant.centroid.x) << k;
    EXPECT_DOUBLE_EQ(a[k].dominant.centroid.y, b[k].dominant.centroid.y) << k;
  }
}

/// The code and reason of the FrameGone `call` raises.
template <class Call>
V::ErrorInfo goneInfo(Call&& call) {
  try {
    call();
  } catch (const V::FrameGone& e) {
    return e.info;
  }
  ADD_FAILURE() << "expected FrameGone";
  return {};
}

class HeldSegmentations : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    served = new test::ServedSkills("held-segmentations",
                                    {"--skills", "ClosedLoopSegment,ExtractFeatures,WorldModel", "--db",
                                     "{scratch}/world.db"},
                                    20s);
  }
  static void TearDownTestSuite() { delete served; }

  void SetUp() override {
    image = test::sampleImage("smarties.png");
    whole = corba::toIdl(cv::Rect({0, 0}, image.size()));
    segment = served->resolve<V::ClosedLoopSegment>("ClosedLoopSegment");
    extract = served->resolve<V::ExtractFeatures>("ExtractFeatures");
  }

  V::FeatureList* features(V::ExtractFeatures_ptr from, const V::SegmentationInput& segmented) {
    return from->extract(segmented, corba::inlineImage(image), corba::inlineImage(image), whole, {0, 0, 0, 0});
  }

  static test::ServedSkills* served;
  cv::Mat image;
  V::Rect whole;
  V::ClosedLoopSegment_var segment;
  V::ExtractFeatures_var extract;
};

test::ServedSkills* HeldSegmentations::served = nullptr;

TEST_F(HeldSegmentations, SegmentAnswersAHandleAndTheMasksOnlyWhenAsked) {
  V::HeldSegmentation_var held = segment->segment(corba::inlineImage(image), whole, kHeld);
  ASSERT_EQ(held->segmented.objects.length(), 5u);
  for (CORBA::ULong k = 0; k < 5; ++k) {
    EXPECT_EQ(held->segmented.objects[k].mask.width, 0u);
    EXPECT_EQ(held->segmented.objects[k].mask.runs.length(), 0u);
  }
  EXPECT_FALSE(CORBA::is_nil(held->ref.holder));
  EXPECT_GT(held->ref.id, 0u);
  // The holder answers the masks on request: those a caller asking for
  // them at segment gets.
  V::Segmentation_var fetched = held->ref.holder->held(held->ref, true);
  V::HeldSegmentation_var asked = segment->segment(corba::inlineImage(image), whole, kWithMasks);
  const Segmentation a = corba::toSegmentation(fetched.in()), b = corba::toSegmentation(asked->segmented);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t k = 0; k < a.objects.size(); ++k) EXPECT_EQ(cv::countNonZero(a.objects[k].mask != b.objects[k].mask), 0) << k;
  EXPECT_GT(asked->ref.id, held->ref.id);
  V::Segmentation_var bare = held->ref.holder->held(held->ref, false);
  EXPECT_EQ(bare->objects[0].mask.runs.length(), 0u);
}

TEST_F(HeldSegmentations, ExtractFeaturesReadsAHandleAsTheWholeSegmentation) {
  V::HeldSegmentation_var held = segment->segment(corba::inlineImage(image), whole, kWithMasks);
  V::FeatureList_var byHandle = features(extract, corba::heldSegmentation(held->ref));
  V::FeatureList_var byValue = features(extract, corba::inlineSegmentation(held->segmented));
  ASSERT_EQ(byHandle->length(), 5u);
  expectSameFeatures(byHandle.in(), byValue.in());
}

TEST_F(HeldSegmentations, AnInlineSegmentationWithoutItsMasksIsRefusedByExtractFeatures) {
  V::HeldSegmentation_var held = segment->segment(corba::inlineImage(image), whole, kHeld);
  try {
    V::FeatureList_var never = features(extract, corba::inlineSegmentation(held->segmented));
    FAIL() << "expected InvalidArgument";
  } catch (const V::InvalidArgument& e) {
    EXPECT_EQ(e.info.code, V::SIZE_MISMATCH);
    EXPECT_STREQ(e.info.reason.in(), "object 0's mask was not sent (0x0): send the masks, or the segmentation's handle");
  }
}

TEST_F(HeldSegmentations, AHandleThatLeftTheRingIsFrameGoneWithItsCode) {
  V::HeldSegmentation_var first = segment->segment(corba::inlineImage(image), whole, kHeld);
  for (std::size_t k = 0; k < SegmentationStore::kDefaultCapacity; ++k)
    V::HeldSegmentation_var later = segment->segment(corba::inlineImage(image), whole, kHeld);
  const std::string held = std::to_string(first->ref.id + 1) + ".." +
                           std::to_string(first->ref.id + SegmentationStore::kDefaultCapacity);
  V::ErrorInfo info = goneInfo([&] { V::FeatureList_var never = features(extract, corba::heldSegmentation(first->ref)); });
  EXPECT_EQ(info.code, V::SEGMENTATION_NOT_HELD);
  EXPECT_FALSE(info.retryable);
  EXPECT_EQ(std::string(info.reason.in()), "segmentation " + std::to_string(first->ref.id) +
                                               " is not held: it has left the ring of 16 segmentations (held: " + held + ")");
  info = goneInfo([&] { V::Segmentation_var never = first->ref.holder->held(first->ref, false); });
  EXPECT_EQ(info.code, V::SEGMENTATION_NOT_HELD);
  // A handle of another ring (a restarted ClosedLoopSegment's) is not read
  // from this one.
  V::HeldSegmentation_var now = segment->segment(corba::inlineImage(image), whole, kHeld);
  V::SegmentationRef elsewhere = now->ref;
  elsewhere.store = "another host:1:2";
  info = goneInfo([&] { V::Segmentation_var never = now->ref.holder->held(elsewhere, false); });
  EXPECT_EQ(info.code, V::SEGMENTATION_NOT_HELD);
  EXPECT_EQ(segment->state(), V::IDLE);
}

TEST_F(HeldSegmentations, TheWorldModelStoresALookByItsSegmentationsHandle) {
  V::HeldSegmentation_var held = segment->segment(corba::inlineImage(image), whole, kHeld);
  V::Look look = test::smartiesLook();
  look.segmented = corba::heldSegmentation(held->ref);
  V::WorldModel_var world = served->resolve<V::WorldModel>("WorldModel");
  V::StoredLook_var stored = world->storeLook(look);
  EXPECT_EQ(stored->objects.length(), 5u);
}

/// ClosedLoopSegment alone in one process; ExtractFeatures and the
/// WorldModel in another, on the same naming service.
class HeldSegmentationsElsewhere : public testing::Test {
 protected:
  void SetUp() override {
    segmenter = std::make_unique<test::ServedSkills>("held-elsewhere", std::vector<std::string>{"--skills", "ClosedLoopSegment"}, 20s);
    consumers = ChildProcess({FV_CLI, "serve", "--naming", segmenter->address(), "--skills", "ExtractFeatures,WorldModel",
                              "--db", (segmenter->scratch() / "world.db").string()},
                             (segmenter->scratch() / "consumers.log").string());
    ASSERT_NE(consumers.waitForLine("READY", 20s), "");
    image = test::sampleImage("smarties.png");
    whole = corba::toIdl(cv::Rect({0, 0}, image.size()));
  }

  V::FeatureList* features(V::ExtractFeatures_ptr from, const V::SegmentationInput& segmented) {
    return from->extract(segmented, corba::inlineImage(image), corba::inlineImage(image), whole, {0, 0, 0, 0});
  }

  std::unique_ptr<test::ServedSkills> segmenter;
  ChildProcess consumers;
  cv::Mat image;
  V::Rect whole;
};

TEST_F(HeldSegmentationsElsewhere, TheConsumersFetchItOnceAndKeepItForTheirProcess) {
  V::ClosedLoopSegment_var segment = segmenter->resolve<V::ClosedLoopSegment>("ClosedLoopSegment");
  V::ExtractFeatures_var extract = segmenter->resolve<V::ExtractFeatures>("ExtractFeatures");
  V::WorldModel_var world = segmenter->resolve<V::WorldModel>("WorldModel");
  V::HeldSegmentation_var held = segment->segment(corba::inlineImage(image), whole, kWithMasks);
  V::HeldSegmentation_var unread = segment->segment(corba::inlineImage(image), whole, kHeld);
  V::FeatureList_var fetched = features(extract, corba::heldSegmentation(held->ref));
  V::FeatureList_var byValue = features(extract, corba::inlineSegmentation(held->segmented));
  expectSameFeatures(fetched.in(), byValue.in());

  // Its holder gone, the consumers' process still has what it fetched.
  segmenter->server().stop();
  V::FeatureList_var again = features(extract, corba::heldSegmentation(held->ref));
  expectSameFeatures(again.in(), byValue.in());
  V::Look look = test::smartiesLook();
  look.segmented = corba::heldSegmentation(held->ref);
  V::StoredLook_var stored = world->storeLook(look);
  EXPECT_EQ(stored->objects.length(), 5u);

  // One it never fetched cannot be had now, and the reason says why.
  const V::ErrorInfo info = goneInfo([&] { V::FeatureList_var never = features(extract, corba::heldSegmentation(unread->ref)); });
  EXPECT_EQ(info.code, V::HOLDER_UNREACHABLE);
  EXPECT_NE(std::string(info.reason.in()).find("the ClosedLoopSegment holding segmentation " + std::to_string(unread->ref.id)),
            std::string::npos)
      << info.reason.in();
}

}  // namespace
}  // namespace fv
