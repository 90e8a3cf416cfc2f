#include "server/segmentation_access.hpp"

#include "idl/corba/wire_error.hpp"
#include "server/frame_access.hpp"

namespace fv::corba {

std::shared_ptr<const Segmentation> RemoteSegmentations::cached(const std::string& key, WithMasks masks) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const Entry& e : entries_)
    if (e.key == key && (e.withMasks || masks == WithMasks::No)) return e.segmentation;
  return nullptr;
}

std::shared_ptr<const Segmentation> RemoteSegmentations::fetch(const V::SegmentationRef& ref, WithMasks masks) {
  const std::string key = std::string(ref.store.in()) + "#" + std::to_string(ref.id);
  if (auto held = cached(key, masks)) return held;
  const std::string name = "segmentation " + std::to_string(ref.id) + " of " + ref.store.in();
  if (CORBA::is_nil(ref.holder)) throw SegmentationGone(name + " names no holder");
  std::shared_ptr<const Segmentation> fetched;
  try {
    // The holder is the caller's choice: it gets as long as a frame's
    // holder, and its answer is checked as a request is.
    omniORB::setClientCallTimeout(ref.holder.in(), kHolderTimeoutMs);
    V::Segmentation_var answer = ref.holder->held(ref, masks == WithMasks::Yes);
    fetched = std::make_shared<const Segmentation>(toSegmentation(answer.in(), masks));
  } catch (const V::FrameGone& e) {
    throw SegmentationGone(e.info.reason.in());
  } catch (const CORBA::SystemException& e) {
    throw V::FrameGone(errorInfo(V::HOLDER_UNREACHABLE,
                                 "the ClosedLoopSegment holding " + name + " cannot be reached (" + e._name() + ")",
                                 "segmentation"));
  }
  std::lock_guard<std::mutex> lock(mutex_);
  entries_.push_back({key, masks == WithMasks::Yes, fetched});
  while (entries_.size() > capacity_) entries_.pop_front();
  return fetched;
}

std::shared_ptr<const Segmentation> SegmentationAccess::resolve(const V::SegmentationInput& input, WithMasks masks,
                                                                const char* what) const {
  if (input._d() == V::INLINE_SEGMENTATION) return std::make_shared<const Segmentation>(toSegmentation(input.whole(), masks));
  if (input._d() != V::HELD_SEGMENTATION)
    throw WireRefusal(V::BAD_VALUE, what, "", std::string(what) + ": unknown segmentation kind " + std::to_string(int(input._d())));
  const V::SegmentationRef& ref = input.held();
  if (local_ && local_->id() == ref.store.in()) return local_->get(ref.id);
  return remote_->fetch(ref, masks);
}

}  // namespace fv::corba
