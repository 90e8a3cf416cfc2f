#pragma once
// IDL <-> the segmentation's types: hue intervals, modes, achromatic
// limits, blobs, whole segmentations (every mask checked against its ROI).
#include "idl/friend_vision.hh"
#include "skills/segmentation/segmentation.hpp"

namespace fv::corba {

namespace V = ::FRIEND::Vision;

/// A characteristic has one sample per increment, of at most 180.
constexpr unsigned kMaxCharacteristic = 180;

HueInterval toInterval(const V::HueInterval& i);
V::HueInterval toIdl(const HueInterval& i);

SegmentationMode toMode(V::SegmentationMode m);
V::SegmentationMode toIdl(SegmentationMode m);

V::AchromaticLimits toIdl(const AchromaticLimits& l);
AchromaticLimits toLimits(const V::AchromaticLimits& l);

V::Blob toIdl(const Blob& b);
Blob toBlob(const V::Blob& b);

V::RejectReason toIdl(Rejection kind);

/// Whether a segmentation's masks cross the wire: a consumer that reads
/// a held segmentation where it is held never needs them sent, and the
/// World Model, which keeps no mask, never needs them at all.
enum class WithMasks : bool { No = false, Yes = true };

/// Without masks, each object's mask is 0x0 with no runs ("held").
V::Segmentation toIdl(const Segmentation& s, WithMasks masks = WithMasks::Yes);
/// With `masks` Yes, every mask must have been sent and is checked against
/// the ROI's size (SIZE_MISMATCH for one not sent); with No, the masks are
/// not decoded and the objects' masks are empty.
Segmentation toSegmentation(const V::Segmentation& s, WithMasks masks = WithMasks::Yes);

/// A consumer's segmentation by its handle, or inline.
V::SegmentationInput heldSegmentation(const V::SegmentationRef& ref);
V::SegmentationInput inlineSegmentation(const V::Segmentation& whole);

}  // namespace fv::corba
