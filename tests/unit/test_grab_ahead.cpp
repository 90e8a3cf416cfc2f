// AcquireStereo's acquisition (camera/grab_ahead.hpp) on real sources: the
// next pair is in the ring before it is asked for, a stale one is never
// answered, and a source's error comes from a grab made when asked.
#include <gtest/gtest.h>

#include "expect_throw_with.hpp"

#include <thread>

#include "base/errors.hpp"
#include "camera/file_source.hpp"
#include "camera/frame_store.hpp"
#include "camera/grab_ahead.hpp"
#include "camera/simulator/synthetic_source.hpp"
#include "camera/sources/stereo_sources.hpp"
#include "test_support.hpp"

namespace fv {
namespace {

using namespace std::chrono_literals;

std::unique_ptr<StereoSource> fridge() { return makeStereoSource("synthetic:fridge").source; }

/// Two real pairs of opencv-doc's chessboard, then NotFound.
std::unique_ptr<StereoSource> twoPairs() {
  const std::string d = test::sampleDir();
  return FileStereoSource::fromGlobs(d + "/left0[1-2].jpg", d + "/right0[1-2].jpg");
}

/// A source, its ring and the acquisition between them.
struct Grabbing {
  Grabbing(std::unique_ptr<StereoSource> from, std::chrono::milliseconds maxAge)
      : source(std::move(from)), grabber(*source, store, maxAge) {}
  std::unique_ptr<StereoSource> source;
  FrameStore store{4};
  GrabAhead grabber;
};

/// The pair answered is the ring's `handle` and the source's `sequence`.
void expectPair(const GrabAhead::Acquired& answered, std::uint64_t handle, std::uint64_t sequence) {
  EXPECT_EQ(answered.handle, handle);
  EXPECT_EQ(answered.frame->sequence, sequence);
}

TEST(FrameStoreFollowing, NewestAfterAnswersTheNewestAndTimesOutWhenNoneCame) {
  FrameStore store(4);
  EXPECT_EQ(store.newestAfter(0, 1ms), std::nullopt);
  for (int k = 0; k < 3; ++k) store.put(StereoFrame{});
  EXPECT_EQ(store.newestAfter(0, 1ms), std::optional<std::uint64_t>(3));
  EXPECT_EQ(store.newestAfter(1, 1ms), std::optional<std::uint64_t>(3));
  EXPECT_EQ(store.newestAfter(3, 20ms), std::nullopt);
  std::thread later([&] {
    std::this_thread::sleep_for(20ms);
    store.put(StereoFrame{});
  });
  EXPECT_EQ(store.newestAfter(3, 10s), std::optional<std::uint64_t>(4));  // woken by the put
  later.join();
}

TEST(FrameStore, ARingOfOnePairIsRefusedForNoCycleCouldLeaseAPairOfIt) {
  EXPECT_THROW_WITH(FrameStore(1), InvalidInput,
                    "a ring of pairs holds 2 to 64 (one for the pair a cycle leases, one that turns over), got 1");
  EXPECT_EQ(FrameStore(2).maxLeases(), 1u);
}

TEST(GrabAhead, WithoutLookAheadEachPairIsGrabbedWhenAskedFor) {
  Grabbing g(fridge(), 0ms);
  const GrabAhead::Acquired first = g.grabber.acquire();
  expectPair(first, 1, 0);
  EXPECT_EQ(g.store.newestAfter(1, 50ms), std::nullopt);  // nothing grabbed ahead
  const GrabAhead::Acquired second = g.grabber.acquire();
  expectPair(second, 2, 1);
}

TEST(GrabAhead, TheNextPairIsInTheRingBeforeItIsAskedForAndIsTheOneAnswered) {
  Grabbing g(fridge(), 10s);
  const GrabAhead::Acquired first = g.grabber.acquire();
  EXPECT_EQ(first.handle, 1u);
  // The look-ahead pair enters the ring while the caller works on the first.
  EXPECT_EQ(g.store.newestAfter(first.handle, 10s), std::optional<std::uint64_t>(2));
  const GrabAhead::Acquired second = g.grabber.acquire();
  expectPair(second, 2, 1);
  EXPECT_EQ(second.frame.get(), g.store.get(2).get());  // the held pair, no copy
  EXPECT_EQ(g.store.newestAfter(second.handle, 10s), std::optional<std::uint64_t>(3));
}

TEST(GrabAhead, ALookAheadPairOlderThanItsMaxAgeIsNeverAnswered) {
  Grabbing g(fridge(), 1ms);
  g.grabber.acquire();
  ASSERT_EQ(g.store.newestAfter(1, 10s), std::optional<std::uint64_t>(2));
  std::this_thread::sleep_for(30ms);  // pair 2 is now 30 times older than allowed
  const GrabAhead::Acquired fresh = g.grabber.acquire();
  expectPair(fresh, 3, 2);
}

TEST(GrabAhead, ASourceThatEndsSaysSoFromTheGrabMadeWhenAsked) {
  Grabbing g(twoPairs(), 10s);
  EXPECT_EQ(g.grabber.acquire().frame->sequence, 0u);
  EXPECT_EQ(g.grabber.acquire().frame->sequence, 1u);
  // The look-ahead found no third pair; that error was not kept: the grab
  // made now gives it, as a source without look-ahead would.
  try {
    g.grabber.acquire();
    FAIL() << "expected NotFound";
  } catch (const NotFound& e) {
    EXPECT_STREQ(e.what(), "file source: all 2 pairs have been grabbed");
  }
}

TEST(GrabAhead, AMaxAgeOutOfRangeIsRefusedWithTheRange) {
  auto source = fridge();
  FrameStore store(4);
  try {
    GrabAhead grabber(*source, store, 10001ms);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "a look-ahead pair may be 1 to 10000 ms old (0: no look-ahead), got 10001 ms");
  }
}

}  // namespace
}  // namespace fv
