#pragma once
// Where a consumer's segmentation comes from (the IDL's
// SegmentationInput): inline from the request; from this process's
// SegmentationStore when the handle is its own (shared, no copy, no
// decoding); else fetched once from the ClosedLoopSegment that holds it
// and kept for the process's other consumers. A holder is remote input:
// its answer is checked like a request (idl/corba/segmentation_conversions.hpp),
// and it is given kHolderTimeoutMs.
#include <deque>
#include <memory>
#include <mutex>
#include <string>

#include "idl/corba/segmentation_conversions.hpp"
#include "idl/friend_vision.hh"
#include "server/segmentation_store.hpp"

namespace fv::corba {

/// Segmentations held by other processes, fetched once for all of this
/// process's consumers: the last `capacity`.
class RemoteSegmentations {
 public:
  explicit RemoteSegmentations(std::size_t capacity = 4) : capacity_(capacity) {}
  /// The segmentation `ref` names, with masks when `masks` says so
  /// (ExtractFeatures needs them; the WorldModel, which keeps none, does not).
  /// FrameGone (SegmentationGone) when its holder no longer has it,
  /// V::FrameGone with HOLDER_UNREACHABLE when the holder does not answer.
  std::shared_ptr<const Segmentation> fetch(const ::FRIEND::Vision::SegmentationRef& ref, WithMasks masks);

 private:
  struct Entry {
    std::string key;
    bool withMasks;
    std::shared_ptr<const Segmentation> segmentation;
  };
  std::shared_ptr<const Segmentation> cached(const std::string& key, WithMasks masks);

  std::size_t capacity_;
  std::mutex mutex_;
  std::deque<Entry> entries_;
};

class SegmentationAccess {
 public:
  /// `local`: the store of this process's ClosedLoopSegment, if it serves
  /// one; `remote`: the segmentations fetched for this process.
  explicit SegmentationAccess(std::shared_ptr<const SegmentationStore> local = nullptr,
                              std::shared_ptr<RemoteSegmentations> remote = std::make_shared<RemoteSegmentations>())
      : local_(std::move(local)), remote_(std::move(remote)) {}

  /// The segmentation of `input`; `what` names it in messages. Inline:
  /// converted and checked, and InvalidInput when `masks` is Yes and an
  /// object's mask was not sent.
  std::shared_ptr<const Segmentation> resolve(const ::FRIEND::Vision::SegmentationInput& input, WithMasks masks,
                                              const char* what) const;

 private:
  std::shared_ptr<const SegmentationStore> local_;
  std::shared_ptr<RemoteSegmentations> remote_;
};

}  // namespace fv::corba
