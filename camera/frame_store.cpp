#include "camera/frame_store.hpp"

namespace fv {

std::shared_ptr<const StereoFrame> FrameStore::get(std::uint64_t handle) const {
  if (auto frame = ring_.find(handle)) return frame;
  throw FrameGone(ring_.goneReason(handle));
}

}  // namespace fv
