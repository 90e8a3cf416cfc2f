// Work done ahead of need runs below the cycle that needs its answer now
// (camera/thread_priority.hpp): the thread that asks is lowered, no other,
// and the camera's look-ahead grab runs on such a thread.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <future>
#include <thread>

#include "camera/frame_store.hpp"
#include "camera/grab_ahead.hpp"
#include "camera/thread_priority.hpp"
#include "server/stereo_sources.hpp"
#include "thread_nice.hpp"

namespace fv {
namespace {

using namespace std::chrono_literals;

TEST(ThreadPriority, OnlyTheThreadThatAsksIsLowered) {
  ASSERT_EQ(test::threadsAtNice(kAheadOfNeedNice), 0);
  std::promise<void> lowered, done;
  std::thread ahead([&] {
    EXPECT_TRUE(runThisThreadAheadOfNeed());
    lowered.set_value();
    done.get_future().wait();
  });
  lowered.get_future().wait();
  EXPECT_EQ(test::threadsAtNice(kAheadOfNeedNice), 1);
  errno = 0;
  EXPECT_EQ(::getpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid))), 0);  // this one as it was
  EXPECT_EQ(errno, 0);
  done.set_value();
  ahead.join();
  EXPECT_EQ(test::threadsAtNice(kAheadOfNeedNice), 0);
}

TEST(ThreadPriority, TheCamerasLookAheadGrabRunsAheadOfNeed) {
  std::unique_ptr<StereoSource> source = makeStereoSource("synthetic:fridge").source;
  FrameStore store(4);
  {
    GrabAhead none(*source, store, 0ms);  // no look-ahead: no thread of its own
    none.acquire();
    EXPECT_EQ(test::threadsAtNice(kAheadOfNeedNice), 0);
  }
  {
    GrabAhead ahead(*source, store, 1000ms);
    const GrabAhead::Acquired answered = ahead.acquire();
    // Its next pair in the ring: the look-ahead thread has run, lowered first.
    ASSERT_TRUE(store.newestAfter(answered.handle, 10s).has_value());
    EXPECT_EQ(test::threadsAtNice(kAheadOfNeedNice), 1);
  }
  EXPECT_EQ(test::threadsAtNice(kAheadOfNeedNice), 0);  // it ends with the acquisition
}

}  // namespace
}  // namespace fv
