// Work done ahead of need runs below the cycle that needs its answer now
// (camera/thread_priority.hpp): the thread that asks is lowered, no other,
// and the camera's look-ahead grab runs on such a thread.
#include <gtest/gtest.h>

#include <future>
#include <thread>

#include "camera/frame_store.hpp"
#include "camera/grab_ahead.hpp"
#include "camera/sources/stereo_sources.hpp"
#include "camera/thread_priority.hpp"
#include "thread_nice.hpp"

namespace fv {
namespace {

using namespace std::chrono_literals;

TEST(ThreadPriority, ItIsRelativeToTheThreadThatStartsIt) {
  EXPECT_EQ(aheadOfNeedNice(0), 10);
  EXPECT_EQ(aheadOfNeedNice(5), 15);  // a serve started at nice 5
  EXPECT_EQ(aheadOfNeedNice(15), 19);  // no lower than the lowest
}

TEST(ThreadPriority, OnlyTheThreadThatAsksIsLowered) {
  const int before = test::niceOfThisThread();
  if (aheadOfNeedNice(before) == before) GTEST_SKIP() << "this test runs at the lowest priority already";
  ASSERT_EQ(test::threadsAheadOfNeed(), 0);
  std::promise<void> lowered, done;
  std::thread ahead([&] {
    EXPECT_TRUE(runThisThreadAheadOfNeed());
    lowered.set_value();
    done.get_future().wait();
  });
  lowered.get_future().wait();
  EXPECT_EQ(test::threadsAheadOfNeed(), 1);
  EXPECT_EQ(test::niceOfThisThread(), before);  // this one as it was
  done.set_value();
  ahead.join();
  EXPECT_EQ(test::threadsAheadOfNeed(), 0);
}

TEST(ThreadPriority, TheCamerasLookAheadGrabRunsAheadOfNeed) {
  if (aheadOfNeedNice(test::niceOfThisThread()) == test::niceOfThisThread()) GTEST_SKIP() << "at the lowest priority already";
  std::unique_ptr<StereoSource> source = makeStereoSource("synthetic:fridge").source;
  FrameStore store(4);
  {
    GrabAhead none(*source, store, 0ms);  // no look-ahead: no thread of its own
    none.acquire();
    EXPECT_EQ(test::threadsAheadOfNeed(), 0);
  }
  {
    GrabAhead ahead(*source, store, 1000ms);
    const GrabAhead::Acquired answered = ahead.acquire();
    // Its next pair in the ring: the look-ahead thread has run, lowered first.
    ASSERT_TRUE(store.newestAfter(answered.handle, 10s).has_value());
    EXPECT_EQ(test::threadsAheadOfNeed(), 1);
  }
  EXPECT_EQ(test::threadsAheadOfNeed(), 0);  // it ends with the acquisition
}

}  // namespace
}  // namespace fv
