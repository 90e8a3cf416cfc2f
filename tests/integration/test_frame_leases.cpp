// A cycle's lease on its pair, over CORBA (issue 23): a leased pair stays
// in AcquireStereo's ring while others acquire, at most all but one pair
// are leased and past that acquire answers a typed busy, a release ends a
// lease once and only for its host, and a viewer takes the newest pair
// without taking one of its own. Against a real `serve` with a ring of 3.
#include <gtest/gtest.h>

#include <chrono>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "cli_runner.hpp"
#include "client/cycle/cycle_skills.hpp"
#include "client/processes/local_processes.hpp"
#include "client/skill_client/corba_skills.hpp"
#include "client/skill_client/skill_calls.hpp"
#include "served_skills.hpp"
#include "test_support.hpp"

namespace fv {
namespace {

namespace V = ::FRIEND::Vision;
using namespace std::chrono_literals;

constexpr CORBA::ULong kMinute = 60000;

class FrameLeases : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    served = new test::ServedSkills("frame-leases", {"--skills", "AcquireStereo", "--frames", "3"}, 30s);
  }
  static void TearDownTestSuite() { delete served; }
  void SetUp() override {
    ASSERT_TRUE(served->ready());
    camera = served->resolve<V::AcquireStereo>("AcquireStereo");
  }
  void TearDown() override {
    for (const V::FrameRef& ref : leased) camera->release(ref);  // each test starts with none held
  }
  /// A pair leased for a minute, released after the test.
  V::FrameInfo* leasedPair() {
    V::FrameInfo* info = camera->acquire(kMinute);
    leased.push_back(info->frame);
    return info;
  }
  bool held(const V::FrameRef& ref) {
    try {
      V::Image_var pixel = camera->pixels(ref, V::LEFT, {0, 0, 1, 1}, V::GRAY8);
      return true;
    } catch (const V::FrameGone&) {
      return false;
    }
  }

  static test::ServedSkills* served;
  V::AcquireStereo_var camera;
  std::vector<V::FrameRef> leased;
};
test::ServedSkills* FrameLeases::served = nullptr;

TEST_F(FrameLeases, ALeasedPairStaysWhileOthersAcquireAndAnUnleasedOneLeaves) {
  V::FrameInfo_var cycles = leasedPair();
  V::FrameInfo_var viewers = camera->acquire(0);
  for (int k = 0; k < 6; ++k) V::FrameInfo_var later = camera->acquire(0);  // twice the ring
  EXPECT_TRUE(held(cycles->frame));
  EXPECT_FALSE(held(viewers->frame));
}

TEST_F(FrameLeases, PastAllButOnePairAcquireAnswersATypedBusyAndAnUnleasedAcquireStillAnswers) {
  V::FrameInfo_var first = leasedPair();
  V::FrameInfo_var second = leasedPair();
  try {
    V::FrameInfo_var third = camera->acquire(kMinute);
    leased.push_back(third->frame);
    FAIL() << "a third lease of a ring of 3";
  } catch (const V::SkillBusy& e) {
    EXPECT_EQ(e.info.code, V::PAIRS_LEASED);
    EXPECT_TRUE(e.info.retryable);
    EXPECT_STREQ(e.info.limit.in(), "2 leased pairs");
    const std::string reason = e.info.reason.in();
    EXPECT_TRUE(std::regex_match(reason, std::regex("busy: 2 pairs held by 2 cycles of 1 client; the first lease ends "
                                                    "within (59|60)\\.[0-9] s \\(a ring of 3 pairs leases at most 2: "
                                                    "serve --frames\\)")))
        << reason;
  }
  V::FrameInfo_var looked = camera->acquire(0);
  EXPECT_TRUE(held(first->frame));
  EXPECT_TRUE(held(second->frame));
  EXPECT_TRUE(camera->release(first->frame));
  V::FrameInfo_var third = leasedPair();  // the released one's place
  EXPECT_TRUE(held(third->frame));
}

TEST_F(FrameLeases, AReleaseEndsALeaseOnceAndAnotherRingsHandleNone) {
  V::FrameInfo_var pair = leasedPair();
  EXPECT_TRUE(camera->release(pair->frame));
  EXPECT_FALSE(camera->release(pair->frame)) << "released already";
  V::FrameRef foreign = pair->frame;
  foreign.store = "another ring";
  EXPECT_FALSE(camera->release(foreign));
  for (int k = 0; k < 3; ++k) V::FrameInfo_var later = camera->acquire(0);
  EXPECT_FALSE(held(pair->frame)) << "released, it leaves as any other";
}

TEST_F(FrameLeases, ALeaseLongerThanAMinuteIsRefusedNamingTheLimit) {
  try {
    V::FrameInfo_var never = camera->acquire(kMinute + 1);
    FAIL() << "a lease of 60001 ms";
  } catch (const V::InvalidArgument& e) {
    EXPECT_EQ(e.info.code, V::TOO_LARGE);
    EXPECT_STREQ(e.info.field.in(), "leaseMs");
    EXPECT_STREQ(e.info.reason.in(), "a pair is leased for at most 60000 ms, asked 60001 ms");
  }
}

TEST_F(FrameLeases, LatestAnswersTheNewestPairWithoutTakingOne) {
  V::FrameInfo_var newest = camera->acquire(0);
  V::FrameInfo_var shown = camera->latest();
  EXPECT_EQ(shown->frame.id, newest->frame.id);
  EXPECT_EQ(shown->frameNumber, newest->frameNumber);
  V::FrameInfo_var again = camera->latest();
  EXPECT_EQ(again->frame.id, newest->frame.id) << "latest took a pair";
}

TEST_F(FrameLeases, LatestOfARingThatHoldsNoPairYetIsNotFoundSayingSo) {
  // A camera of its own without look-ahead, just started: its ring is empty
  // until someone acquires. Reached by its naming service's URL from this
  // process's one ORB.
  test::ScratchDir dir("frame-leases-empty");
  NamingService names(dir.path() / "names");
  ChildProcess camera2({FV_CLI, "serve", "--skills", "AcquireStereo", "--grab-ahead", "0", "--naming", names.address()},
                       (dir.path() / "serve.log").string());
  ASSERT_FALSE(camera2.waitForLine("READY", 60s).empty()) << test::fileText((dir.path() / "serve.log").string());
  CORBA::Object_var object = served->orb()->string_to_object((names.address() + "#FRIEND/Vision/AcquireStereo").c_str());
  V::AcquireStereo_var empty = V::AcquireStereo::_narrow(object);
  try {
    V::FrameInfo_var never = empty->latest();
    ADD_FAILURE() << "expected NotFound";
  } catch (const V::NotFound& e) {
    EXPECT_EQ(e.info.code, V::NOT_IN_SCENE);
    EXPECT_EQ(std::string(e.info.reason.in()), "AcquireStereo holds no pair yet: acquire one first");
  }
  V::FrameInfo_var first = empty->acquire(0);
  V::FrameInfo_var shown = empty->latest();
  EXPECT_EQ(shown->frame.id, first->frame.id);
}

// The client library: a cycle's lease through CorbaSkills, released after
// its last read; a leased acquire past the limit waits within its timeout
// for a lease to end, and answers PairsLeased when none does.
TEST_F(FrameLeases, TheClientsAcquireWaitsForALeaseToEndWithinItsTimeout) {
  V::FrameInfo_var first = leasedPair();
  V::FrameInfo_var second = leasedPair();
  SkillDirectory skills(served->orb(), "FRIEND");
  CorbaSkills calls(skills);
  EXPECT_THROW(calls.acquire({300, 1, {}}, kCycleLease), PairsLeased);
  std::thread releaser([&] {
    std::this_thread::sleep_for(50ms);  // the acquire below is asking by then, or soon after: either way answered
    camera->release(second->frame);
  });
  const CyclePair pair = calls.acquire({30000, 1, {}}, kCycleLease);
  releaser.join();
  EXPECT_TRUE(held(CorbaSkills::pixelsOf(pair).heldInfo()->frame));
  calls.release(pair, {10000, 1, {}});
  EXPECT_FALSE(camera->release(CorbaSkills::pixelsOf(pair).heldInfo()->frame)) << "the client released it";
}

}  // namespace
}  // namespace fv
