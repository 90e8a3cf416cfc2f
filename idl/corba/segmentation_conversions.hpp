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

V::Segmentation toIdl(const Segmentation& s);
/// Checks every mask against the ROI's size.
Segmentation toSegmentation(const V::Segmentation& s);

}  // namespace fv::corba
