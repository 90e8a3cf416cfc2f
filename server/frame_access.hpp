#pragma once
// Where a servant's pixels come from (the IDL's ImageInput): inline from
// the request; from this process's FrameStore when the handle is its own
// (a view, no copy); else only the region needed, from the AcquireStereo
// that holds the pair, over CORBA. Every remote size and range is checked
// before a byte is touched (server/idl_conversions.hpp).
#include <memory>

#include <opencv2/core.hpp>

#include "camera/frame_store.hpp"
#include "idl/friend_vision.hh"

namespace fv::corba {

/// `region` of one image of the pair `handle` of `store`, in `format`
/// (GRAY8 converted here). InvalidInput for a region outside the image,
/// FrameGone for a handle the ring no longer holds. The answer may be a
/// view of the held pair (valid while `owner` lives).
struct HeldPixels {
  cv::Mat image;
  std::shared_ptr<const void> owner;
};
HeldPixels heldRegion(const FrameStore& store, std::uint64_t handle, ::FRIEND::Vision::ImageSide side,
                      const cv::Rect& region, ::FRIEND::Vision::PixelFormat format);

class FrameAccess {
 public:
  /// `local`: the FrameStore of this process's AcquireStereo, if it serves one.
  explicit FrameAccess(std::shared_ptr<const FrameStore> local = nullptr) : local_(std::move(local)) {}

  /// The pixels of `input`; `what` names it in messages. A held region is
  /// read in memory when its store is `local`, else fetched from its
  /// holder (FrameGone when the holder no longer has it or cannot be
  /// reached). An inline image is a view of the request's bytes.
  HeldPixels resolve(const ::FRIEND::Vision::ImageInput& input, const char* what) const;

  /// The region an input stands for: a held one's own, an inline image's
  /// size at the origin.
  static cv::Rect regionOf(const ::FRIEND::Vision::ImageInput& input);

 private:
  std::shared_ptr<const FrameStore> local_;
};

}  // namespace fv::corba
