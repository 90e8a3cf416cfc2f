#pragma once
// A bounded ring of results held where they were made, each under a
// handle: AcquireStereo's pairs (camera/frame_store.hpp) and
// ClosedLoopSegment's segmentations (server/segmentation_store.hpp). A
// result is shared, never copied; it stays valid for whoever holds it
// after it leaves the ring. The ring's id is unique to its process and
// start, so a handle is never read from another ring by mistake.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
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
  /// and the weight that no lease holds; its handle.
  std::uint64_t put(T value, std::size_t weight = 0) {
    auto held = std::make_shared<const T>(std::move(value));
    std::lock_guard<std::mutex> lock(mutex_);
    const std::uint64_t handle = next_++;
    ring_.push_back({handle, std::move(held), weight, {}, {}, {}});
    weight_ += weight;
    const Clock::time_point now = Clock::now();
    while (ring_.size() > capacity_ || (ring_.size() > 1 && weight_ > maxWeight_)) {
      // The newest always stays; of the rest, the oldest whose lease is over.
      auto leaving = ring_.begin();
      while (leaving + 1 != ring_.end() && leaving->leasedUntil > now) ++leaving;
      if (leaving + 1 == ring_.end()) break;  // unreachable within maxLeases(): every other one is leased
      weight_ -= leaving->weight;
      ring_.erase(leaving);
    }
    added_.notify_all();
    return handle;
  }

  // Leases: a result a caller still needs (a cycle's pair) is not dropped
  // by others' puts until it is released, or until it went unread for its
  // lease's length: a client that dies holds it that long after its last
  // read, no longer. At most capacity - 1 are
  // leased at once: one place always turns over, and the ring never holds
  // more than its capacity.
  using Clock = std::chrono::steady_clock;
  enum class LeaseOutcome { Leased, NotHeld, AllLeased };
  std::size_t maxLeases() const { return capacity_ - 1; }

  /// Leases `handle` to `holder` (who calls: "giop:tcp:10.0.0.2:40112")
  /// for `length` from now and from each read (find) of it.
  LeaseOutcome lease(std::uint64_t handle, Clock::duration length, const std::string& holder) {
    std::lock_guard<std::mutex> lock(mutex_);
    Held* held = heldLocked(handle);
    if (!held) return LeaseOutcome::NotHeld;
    const Clock::time_point now = Clock::now();
    if (held->leasedUntil <= now && leasesLocked().held >= maxLeases()) return LeaseOutcome::AllLeased;
    held->leasedUntil = now + length;
    held->leaseLength = length;
    held->leaseHolder = holder;
    return LeaseOutcome::Leased;
  }

  /// Ends `handle`'s live lease when `mayRelease(its holder)`: true when
  /// one ended.
  template <class MayRelease>
  bool release(std::uint64_t handle, MayRelease mayRelease) {
    std::lock_guard<std::mutex> lock(mutex_);
    Held* held = heldLocked(handle);
    if (!held || held->leasedUntil <= Clock::now() || !mayRelease(held->leaseHolder)) return false;
    held->leasedUntil = {};
    held->leaseHolder.clear();
    return true;
  }

  /// The live leases now: how many results, how many holders, and when
  /// the first of them ends.
  struct Leases {
    std::size_t held = 0;
    std::size_t holders = 0;
    Clock::duration firstEndsIn{};
  };
  Leases leases() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return leasesLocked();
  }

  /// The result under `handle`, or null when it has left the ring. A
  /// live lease on it runs its length again from now: a cycle that reads
  /// its pair keeps it.
  std::shared_ptr<const T> find(std::uint64_t handle) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const Held& h : ring_)
      if (h.handle == handle) {
        const Clock::time_point now = Clock::now();
        if (h.leasedUntil > now) h.leasedUntil = now + h.leaseLength;
        return h.value;
      }
    return nullptr;
  }

  /// Why `handle` is not found, with what is held, e.g. "frame 9 is not
  /// held: it has left the ring of 4 pairs (held: 3, 11..13)" (a leased
  /// pair stays while newer ones leave).
  std::string goneReason(std::uint64_t handle) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string held;
    for (auto run = ring_.begin(); run != ring_.end();) {
      auto last = run;
      while (last + 1 != ring_.end() && (last + 1)->handle == last->handle + 1) ++last;
      held += (held.empty() ? "" : ", ") + std::to_string(run->handle) +
              (last == run ? "" : ".." + std::to_string(last->handle));
      run = last + 1;
    }
    return singular_ + " " + std::to_string(handle) + " is not held: it has left the ring of " +
           std::to_string(capacity_) + " " + plural_ + " (held: " + (held.empty() ? "none" : held) + ")";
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
    mutable Clock::time_point leasedUntil{};  ///< in the past: not leased; a read moves it on
    Clock::duration leaseLength{};
    std::string leaseHolder;
  };

  Held* heldLocked(std::uint64_t handle) {
    for (Held& h : ring_)
      if (h.handle == handle) return &h;
    return nullptr;
  }

  Leases leasesLocked() const {
    const Clock::time_point now = Clock::now();
    Leases out;
    std::set<std::string> holders;
    Clock::time_point first = Clock::time_point::max();
    for (const Held& h : ring_) {
      if (h.leasedUntil <= now) continue;
      ++out.held;
      holders.insert(h.leaseHolder);
      first = std::min(first, h.leasedUntil);
    }
    out.holders = holders.size();
    if (out.held > 0) out.firstEndsIn = first - now;
    return out;
  }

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
