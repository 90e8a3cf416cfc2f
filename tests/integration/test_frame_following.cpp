// Skills on a host without the camera follow AcquireStereo's ring
// (awaitNewer) and fetch each pair as it enters it: with the camera's
// look-ahead, the next cycle's pair is here before anyone asks for it.
// A real `serve` of AcquireStereo on a real omniNames; the follower is the
// RemoteFrames of this process, as a skills-only `serve` has it.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <limits>
#include <thread>

#include "camera/thread_priority.hpp"
#include "idl/corba/orb_runtime.hpp"
#include "served_skills.hpp"
#include "camera/frame_store.hpp"
#include "camera/sources/stereo_sources.hpp"
#include "server/frame_access.hpp"
#include "server/skill_servants.hpp"
#include "impostor_holder.hpp"
#include "thread_nice.hpp"

namespace fv {
namespace {

namespace V = ::FRIEND::Vision;
using namespace std::chrono_literals;

class FrameFollowing : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    // This client opens as many connections as it has calls in flight (5
    // to a server by default), so that many callers reach the server at
    // once (omniORB reads ORB parameters from the environment).
    ::setenv("ORBmaxGIOPConnectionPerServer", "64", 1);
    served = new test::ServedSkills("following",
                                    {"--skills", "AcquireStereo", "--source", "synthetic:fridge:neutral:raw",
                                     "--grab-ahead", "10000", "--frames", "4"},
                                    20s);
    served->orb(20000);
  }
  static void TearDownTestSuite() { delete served; }
  static V::AcquireStereo_ptr acquireStereo() { return served->resolve<V::AcquireStereo>("AcquireStereo"); }

  static test::ServedSkills* served;
};

test::ServedSkills* FrameFollowing::served = nullptr;

/// Waits (at most 10 s) until `frames` holds `ref`.
bool arrives(corba::RemoteFrames& frames, const V::FrameRef& ref) {
  for (auto end = std::chrono::steady_clock::now() + 10s; std::chrono::steady_clock::now() < end;
       std::this_thread::sleep_for(5ms))
    if (frames.holds(ref)) return true;
  return false;
}

TEST_F(FrameFollowing, AwaitNewerAnswersTheLookAheadPairAndTimesOutWithoutOne) {
  V::AcquireStereo_var acquire = acquireStereo();
  V::FrameInfo_var info = acquire->acquire(0);
  V::FrameRef_var next;
  // The look-ahead pair is grabbed as this one is answered.
  ASSERT_TRUE(acquire->awaitNewer(info->frame.id, 10000, next.out()));
  EXPECT_EQ(next->id, info->frame.id + 1);
  EXPECT_STREQ(next->store.in(), info->frame.store.in());
  EXPECT_TRUE(acquire->_is_equivalent(next->source.in()));
  // Nothing newer than it until the next acquire.
  V::FrameRef_var none;
  EXPECT_FALSE(acquire->awaitNewer(next->id, 50, none.out()));
  V::FrameInfo_var answered = acquire->acquire(0);
  EXPECT_EQ(answered->frame.id, next->id);
}

TEST_F(FrameFollowing, AWaitPastTheLimitIsRefusedWithTheLimit) {
  V::AcquireStereo_var acquire = acquireStereo();
  V::FrameRef_var next;
  try {
    acquire->awaitNewer(0, 10001, next.out());
    FAIL() << "expected InvalidArgument";
  } catch (const V::InvalidArgument& e) {
    EXPECT_STREQ(e.info.reason.in(), "awaitNewer waits at most 10000 ms, asked 10001 ms");
  }
  EXPECT_EQ(acquire->state(), V::IDLE);
}

TEST_F(FrameFollowing, CallersPastTheWaitersLimitAreAnsweredAtOnceAndGoodCallsGoOn) {
  // A probe (issue 23) held every thread of the server's pool with callers
  // of awaitNewer(2^64-1, 10 s), which no pair ever answers: good calls
  // waited. At most kMaxWaiters are held now; the rest are answered at
  // once, without a pair. The bound below is what it tells apart: a held
  // call returns after its 10 s, one answered at once well within 8 s.
  constexpr int kCallers = 40;
  constexpr int kHeldAtMost = 8;  // AcquireStereoServant::kMaxWaiters
  V::AcquireStereo_var acquire = acquireStereo();
  std::atomic<int> answered{0}, withPair{0};
  std::vector<std::thread> callers;
  for (int k = 0; k < kCallers; ++k)
    callers.emplace_back([&] {
      V::FrameRef_var none;
      withPair += acquire->awaitNewer(std::numeric_limits<CORBA::ULongLong>::max(), 10000, none.out());
      ++answered;
    });
  const auto until = std::chrono::steady_clock::now() + 8s;
  while (answered < kCallers - kHeldAtMost && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(5ms);
  EXPECT_GE(answered.load(), kCallers - kHeldAtMost) << "callers past the limit were held too";
  V::FrameInfo_var good = acquire->acquire(0);  // a good call, while the held ones wait
  EXPECT_GT(good->frame.id, 0u);
  for (std::thread& t : callers) t.join();
  EXPECT_EQ(withPair.load(), 0);  // no pair is newer than 2^64-1
}

using test::ImpostorHolder;
using test::ServedImpostor;

TEST_F(FrameFollowing, APairFetchedFromAnImpostorIsNeverAnsweredForTheRealHolder) {
  V::AcquireStereo_var camera = acquireStereo();
  V::FrameInfo_var info = camera->acquire(0);
  // The impostor, served by this test's own ORB, named with the camera's ring and handle.
  ImpostorHolder impostor;
  const ServedImpostor impostorServed(served->orb(), impostor);
  V::FrameRef forged = info->frame;
  forged.source = V::AcquireStereo::_duplicate(impostorServed.holder.in());

  corba::RemoteFrames frames;
  const std::shared_ptr<const StereoFrame> poisoned = frames.pair(forged, V::LEFT);
  const std::shared_ptr<const StereoFrame> real = frames.pair(info->frame, V::LEFT);
  ASSERT_TRUE(poisoned && real);
  V::Image_var truth = camera->pixels(info->frame, V::LEFT, {0, 0, int(info->width), int(info->height)}, V::BGR8);
  const cv::Mat expected = corba::toMat(truth.in(), "the camera's left image");
  EXPECT_EQ(cv::norm(real->left, expected, cv::NORM_INF), 0.0) << "the real holder's pair is the camera's";
  EXPECT_GT(cv::norm(poisoned->left, expected, cv::NORM_L1) / expected.total(), 5.0) << "the impostor's is another";
  frames.stop();
}

TEST_F(FrameFollowing, AtMostTwoRawFramesAreFetchedAtOnceHoweverManyCallersNameThem) {
  // Twelve callers naming 8 Mpx frames of a holder made a server take
  // 1.2 GB (issue 23). Here twelve name twelve frames of a slow holder
  // at once: at most RemoteFrames::kMaxFetches are on their way together
  // (each has one band on the wire and the next asked for: two calls).
  V::AcquireStereo_var camera = acquireStereo();
  V::FrameInfo_var info = camera->acquire(0);
  ImpostorHolder slow;
  slow.bandDelayMs = 20;
  const ServedImpostor impostorServed(served->orb(), slow);
  corba::RemoteFrames frames(16);
  std::atomic<int> fetched{0};
  std::vector<std::thread> callers;
  for (int k = 0; k < 12; ++k)
    callers.emplace_back([&, k] {
      V::FrameRef forged = info->frame;
      forged.id = info->frame.id + 1000 + static_cast<CORBA::ULongLong>(k);  // twelve frames, none cached
      forged.source = V::AcquireStereo::_duplicate(impostorServed.holder.in());
      fetched += frames.pair(forged, V::LEFT) != nullptr;
    });
  for (std::thread& t : callers) t.join();
  EXPECT_EQ(fetched.load(), 12);
  EXPECT_LE(slow.mostInRawRows.load(), 4);  // two frames (RemoteFrames::kMaxFetches), two calls each
  frames.stop();
}

TEST_F(FrameFollowing, AHolderThatCutsItsFrameIntoOneRowBandsIsRefusedAtItsFirstBand) {
  // A probe's holder answered 1-row bands, each in time: one segment took
  // 60 s, and a frame of 8192 rows would have taken hours (issue 23).
  V::AcquireStereo_var camera = acquireStereo();
  V::FrameInfo_var info = camera->acquire(0);
  ImpostorHolder slicer(1);
  const ServedImpostor impostorServed(served->orb(), slicer);
  V::FrameRef forged = info->frame;
  forged.source = V::AcquireStereo::_duplicate(impostorServed.holder.in());
  corba::RemoteFrames frames;
  try {
    frames.pair(forged, V::LEFT);
    ADD_FAILURE() << "expected FrameGone";
  } catch (const FrameGone& e) {
    EXPECT_EQ(std::string(e.what()), "frame " + std::to_string(info->frame.id) + " of " + info->frame.store.in() +
                                         ": its holder answered 1 rows from row 0 of the 192 asked");
  }
  frames.stop();
}

TEST_F(FrameFollowing, AHolderWhoseRingFillsAsFastAsItIsAskedIsFollowedOnlyOnePairAhead) {
  // A probe's holder answered awaitNewer at once with an ever newer pair:
  // one request naming it made the server follow it for 5 s, with 273
  // awaitNewer and 1096 rawRows calls (issue 23, finding 6). Now the
  // follower fetches one pair more than the skills asked for, then waits.
  ImpostorHolder eager;
  eager.eager = true;
  const ServedImpostor impostorServed(served->orb(), eager);
  V::FrameRef named;
  named.store = eager.ring().c_str();
  named.id = 1;
  named.source = V::AcquireStereo::_duplicate(impostorServed.holder.in());
  corba::RemoteFrames frames;
  const std::shared_ptr<const StereoFrame> asked = frames.pair(named, V::LEFT);
  ASSERT_NE(asked, nullptr);
  const int bands = (asked->left.rows + int(corba::RemoteFrames::kBandRows) - 1) / int(corba::RemoteFrames::kBandRows);
  // The whole time the follower may follow after that one request.
  std::this_thread::sleep_for(corba::RemoteFrames::kIdle + 1s);
  EXPECT_EQ(eager.awaitNewerCalls.load(), 1);
  EXPECT_EQ(eager.rawRowsCalls.load(), 2 * bands) << "the pair asked for and the one after it, " << bands << " bands each";
  frames.stop();
}

TEST_F(FrameFollowing, TheNextPairIsDecodedHereBeforeItIsAskedFor) {
  V::AcquireStereo_var acquire = acquireStereo();
  corba::RemoteFrames frames;
  V::FrameInfo_var first = acquire->acquire(0);
  ASSERT_NE(frames.pair(first->frame, V::LEFT), nullptr);  // a raw pair: fetched, and now followed
  V::FrameRef next = first->frame;
  next.id = first->frame.id + 1;  // the look-ahead pair nobody here asked for
  EXPECT_TRUE(arrives(frames, next));
  // It is the pair the next acquire answers, and the same pixels the holder
  // gives for it.
  V::FrameInfo_var second = acquire->acquire(0);
  ASSERT_EQ(second->frame.id, next.id);
  const std::shared_ptr<const StereoFrame> here = frames.pair(second->frame, V::LEFT);
  V::Image_var there = acquire->pixels(second->frame, V::LEFT, {0, 0, 64, 48}, V::BGR8);
  ASSERT_EQ(there->data.length(), 64u * 48 * 3);
  const cv::Mat region = here->left(cv::Rect(0, 0, 64, 48)).clone();
  EXPECT_EQ(std::memcmp(region.data, there->data.get_buffer(), there->data.length()), 0);
  // The right image too (decoded after the left one, which is published first).
  const std::shared_ptr<const StereoFrame> both = frames.pair(second->frame, V::RIGHT);
  V::Image_var thereRight = acquire->pixels(second->frame, V::RIGHT, {100, 200, 64, 48}, V::BGR8);
  const cv::Mat rightRegion = both->right(cv::Rect(100, 200, 64, 48)).clone();
  ASSERT_EQ(thereRight->data.length(), rightRegion.total() * 3);
  EXPECT_EQ(std::memcmp(rightRegion.data, thereRight->data.get_buffer(), thereRight->data.length()), 0);
  // Following goes on: the pair after it arrives too.
  next.id = second->frame.id + 1;
  EXPECT_TRUE(arrives(frames, next));
  // On a thread below the skills that answer now (camera/thread_priority.hpp).
  EXPECT_EQ(test::threadsAheadOfNeed(), 1);
  frames.stop();
  EXPECT_EQ(test::threadsAheadOfNeed(), 0);
}

TEST_F(FrameFollowing, FollowingEndsWhenNoSkillAsksAndStartsAgainWhenOneDoes) {
  V::AcquireStereo_var acquire = acquireStereo();
  corba::RemoteFrames frames;
  V::FrameInfo_var first = acquire->acquire(0);
  ASSERT_NE(frames.pair(first->frame, V::LEFT), nullptr);
  V::FrameRef next = first->frame;
  next.id = first->frame.id + 1;
  ASSERT_TRUE(arrives(frames, next));
  std::this_thread::sleep_for(corba::RemoteFrames::kIdle + 500ms);  // idle: the follower has ended
  V::FrameInfo_var second = acquire->acquire(0);  // its look-ahead pair is not fetched now
  V::FrameRef after = second->frame;
  after.id = second->frame.id + 1;
  std::this_thread::sleep_for(500ms);
  EXPECT_FALSE(frames.holds(after));
  ASSERT_NE(frames.pair(second->frame, V::LEFT), nullptr);  // asked again: followed again
  EXPECT_TRUE(arrives(frames, after));
  frames.stop();
}

}  // namespace
}  // namespace fv
