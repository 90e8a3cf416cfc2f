// Every exception of the IDL carries an ErrorInfo (docs/idl.md, Errors): the
// exact code, field and limit a servant raises for each kind of failure,
// whether a retry can help, texts capped so that a long value is never
// echoed whole, and the client's C++ type chosen by the code.
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "base/errors.hpp"
#include "client/skill_client/skill_directory.hpp"
#include "idl/corba/idl_conversions.hpp"
#include "expect_throw_with.hpp"
#include "idl/corba/wire_error.hpp"
#include "served_skills.hpp"
#include "test_support.hpp"

namespace fv {
namespace {

namespace V = ::FRIEND::Vision;
using namespace std::chrono_literals;

class ErrorCodes : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string d = test::sampleDir();
    served = new test::ServedSkills(
        "error-codes",
        {"--skills", "ClosedLoopSegment,AcquireStereo,WorldModel", "--db", "{scratch}/world.db", "--source",
         "files:" + d + "/left0[1-3].jpg," + d + "/right0[1-3].jpg", "--frames", "2"},
        30s);
  }
  static void TearDownTestSuite() { delete served; }
  void SetUp() override { ASSERT_TRUE(served->ready()); }

  /// The ErrorInfo of the IDL exception E that `call` raises.
  template <class E, class Call>
  static V::ErrorInfo infoOf(Call&& call) {
    try {
      call();
    } catch (const E& e) {
      return e.info;
    } catch (const CORBA::Exception& e) {
      ADD_FAILURE() << "raised " << e._name();
      return {};
    }
    ADD_FAILURE() << "raised nothing";
    return {};
  }

  static test::ServedSkills* served;
};
test::ServedSkills* ErrorCodes::served = nullptr;

V::SegmentRequest robust() { return {V::ROBUST, 20, false, {0, 0}, false}; }

TEST_F(ErrorCodes, BadInputSaysItsCodeFieldAndLimitAndThatNoRetryHelps) {
  V::ClosedLoopSegment_var segment = served->resolve<V::ClosedLoopSegment>("ClosedLoopSegment");
  V::Image image = corba::toIdl(cv::Mat(10, 10, CV_8UC3, cv::Scalar(0, 0, 255)));
  image.data.length(299);
  V::ErrorInfo info = infoOf<V::InvalidArgument>([&] { segment->segment(corba::inlineImage(image), {0, 0, 10, 10}, robust()); });
  EXPECT_EQ(info.code, V::SIZE_MISMATCH);
  EXPECT_STREQ(info.field.in(), "ROI crop");
  EXPECT_STREQ(info.limit.in(), "");
  EXPECT_FALSE(info.retryable);
  EXPECT_STREQ(info.reason.in(), "ROI crop says 10x10 BGR8, that is 300 bytes, but carries 299");

  V::Image huge;
  huge.width = 100000;
  huge.height = 100000;
  huge.format = V::BGR8;
  info = infoOf<V::InvalidArgument>([&] { segment->segment(corba::inlineImage(huge), {0, 0, 3, 3}, robust()); });
  EXPECT_EQ(info.code, V::TOO_LARGE);
  EXPECT_STREQ(info.field.in(), "ROI crop");
  EXPECT_STREQ(info.limit.in(), "8192 a side, 8388608 pixels");

  image.data.length(300);
  info = infoOf<V::InvalidArgument>([&] { segment->segment(corba::inlineImage(image), {0, 0, 12, 10}, robust()); });
  EXPECT_EQ(info.code, V::SIZE_MISMATCH);
  EXPECT_STREQ(info.reason.in(), "ROI crop is 10x10 but the ROI says 12x10");
  // A check of the algorithms' own (the interval width) is BAD_VALUE.
  info = infoOf<V::InvalidArgument>(
      [&] { segment->segment(corba::inlineImage(image), {0, 0, 10, 10}, {V::ROBUST, 0, false, {0, 0}, false}); });
  EXPECT_EQ(info.code, V::BAD_VALUE);
  EXPECT_STREQ(info.reason.in(), "interval width must be in [1,60], got 0");
}

TEST_F(ErrorCodes, HeldPairsAnswerFrameNotHeldNoRawFrameAndTheWaitLimit) {
  V::AcquireStereo_var acquire = served->resolve<V::AcquireStereo>("AcquireStereo");
  V::FrameInfo_var first = acquire->acquire(0);
  for (int k = 0; k < 2; ++k) V::FrameInfo_var later = acquire->acquire(0);  // the ring holds 2
  V::ErrorInfo info = infoOf<V::FrameGone>([&] { acquire->pixels(first->frame, V::LEFT, {0, 0, 8, 8}, V::BGR8); });
  EXPECT_EQ(info.code, V::FRAME_NOT_HELD);
  EXPECT_STREQ(info.field.in(), "frame");
  EXPECT_FALSE(info.retryable);

  V::FrameInfo_var last = acquire->acquire(0);
  info = infoOf<V::NotFound>([&] { V::RawStereoFrame_var never = acquire->rawPair(last->frame); });
  EXPECT_EQ(info.code, V::NO_RAW_FRAME);

  info = infoOf<V::InvalidArgument>([&] {
    V::FrameRef_var ref;
    acquire->awaitNewer(0, 10001, ref.out());
  });
  EXPECT_EQ(info.code, V::TOO_LARGE);
  EXPECT_STREQ(info.field.in(), "waitMs");
  EXPECT_STREQ(info.limit.in(), "10000 ms");
  EXPECT_STREQ(info.reason.in(), "awaitNewer waits at most 10000 ms, asked 10001 ms");

  info = infoOf<V::InvalidArgument>([&] { acquire->pixels(last->frame, V::LEFT, {600, 0, 64, 32}, V::BGR8); });
  EXPECT_EQ(info.code, V::OUTSIDE_IMAGE);
  EXPECT_STREQ(info.field.in(), "region");
}

TEST_F(ErrorCodes, ALongValueIsNeverEchoedWhole) {
  V::AcquireStereo_var acquire = served->resolve<V::AcquireStereo>("AcquireStereo");
  V::FrameInfo_var frame = acquire->acquire(0);
  V::FrameRef foreign = frame->frame;
  const std::string store(100000, 's');
  foreign.store = store.c_str();
  const V::ErrorInfo gone = infoOf<V::FrameGone>([&] { acquire->pixels(foreign, V::LEFT, {0, 0, 8, 8}, V::BGR8); });
  EXPECT_EQ(gone.code, V::FRAME_NOT_HELD);
  EXPECT_LE(std::string(gone.reason.in()).size(), corba::kMaxReasonBytes);
  EXPECT_EQ(std::string(gone.reason.in()).find(store), std::string::npos);

  V::WorldModel_var world = served->resolve<V::WorldModel>("WorldModel");
  const std::string name(1000000, 'b');
  const V::ErrorInfo tooLong =
      infoOf<V::InvalidArgument>([&] { V::StoredObjects_var never = world->latestOfClass(name.c_str(), 1); });
  EXPECT_EQ(tooLong.code, V::TOO_LARGE);
  EXPECT_STREQ(tooLong.field.in(), "an object class");
  EXPECT_STREQ(tooLong.limit.in(), "256 bytes");
  EXPECT_STREQ(tooLong.reason.in(), "an object class of 1000000 bytes: at most 256");

  const V::ErrorInfo limit =
      infoOf<V::InvalidArgument>([&] { V::StoredObjects_var never = world->latestOfClass("bottle", 0); });
  EXPECT_EQ(limit.code, V::BAD_VALUE);
  EXPECT_STREQ(limit.field.in(), "limit");
  EXPECT_STREQ(limit.limit.in(), "1..1000");
}

TEST_F(ErrorCodes, TheClientsTypeFollowsTheExceptionsType) {
  SkillDirectory skills(served->orb(), "FRIEND");
  V::FrameInfo_var first =
      skills.call<V::AcquireStereo>("AcquireStereo", 10000, 1, [](V::AcquireStereo_ptr s) { return s->acquire(0); });
  for (int k = 0; k < 2; ++k)
    V::FrameInfo_var later =
        skills.call<V::AcquireStereo>("AcquireStereo", 10000, 1, [](V::AcquireStereo_ptr s) { return s->acquire(0); });
  EXPECT_THROW(skills.call<V::AcquireStereo>("AcquireStereo", 10000, 1,
                                             [&](V::AcquireStereo_ptr s) {
                                               return s->pixels(first->frame, V::LEFT, {0, 0, 8, 8}, V::BGR8);
                                             }),
               FrameLost);
  V::FrameInfo_var last =
      skills.call<V::AcquireStereo>("AcquireStereo", 10000, 1, [](V::AcquireStereo_ptr s) { return s->acquire(0); });
  EXPECT_THROW(skills.call<V::AcquireStereo>("AcquireStereo", 10000, 1,
                                             [&](V::AcquireStereo_ptr s) { return s->rawPair(last->frame); }),
               NotFound);
  EXPECT_THROW_WITH(skills.call<V::WorldModel>("WorldModel", 10000, 1,
                                               [](V::WorldModel_ptr w) { return w->latestOfClass("bottle", 0); }),
                    InvalidInput, "limit must be in [1,1000], got 0");
}

TEST(ErrorInfo, OnlyTheCodesWhereTheSameCallLaterCanSucceedAreRetryable) {
  for (V::ErrorCode code : {V::CAMERA_FAILED, V::SKILL_BUSY, V::PAIRS_LEASED, V::STORE_FAILED}) EXPECT_TRUE(corba::retryable(code));
  for (V::ErrorCode code : {V::BAD_VALUE, V::TOO_LARGE, V::SIZE_MISMATCH, V::OUTSIDE_IMAGE, V::INCONSISTENT,
                            V::NOT_IN_SCENE, V::NO_RAW_FRAME, V::FRAME_NOT_HELD, V::HOLDER_UNREACHABLE,
                            V::ROLE_MISSING})
    EXPECT_FALSE(corba::retryable(code));
  const V::ErrorInfo info = corba::errorInfo(V::BAD_VALUE, std::string(5000, 'r'), std::string(500, 'f'));
  EXPECT_EQ(std::string(info.reason.in()).size(), corba::kMaxReasonBytes);
  EXPECT_EQ(std::string(info.reason.in()).substr(corba::kMaxReasonBytes - 3), "...");
  EXPECT_EQ(std::string(info.field.in()).size(), corba::kMaxFieldBytes);
}

TEST(ErrorInfo, AReasonIsCutBetweenCharactersNeverInsideOne) {
  // "é" is two bytes (0xC3 0xA9): the cap falls inside one of them.
  std::string accents;
  for (int k = 0; k < 1000; ++k) accents += "\xC3\xA9";
  const std::string cut = corba::errorInfo(V::BAD_VALUE, accents).reason.in();
  ASSERT_EQ(cut.substr(cut.size() - 3), "...");
  const std::string kept = cut.substr(0, cut.size() - 3);
  EXPECT_EQ(kept.size() % 2, 0u) << "a character was cut in two";
  EXPECT_EQ(kept.size(), corba::kMaxReasonBytes - 4);
}

TEST(ErrorInfo, RawFrameChoicesAndRejectedMinimaAreEnumsOnTheWire) {
  EXPECT_EQ(corba::toIdl(BayerTile::BGGR), V::BGGR);
  EXPECT_EQ(corba::toTile(V::MONO), BayerTile::Mono);
  EXPECT_EQ(corba::toMethod(V::HQLINEAR), BayerMethod::HqLinear);
  EXPECT_THROW_WITH(corba::toMethod(static_cast<V::DemosaicMethod>(8)), InvalidInput, "unknown demosaicing method 8");
  EXPECT_EQ(corba::toIdl(FindPath::Confirm), V::CONFIRM);
  EXPECT_THROW_WITH(corba::toFindPath(V::CLICK), InvalidInput, "a container's ROI is not found by method 4");
  Segmentation seg;
  seg.roi = {0, 0, 4, 4};
  seg.rejected.push_back({30, {20, 40}, "noise: 3 surrounded pixels, need 30", Rejection::Noise});
  seg.rejected.push_back({170, {160, 0}, "background: spans the whole ROI", Rejection::Background});
  const V::Segmentation wire = corba::toIdl(seg);
  ASSERT_EQ(wire.rejected.length(), 2u);
  EXPECT_EQ(wire.rejected[0].lo, 20);
  EXPECT_EQ(wire.rejected[0].hi, 40);
  EXPECT_EQ(wire.rejected[0].reason, V::NOISE);
  EXPECT_STREQ(wire.rejected[0].detail.in(), "noise: 3 surrounded pixels, need 30");
  EXPECT_EQ(wire.rejected[1].reason, V::BACKGROUND);
}

}  // namespace
}  // namespace fv
