#pragma once
// IDL <-> skills types. Everything that comes from the wire is checked
// here, before a byte is touched: sizes must agree with the byte count,
// images must fit the limits, rectangles must be sane. A failed check
// throws fv::InvalidInput, which the servants turn into InvalidArgument.
#include <opencv2/core.hpp>

#include "camera/stereo_source.hpp"
#include "idl/corba/wire_limits.hpp"
#include "idl/friend_vision.hh"
#include "skills/features/object_features.hpp"
#include "skills/roi/container_locator.hpp"
#include "skills/segmentation/segmentation.hpp"
#include "worldmodel/records.hpp"

namespace fv::corba {

namespace V = ::FRIEND::Vision;

/// The limits of what comes over the wire are idl/corba/wire_limits.hpp
/// (configurable); these two are not: a characteristic has one sample per
/// increment of at most 180, and free text (reasons) is never a name.
constexpr unsigned kMaxCharacteristic = 180;
constexpr unsigned kMaxTextBytes = 4096;

/// `text` from the wire, at most `maxBytes` long; InvalidInput naming
/// `what` and the length (never echoing a megabyte back).
std::string toName(const char* text, const char* what, unsigned maxBytes = wireLimits().maxNameBytes);

/// A view of the IDL image's bytes (no copy), valid while `image` lives.
/// `what` names the argument in messages.
cv::Mat toMat(const V::Image& image, const char* what);
V::Image toIdl(const cv::Mat& image);
/// toIdl into an existing IDL image (an IDL struct's assignment is a deep
/// copy: fill large members in place). `image` may be a ROI view.
void copyToIdl(const cv::Mat& image, V::Image& out);

/// An image sent inline (a caller with pixels of its own: an HMI's photo,
/// evaluate's renderings, tests).
V::ImageInput inlineImage(const cv::Mat& image);
V::ImageInput inlineImage(const V::Image& image);

/// The run-length code of a binary mask (0 / non-zero), see the IDL's Mask.
V::RunLengthMask toIdlMask(const cv::Mat& mask);
/// The 0/255 mask of `mask`: InvalidInput unless it has the size `expected`
/// and its runs cover it exactly. `what` names it in messages.
cv::Mat toMask(const V::RunLengthMask& mask, cv::Size expected, const char* what);

cv::Rect toRect(const V::Rect& r);
V::Rect toIdl(const cv::Rect& r);
HueInterval toInterval(const V::HueInterval& i);
V::HueInterval toIdl(const HueInterval& i);
V::TimeStamp toIdl(std::chrono::system_clock::time_point t);
std::chrono::system_clock::time_point toTimePoint(const V::TimeStamp& t);

/// All zero is a pair without calibration (RectifiedGeometry::known());
/// anything else must be a valid geometry.
RectifiedGeometry toGeometry(const V::Geometry& g);
V::Geometry toIdl(const RectifiedGeometry& g);

SegmentationMode toMode(V::SegmentationMode m);
V::SegmentationMode toIdl(SegmentationMode m);

V::AchromaticLimits toIdl(const AchromaticLimits& l);
AchromaticLimits toLimits(const V::AchromaticLimits& l);

V::Blob toIdl(const Blob& b);
Blob toBlob(const V::Blob& b);

V::Segmentation toIdl(const Segmentation& s);
/// Checks every mask against the ROI's size.
Segmentation toSegmentation(const V::Segmentation& s);

V::ObjectFeatures toIdl(const ObjectFeatures& f);
ObjectFeatures toFeatures(const V::ObjectFeatures& f);

/// Where a ROI came from, as the World Model names it.
RoiSource toRoiSource(V::RoiSource source);

/// A container's ROI from the wire: box, corners (4), inliers, confidence
/// (no pose: the servant keeps it).
ContainerRoi toContainerRoi(const V::ROI& roi);
/// What fromContainer answers for a found container.
V::ROI toIdl(const ContainerRoi& roi);
/// A container's last-seen corners from the wire: none (empty) or 4 finite
/// points; InvalidInput otherwise.
std::optional<ContainerLocator::Corners> toCorners(const V::Points& points);
V::Points toIdl(const std::optional<ContainerLocator::Corners>& corners);

/// What acquire answers for `frame`, held as `handle` in the ring `store`
/// of the AcquireStereo `source`: facts and handle, no pixels.
V::FrameInfo toFrameInfo(const StereoFrame& frame, const RectifiedGeometry& geometry, const std::string& store,
                         std::uint64_t handle, V::AcquireStereo_ptr source);
/// The frame's facts from the wire (no pixels), as the World Model and the
/// Sequencer keep them: InvalidInput for an empty size.
StereoFrame toFrameFacts(const V::FrameInfo& info);

/// One stored object as the IDL carries it.
V::StoredObject toIdl(const ObjectSighting& sighting);

}  // namespace fv::corba
