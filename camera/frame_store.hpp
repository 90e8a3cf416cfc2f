#pragma once
// The frames AcquireStereo took, held where they were taken: a bounded ring
// of the last few pairs, each under a handle. A cycle's other skills read
// the region they need from here (in memory when they share the camera
// server's process, over CORBA when they do not), so a pair's pixels cross
// the wire at most once, as regions, and never through the Sequencer.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "base/errors.hpp"
#include "base/held_ring.hpp"
#include "camera/stereo_source.hpp"

namespace fv {

/// A handle to a pair that has left its ring, or to a ring that is not
/// this one. The caller's handle is stale: bad input, not a failure of the
/// skill, hence an InvalidInput.
class FrameGone : public InvalidInput {
 public:
  using InvalidInput::InvalidInput;
};

class FrameStore {
 public:
  using Ring = HeldRing<StereoFrame>;
  using Clock = Ring::Clock;

  /// Holds at most `capacity` pairs (kMinCapacity..kMaxCapacity;
  /// InvalidInput otherwise). Its id is unique to this process and start.
  explicit FrameStore(std::size_t capacity) : ring_(checkedCapacity(capacity), kMaxCapacity, "frame", "pairs") {}
  /// Two: a cycle's leased pair and the one place that turns over.
  static constexpr std::size_t kMinCapacity = 2;
  static constexpr std::size_t kMaxCapacity = 64;

  const std::string& id() const { return ring_.id(); }
  std::size_t capacity() const { return ring_.capacity(); }

  /// Keeps `frame`, dropping the oldest beyond the capacity; its handle.
  std::uint64_t put(StereoFrame frame) { return ring_.put(std::move(frame)); }
  /// The pair under `handle`, shared (no copy; it stays valid for the
  /// holder after it leaves the ring). FrameGone naming what is held.
  std::shared_ptr<const StereoFrame> get(std::uint64_t handle) const;
  /// The pair under `handle`, or null when it has left the ring.
  std::shared_ptr<const StereoFrame> find(std::uint64_t handle) const { return ring_.find(handle); }
  /// The handle of the newest pair put after `after`, waiting up to `wait`
  /// for one; nullopt when none came. A follower on another host learns
  /// of each pair as it enters the ring, without polling.
  std::optional<std::uint64_t> newestAfter(std::uint64_t after, std::chrono::milliseconds wait) const {
    return ring_.newestAfter(after, wait);
  }
  /// The newest pair's handle, nullopt while none is held.
  std::optional<std::uint64_t> newest() const { return ring_.newestAfter(0, std::chrono::milliseconds(0)); }

  /// A cycle's lease on a pair (base/held_ring.hpp, Leases): it stays
  /// while newer pairs come, until released or unread for `length`. At
  /// most capacity - 1 pairs are leased at once.
  std::size_t maxLeases() const { return ring_.maxLeases(); }
  Ring::LeaseOutcome lease(std::uint64_t handle, Clock::duration length, const std::string& holder) {
    return ring_.lease(handle, length, holder);
  }
  /// Ends `handle`'s lease when `mayRelease(holder)` says its taker may.
  template <class MayRelease>
  bool release(std::uint64_t handle, MayRelease mayRelease) {
    return ring_.release(handle, mayRelease);
  }
  Ring::Leases leases() const { return ring_.leases(); }

 private:
  static std::size_t checkedCapacity(std::size_t capacity);
  Ring ring_;
};

}  // namespace fv
