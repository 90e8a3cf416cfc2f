#pragma once
// The segmentations ClosedLoopSegment made, held where they were made: a
// bounded ring of the last few, each under a handle, as AcquireStereo
// holds its pairs. ExtractFeatures and the WorldModel read them from here
// in memory when they share its process (server/segmentation_access.hpp),
// so a cycle's masks are never encoded, sent or decoded there.
#include <cstdint>
#include <memory>
#include <string>

#include "base/held_ring.hpp"
#include "camera/frame_store.hpp"
#include "skills/segmentation/segmentation.hpp"

namespace fv {

/// A handle to a segmentation that has left its ring, or to another ring.
/// A FrameGone: like a lost pair, only a new acquire and cycle help.
class SegmentationGone : public FrameGone {
 public:
  using FrameGone::FrameGone;
};

class SegmentationStore {
 public:
  /// Holds at most `capacity` segmentations (1..kMaxCapacity): more than a
  /// cycle's few calls take, so a cycle's own is never gone by its end;
  /// and at most `maxMaskBytes` of their masks, so that segmentations of
  /// large crops, which a caller may send sixteen of, hold no more memory
  /// than a few (the newest is always kept).
  explicit SegmentationStore(std::size_t capacity = kDefaultCapacity, std::size_t maxMaskBytes = kDefaultMaskBytes)
      : ring_(capacity, kMaxCapacity, "segmentation", "segmentations", maxMaskBytes) {}
  static constexpr std::size_t kDefaultCapacity = 16;
  static constexpr std::size_t kMaxCapacity = 256;
  static constexpr std::size_t kDefaultMaskBytes = 64u << 20;

  const std::string& id() const { return ring_.id(); }

  std::uint64_t put(Segmentation segmentation) {
    std::size_t bytes = 0;
    for (const SegmentedObject& object : segmentation.objects) bytes += object.mask.total() * object.mask.elemSize();
    return ring_.put(std::move(segmentation), bytes);
  }
  /// The segmentation under `handle`, shared. SegmentationGone otherwise.
  std::shared_ptr<const Segmentation> get(std::uint64_t handle) const {
    if (auto held = ring_.find(handle)) return held;
    throw SegmentationGone(ring_.goneReason(handle));
  }

 private:
  HeldRing<Segmentation> ring_;
};

}  // namespace fv
