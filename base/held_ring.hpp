#pragma once
// A bounded ring of results held where they were made, each under a
// handle: AcquireStereo's pairs (camera/frame_store.hpp) and
// ClosedLoopSegment's segmentations (server/segmentation_store.hpp). A
// result is shared, never copied; it stays valid for whoever holds it
// after it leaves the ring. The ring's id is unique to its process and
// start, so a handle is never read from another ring by mistake.
#include <chrono>
#include <cstddef>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "base/errors.hpp"

namespace fv {

/// Host name, pid and the start's clock: two servers, or one restarted,
/// never share it.
std::string uniqueRingId();

template <class T>
class HeldRing {
 public:
  /// Holds at most `capacity` results (1..`maxCapacity`; InvalidInput
  /// otherwise) and, of their weights (bytes, say), at most `maxWeight` in
  /// all: the oldest leave first, the newest always stays. `singular` and
  /// `plural` name them in messages ("frame", "pairs").
  HeldRing(std::size_t capacity, std::size_t maxCapacity, std::string singular, std::string plural,
           std::size_t maxWeight = SIZE_MAX)
      : id_(uniqueRingId()),
        capacity_(capacity),
        maxWeight_(maxWeight),
        singular_(std::move(singular)),
        plural_(std::move(plural)) {
    if (capacity < 1 || capacity > maxCapacity)
      throw InvalidInput("a ring of " + plural_ + " holds 1 to " + std::to_string(maxCapacity) + ", got " +
                         std::to_string(capacity));
  }

  const std::string& id() const { return id_; }
  std::size_t capacity() const { return capacity_; }

  /// Keeps `value` of `weight`, dropping the oldest beyond the capacity
  /// and the weight; its handle.
  std::uint64_t put(T value, std::size_t weight = 0) {
    auto held = std::make_shared<const T>(std::move(value));
    std::lock_guard<std::mutex> lock(mutex_);
    const std::uint64_t handle = next_++;
    ring_.push_back({handle, std::move(held), weight});
    weight_ += weight;
    while (ring_.size() > capacity_ || (ring_.size() > 1 && weight_ > maxWeight_)) {
      weight_ -= ring_.front().weight;
      ring_.pop_front();
    }
    added_.notify_all();
    return handle;
  }

  /// The result under `handle`, or null when it has left the ring.
  std::shared_ptr<const T> find(std::uint64_t handle) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const Held& h : ring_)
      if (h.handle == handle) return h.value;
    return nullptr;
  }

  /// Why `handle` is not found, with what is held, e.g. "frame 9 is not
  /// held: it has left the ring of 4 pairs (held: 10..13)".
  std::string goneReason(std::uint64_t handle) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string held = ring_.empty() ? "none"
                                           : std::to_string(ring_.front().handle) + ".." +
                                                 std::to_string(ring_.back().handle);
    return singular_ + " " + std::to_string(handle) + " is not held: it has left the ring of " +
           std::to_string(capacity_) + " " + plural_ + " (held: " + held + ")";
  }

  /// The handle of the newest result put after `after`, waiting up to
  /// `wait` for one; nullopt when none came.
  std::optional<std::uint64_t> newestAfter(std::uint64_t after, std::chrono::milliseconds wait) const {
    std::unique_lock<std::mutex> lock(mutex_);
    const bool came = added_.wait_for(lock, wait, [&] { return !ring_.empty() && ring_.back().handle > after; });
    if (!came) return std::nullopt;
    return ring_.back().handle;
  }

 private:
  struct Held {
    std::uint64_t handle;
    std::shared_ptr<const T> value;
    std::size_t weight;
  };
  std::string id_;
  std::size_t capacity_, maxWeight_;
  std::size_t weight_ = 0;
  std::string singular_, plural_;
  mutable std::mutex mutex_;
  mutable std::condition_variable added_;
  std::deque<Held> ring_;
  std::uint64_t next_ = 1;
};

}  // namespace fv
