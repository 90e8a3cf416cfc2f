#include "camera/frame_store.hpp"

namespace fv {

std::size_t FrameStore::checkedCapacity(std::size_t capacity) {
  if (capacity < kMinCapacity || capacity > kMaxCapacity)
    throw InvalidInput("a ring of pairs holds " + std::to_string(kMinCapacity) + " to " + std::to_string(kMaxCapacity) +
                       " (one for the pair a cycle leases, one that turns over), got " + std::to_string(capacity));
  return capacity;
}

std::shared_ptr<const StereoFrame> FrameStore::get(std::uint64_t handle) const {
  if (auto frame = ring_.find(handle)) return frame;
  throw FrameGone(ring_.goneReason(handle));
}

}  // namespace fv
