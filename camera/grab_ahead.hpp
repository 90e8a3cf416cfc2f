#pragma once
// AcquireStereo's acquisition: each pair is grabbed into the FrameStore,
// and with a look-ahead the *next* pair is grabbed the moment one is
// answered, while the caller's cycle works on it. Skills on another host
// follow the ring (FrameStore::newestAfter) and fetch that next pair during
// the current cycle, so the pair's 12.6 ms on a 1 Gbit/s link and its
// decode overlap the cycle instead of adding to it (docs/results.md,
// "The monitor cycle over hosts").
//
// The price is the pair's age: an answered pair was taken when the previous
// one was answered. A look-ahead pair older than `maxAge` is never
// answered: a fresh one is grabbed instead, so a Sequencer that paused
// does not act on a stale view.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include "camera/frame_store.hpp"
#include "camera/stereo_source.hpp"

namespace fv {

class GrabAhead {
 public:
  struct Acquired {
    std::uint64_t handle = 0;
    std::shared_ptr<const StereoFrame> frame;
  };

  /// Grabs from `source` (opened here if it is not) into `store`, both of
  /// which must outlive this. `maxAge` zero: no look-ahead, every acquire()
  /// grabs then and there. Else 1 ms .. kMaxAge (InvalidInput otherwise).
  GrabAhead(StereoSource& source, FrameStore& store, std::chrono::milliseconds maxAge);
  ~GrabAhead();
  GrabAhead(const GrabAhead&) = delete;
  GrabAhead& operator=(const GrabAhead&) = delete;

  static constexpr std::chrono::milliseconds kMaxAge{10000};

  /// A pair in the store: the look-ahead one if it is younger than maxAge,
  /// else one grabbed now; then the next look-ahead grab starts. The
  /// source's errors (CameraFailure, NotFound) come from a grab made now:
  /// a failed look-ahead is retried here once, its error not kept.
  /// Not for concurrent callers (AcquireStereo answers SkillBusy first).
  Acquired acquire();

  std::chrono::milliseconds maxAge() const { return maxAge_; }

 private:
  using Clock = std::chrono::steady_clock;
  struct Ahead {
    Acquired pair;
    Clock::time_point taken;
  };

  Acquired grabNow();
  void lookAheadLoop();

  StereoSource& source_;
  FrameStore& store_;
  const std::chrono::milliseconds maxAge_;

  std::mutex mutex_;
  std::condition_variable changed_;
  bool wanted_ = false;   ///< the loop is asked for the next pair
  bool grabbing_ = false; ///< the loop has the source
  bool stopping_ = false;
  std::unique_ptr<Ahead> ahead_;  ///< the look-ahead pair, when one is ready
  std::thread loop_;
};

}  // namespace fv
